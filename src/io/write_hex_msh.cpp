#include "io/write_hex_msh.hpp"

#include <ostream>
#include <string>

#include "core/output_files.hpp"
#include "io/text_buffer.hpp"

namespace octometric::io {
namespace {

using detail::append;
using detail::flush_if_full;
using detail::kFlushBytes;

constexpr int kVolumeTag = 1;         // the one volume entity
constexpr int kSurfaceTag = 1;        // the one surface entity (own numbering per dimension)
constexpr int kSolidPhysical = 1;     // physical group "solid", dimension 3
constexpr int kBoundaryPhysical = 2;  // physical group "boundary", dimension 2
constexpr int kHexahedron8 = 5;       // Gmsh element types
constexpr int kQuadrangle4 = 3;

// The box of the points that the rows of `ids` name.
Box3 corner_box(const Points& V, const Quads& ids) {
  Box3 box;
  for (Eigen::Index r = 0; r < ids.rows(); ++r)
    for (Eigen::Index c = 0; c < ids.cols(); ++c) box.extend(Vec3(V.row(ids(r, c))));
  return box;
}

// " minX minY minZ maxX maxY maxZ", all zero for an empty box.
void append_box(std::string& buf, Box3 box) {
  if (box.empty()) box.min = box.max = Vec3::Zero();
  for (const Vec3* corner : {&box.min, &box.max})
    for (int d = 0; d < 3; ++d) {
      buf += ' ';
      append(buf, (*corner)[d]);
    }
}

// One element block: "<entity dim> <entity tag> <type> <count>", then per row the element
// tag (from `first_tag` on) and its 1-based node tags.
template <class Rows>
void append_element_block(std::string& buf, std::ostream& out, int dim, int entity, int type,
                          const Rows& ids, long long first_tag) {
  append(buf, (long long)dim);
  buf += ' ';
  append(buf, (long long)entity);
  buf += ' ';
  append(buf, (long long)type);
  buf += ' ';
  append(buf, (long long)ids.rows());
  buf += '\n';
  for (Eigen::Index r = 0; r < ids.rows(); ++r) {
    append(buf, first_tag + r);
    for (Eigen::Index c = 0; c < ids.cols(); ++c) {
      buf += ' ';
      append(buf, (long long)ids(r, c) + 1);
    }
    buf += '\n';
    flush_if_full(buf, out);
  }
}

void append_element_data(std::string& buf, std::ostream& out, const CellField& f) {
  buf += "$ElementData\n1\n\"" + f.name + "\"\n1\n0\n3\n0\n1\n";
  append(buf, (long long)f.values.size());
  buf += '\n';
  for (size_t e = 0; e < f.values.size(); ++e) {
    append(buf, (long long)(e + 1));
    buf += ' ';
    if (f.integer)
      append(buf, (long long)f.values[e]);
    else
      append(buf, f.values[e]);
    buf += '\n';
    flush_if_full(buf, out);
  }
  buf += "$EndElementData\n";
}

}  // namespace

std::uintmax_t write_hex_msh(const std::filesystem::path& path, const HexMeshData& mesh) {
  detail::check_hex_mesh_data(mesh, "write_hex_msh");
  const Points& V = *mesh.V;
  const Hexes& H = *mesh.H;
  const Quads* Q = mesh.boundary;
  const long long nodes = (long long)V.rows();
  const long long hexes = (long long)H.rows();
  const long long quads = Q != nullptr ? (long long)Q->rows() : 0;
  write_file_atomically(path, [&](std::ostream& out) {
    std::string buf;
    buf.reserve(kFlushBytes + 4096);
    buf += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

    buf += "$PhysicalNames\n";
    buf += Q != nullptr ? "2\n" : "1\n";
    buf += "3 " + std::to_string(kSolidPhysical) + " \"solid\"\n";
    if (Q != nullptr) buf += "2 " + std::to_string(kBoundaryPhysical) + " \"boundary\"\n";
    buf += "$EndPhysicalNames\n";

    // Per entity: tag, bounding box, physical tags (count, tags), bounding entities of the
    // dimension below (count, tags).
    buf += "$Entities\n0 0 ";
    buf += Q != nullptr ? "1 1\n" : "0 1\n";
    if (Q != nullptr) {
      append(buf, (long long)kSurfaceTag);
      append_box(buf, corner_box(V, *Q));
      buf += " 1 " + std::to_string(kBoundaryPhysical) + " 0\n";
    }
    append(buf, (long long)kVolumeTag);
    append_box(buf, bounding_box(V));
    buf += " 1 " + std::to_string(kSolidPhysical);
    buf += Q != nullptr ? " 1 " + std::to_string(kSurfaceTag) + "\n" : std::string(" 0\n");
    buf += "$EndEntities\n";

    // Every node on the volume, one block: "<blocks> <nodes> <min tag> <max tag>", the
    // block header (dim 3, tag 1, not parametric, count), the tags, then the coordinates.
    buf += "$Nodes\n";
    buf += nodes > 0 ? "1 " : "0 ";
    append(buf, nodes);
    buf += nodes > 0 ? " 1 " : " 0 ";
    append(buf, nodes);
    buf += '\n';
    if (nodes > 0) {
      buf += "3 " + std::to_string(kVolumeTag) + " 0 ";
      append(buf, nodes);
      buf += '\n';
      for (long long i = 1; i <= nodes; ++i) {
        append(buf, i);
        buf += '\n';
        flush_if_full(buf, out);
      }
      for (Eigen::Index i = 0; i < V.rows(); ++i) {
        append(buf, V(i, 0));
        buf += ' ';
        append(buf, V(i, 1));
        buf += ' ';
        append(buf, V(i, 2));
        buf += '\n';
        flush_if_full(buf, out);
      }
    }
    buf += "$EndNodes\n";

    const long long elements = hexes + quads;
    buf += "$Elements\n";
    append(buf, (long long)((hexes > 0 ? 1 : 0) + (quads > 0 ? 1 : 0)));
    buf += ' ';
    append(buf, elements);
    buf += elements > 0 ? " 1 " : " 0 ";
    append(buf, elements);
    buf += '\n';
    if (hexes > 0) append_element_block(buf, out, 3, kVolumeTag, kHexahedron8, H, 1);
    if (quads > 0) append_element_block(buf, out, 2, kSurfaceTag, kQuadrangle4, *Q, hexes + 1);
    buf += "$EndElements\n";

    for (const auto& f : mesh.hex_fields) append_element_data(buf, out, f);
    flush_if_full(buf, out, true);
  });
  return detail::written_size(path);
}

}  // namespace octometric::io
