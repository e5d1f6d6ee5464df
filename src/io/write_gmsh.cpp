#include "io/write_gmsh.hpp"

#include <charconv>
#include <initializer_list>
#include <ostream>
#include <string>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "io/text_buffer.hpp"

namespace octometric::io {
namespace {

using detail::append;
using detail::flush_if_full;
using detail::kFlushBytes;

void check_mesh(const octree::TetMesh& mesh, const char* who) {
  const Index n = Index(mesh.nodes.size());
  for (const auto& t : mesh.tets)
    for (const Index v : t)
      if (v < 0 || v >= n)
        throw InternalError(std::string(who) + ": a tet node is not one of the " +
                            std::to_string(n) + " nodes");
}

void check_fields(const std::vector<GmshField>& fields, size_t entities, const char* what,
                  bool allow_vectors, const char* who) {
  for (const auto& f : fields) {
    const bool ok_components =
        f.components == 1 || f.components == 9 || (allow_vectors && f.components == 3);
    if (!ok_components)
      throw InternalError(std::string(who) + ": field '" + f.name + "' has " +
                          std::to_string(f.components) + " components");
    if (f.values.size() != entities * size_t(f.components))
      throw InternalError(std::string(who) + ": field '" + f.name + "' has " +
                          std::to_string(f.values.size()) + " values for " +
                          std::to_string(entities) + " " + what);
    if (f.name.find('"') != std::string::npos || f.name.find('\n') != std::string::npos)
      throw InternalError(std::string(who) + ": field name '" + f.name +
                          "' holds a quote or a line end");
  }
}

void write_data_section(std::string& buf, std::ostream& out, const char* section,
                        const GmshField& f, size_t entities) {
  buf += '$';
  buf += section;
  buf += "\n1\n\"" + f.name + "\"\n1\n0\n3\n0\n";
  append(buf, (long long)f.components);
  buf += '\n';
  append(buf, (long long)entities);
  buf += '\n';
  const size_t c = size_t(f.components);
  for (size_t e = 0; e < entities; ++e) {
    append(buf, (long long)(e + 1));
    for (size_t k = 0; k < c; ++k) {
      buf += ' ';
      append(buf, f.values[c * e + k]);
    }
    buf += '\n';
    flush_if_full(buf, out);
  }
  buf += "$End";
  buf += section;
  buf += '\n';
}

// The opening of a $Nodes or $Elements section holding `count` entities in one block
// (none when count is 0): the section line, "<blocks> <count> <min tag> <max tag>" with
// tags 1..count, then for count > 0 the block's header, `block` ("3 1 0 ": entity dim 3,
// tag 1, not parametric; "3 1 4 ": entity dim 3, tag 1, 4-node tets) and the count.
void begin_single_block(std::string& buf, const char* section, long long count, const char* block) {
  buf += section;
  buf += count > 0 ? "1 " : "0 ";
  append(buf, count);
  buf += count > 0 ? " 1 " : " 0 ";
  append(buf, count);
  buf += '\n';
  if (count > 0) {
    buf += block;
    append(buf, count);
    buf += '\n';
  }
}

}  // namespace

void write_gmsh_pos(const std::filesystem::path& path, const octree::TetMesh& mesh,
                    const std::vector<GmshField>& tet_fields) {
  check_mesh(mesh, "write_gmsh_pos");
  check_fields(tet_fields, mesh.tets.size(), "tets", false, "write_gmsh_pos");
  write_file_atomically(path, [&](std::ostream& out) {
    std::string buf;
    buf.reserve(kFlushBytes + 4096);
    for (const auto& f : tet_fields) {
      const char* type = f.components == 1 ? "SS(" : "TS(";
      const size_t c = size_t(f.components);
      buf += "View \"" + f.name + "\" {\n";
      for (size_t t = 0; t < mesh.tets.size(); ++t) {
        buf += type;
        for (int k = 0; k < 4; ++k) {
          const Vec3& p = mesh.nodes[size_t(mesh.tets[t][size_t(k)])];
          for (int d = 0; d < 3; ++d) {
            if (k > 0 || d > 0) buf += ',';
            append(buf, p[d]);
          }
        }
        buf += "){";
        for (int k = 0; k < 4; ++k)
          for (size_t q = 0; q < c; ++q) {
            if (k > 0 || q > 0) buf += ',';
            append(buf, f.values[c * t + q]);
          }
        buf += "};\n";
        flush_if_full(buf, out);
      }
      buf += "};\n";
    }
    flush_if_full(buf, out, true);
  });
}

void write_gmsh_msh(const std::filesystem::path& path, const octree::TetMesh& mesh,
                    const std::vector<GmshField>& node_fields,
                    const std::vector<GmshField>& tet_fields) {
  check_mesh(mesh, "write_gmsh_msh");
  check_fields(node_fields, mesh.nodes.size(), "nodes", true, "write_gmsh_msh");
  check_fields(tet_fields, mesh.tets.size(), "tets", true, "write_gmsh_msh");
  Box3 box;
  for (const auto& p : mesh.nodes) box.extend(p);
  if (mesh.nodes.empty()) box.min = box.max = Vec3::Zero();
  const long long nodes = (long long)mesh.nodes.size();
  const long long tets = (long long)mesh.tets.size();
  write_file_atomically(path, [&](std::ostream& out) {
    std::string buf;
    buf.reserve(kFlushBytes + 4096);
    buf += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    // No points, curves or surfaces; one volume: tag, bounding box, 0 physical tags,
    // 0 bounding surfaces.
    buf += "$Entities\n0 0 0 1\n1";
    for (const Vec3* corner : {&box.min, &box.max})
      for (int d = 0; d < 3; ++d) {
        buf += ' ';
        append(buf, (*corner)[d]);
      }
    buf += " 0 0\n$EndEntities\n";

    // One block (entity dim 3, tag 1, not parametric): the tags, then the coordinates.
    begin_single_block(buf, "$Nodes\n", nodes, "3 1 0 ");
    if (nodes > 0) {
      for (long long i = 1; i <= nodes; ++i) {
        append(buf, i);
        buf += '\n';
        flush_if_full(buf, out);
      }
      for (const auto& p : mesh.nodes) {
        append(buf, p.x());
        buf += ' ';
        append(buf, p.y());
        buf += ' ';
        append(buf, p.z());
        buf += '\n';
        flush_if_full(buf, out);
      }
    }
    buf += "$EndNodes\n";

    begin_single_block(buf, "$Elements\n", tets, "3 1 4 ");
    if (tets > 0) {
      for (long long e = 0; e < tets; ++e) {
        append(buf, e + 1);
        for (const Index v : mesh.tets[size_t(e)]) {
          buf += ' ';
          append(buf, (long long)v + 1);
        }
        buf += '\n';
        flush_if_full(buf, out);
      }
    }
    buf += "$EndElements\n";

    for (const auto& f : node_fields)
      write_data_section(buf, out, "NodeData", f, mesh.nodes.size());
    for (const auto& f : tet_fields)
      write_data_section(buf, out, "ElementData", f, mesh.tets.size());
    flush_if_full(buf, out, true);
  });
}

}  // namespace octometric::io
