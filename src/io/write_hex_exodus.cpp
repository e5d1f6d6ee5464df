#include "io/write_hex_exodus.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkCompositeDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkExodusIIWriter.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "io/write_vtk_xml.hpp"

namespace octometric::io {
namespace {

constexpr int kElementBlockId = 1;
constexpr int kSideSetId = 1;

// VTK_HEXAHEDRON's faces (vtkHexahedron's list), corners counter-clockwise seen from
// outside. vtkExodusIIWriter maps face f to the HEX8 side it is itself.
constexpr int kHexFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                 {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};

struct Side {
  std::array<Index, 4> sorted;  // the corners, sorted: the key
  Index hex;
  int face;
};

bool same_way_round(const Hexes& H, const Side& s, const Quads& Q, Eigen::Index q) {
  for (int k = 0; k < 4; ++k)
    if (H(s.hex, kHexFaces[s.face][k]) == Q(q, 0))
      return H(s.hex, kHexFaces[s.face][(k + 1) % 4]) == Q(q, 1);
  return false;
}

// The hex and VTK face of each boundary quad (quad2hex, quad2face). Throws InternalError
// for a quad that is no hex face.
void find_sides(const Hexes& H, const Quads& Q, std::vector<vtkIdType>& quad2hex,
                std::vector<int>& quad2face) {
  std::vector<Side> sides;
  sides.reserve(size_t(H.rows()) * 6);
  for (Index h = 0; h < Index(H.rows()); ++h)
    for (int f = 0; f < 6; ++f) {
      Side s{{}, h, f};
      for (int k = 0; k < 4; ++k) s.sorted[size_t(k)] = H(h, kHexFaces[f][k]);
      std::sort(s.sorted.begin(), s.sorted.end());
      sides.push_back(s);
    }
  const auto by_key = [](const Side& a, const Side& b) { return a.sorted < b.sorted; };
  std::sort(sides.begin(), sides.end(), by_key);
  quad2hex.resize(size_t(Q.rows()));
  quad2face.resize(size_t(Q.rows()));
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    Side key{{Q(q, 0), Q(q, 1), Q(q, 2), Q(q, 3)}, 0, 0};
    std::sort(key.sorted.begin(), key.sorted.end());
    const auto [lo, hi] = std::equal_range(sides.begin(), sides.end(), key, by_key);
    if (lo == hi)
      throw InternalError("write_hex_exodus: boundary quad " + std::to_string(q) +
                          " is no face of any hex");
    auto pick = std::find_if(lo, hi, [&](const Side& s) { return same_way_round(H, s, Q, q); });
    if (pick == hi) pick = lo;
    quad2hex[size_t(q)] = pick->hex;
    quad2face[size_t(q)] = pick->face;
  }
}

vtkSmartPointer<vtkIdTypeArray> one_based_ids(const char* name, vtkIdType n) {
  auto ids = vtkSmartPointer<vtkIdTypeArray>::New();
  ids->SetName(name);
  ids->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i) ids->SetValue(i, i + 1);
  return ids;
}

// The side set as vtkExodusIIWriter takes it: quads on the mesh's points with, per quad,
// the 0-based element ("SourceElementId") and VTK face ("SourceElementSide") it is.
vtkSmartPointer<vtkUnstructuredGrid> side_set_grid(vtkUnstructuredGrid& hexes, const Hexes& H,
                                                   const Quads& Q) {
  std::vector<vtkIdType> quad2hex;
  std::vector<int> quad2face;
  find_sides(H, Q, quad2hex, quad2face);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(vtkIdType(Q.size()));
  for (Eigen::Index i = 0; i < Q.size(); ++i) connectivity->SetValue(i, Q.data()[i]);
  auto grid = detail::single_type_grid(hexes.GetPoints(), connectivity, VTK_QUAD, 4);
  grid->GetPointData()->SetGlobalIds(hexes.GetPointData()->GetGlobalIds());
  vtkNew<vtkIdTypeArray> element;
  element->SetName("SourceElementId");
  vtkNew<vtkIntArray> side;
  side->SetName("SourceElementSide");
  element->SetNumberOfValues(Q.rows());
  side->SetNumberOfValues(Q.rows());
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    element->SetValue(q, quad2hex[size_t(q)]);
    side->SetValue(q, quad2face[size_t(q)]);
  }
  grid->GetCellData()->AddArray(element);
  grid->GetCellData()->AddArray(side);
  return grid;
}

void add_block(vtkMultiBlockDataSet& parent, vtkDataObject* block, const std::string& name) {
  const unsigned i = parent.GetNumberOfBlocks();
  parent.SetBlock(i, block);
  parent.GetMetaData(i)->Set(vtkCompositeDataSet::NAME(), name.c_str());
}

// The input of vtkExodusIIWriter: a tree laid out as vtkExodusIIReader's output, top-level
// blocks "Element Blocks" and (with a boundary) "Side Sets", the set's name carrying its id.
vtkSmartPointer<vtkMultiBlockDataSet> exodus_tree(const HexMeshData& mesh) {
  const Hexes& H = *mesh.H;
  const vtkIdType n = vtkIdType(H.rows());
  auto hexes =
      detail::cell_grid(*mesh.V, H.data(), size_t(n), VTK_HEXAHEDRON, 8, "write_hex_exodus", "hex");
  vtkNew<vtkIntArray> block_ids;
  block_ids->SetName("ElementBlockIds");
  block_ids->SetNumberOfValues(n);
  block_ids->FillValue(kElementBlockId);
  hexes->GetCellData()->AddArray(block_ids);
  hexes->GetCellData()->SetGlobalIds(one_based_ids("GlobalElementId", n));
  hexes->GetPointData()->SetGlobalIds(one_based_ids("GlobalNodeId", hexes->GetNumberOfPoints()));
  for (const auto& f : mesh.hex_fields) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(f.name.c_str());
    a->SetNumberOfValues(n);
    for (vtkIdType c = 0; c < n; ++c) a->SetValue(c, f.values[size_t(c)]);
    hexes->GetCellData()->AddArray(a);
  }

  auto root = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  vtkNew<vtkMultiBlockDataSet> element_blocks;
  add_block(*element_blocks, hexes, "solid");
  add_block(*root, element_blocks, "Element Blocks");
  if (mesh.boundary != nullptr) {
    vtkNew<vtkMultiBlockDataSet> side_sets;
    add_block(*side_sets, side_set_grid(*hexes, H, *mesh.boundary),
              "boundary ID: " + std::to_string(kSideSetId));
    add_block(*root, side_sets, "Side Sets");
  }
  return root;
}

// vtkExodusIIWriter reports failure through vtkErrorMacro only; this keeps the first
// message, without its "vtkExodusIIWriter (0x...): " prefix, off the terminal.
void keep_first_error(vtkObject*, unsigned long, void* client, void* call) {
  auto& message = *static_cast<std::string*>(client);
  if (!message.empty()) return;
  message = call != nullptr ? static_cast<const char*>(call) : "unknown VTK error";
  if (const auto at = message.find("): "); at != std::string::npos) message.erase(0, at + 3);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
}

}  // namespace

std::uintmax_t write_hex_exodus(const std::filesystem::path& path, const HexMeshData& mesh) {
  detail::check_hex_mesh_data(mesh, "write_hex_exodus");
  const auto tree = exodus_tree(mesh);

  const auto tmp = temporary_sibling(path);
  const auto remove_tmp = [&tmp] {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  };
  // Opened here first: the Exodus library reports a file it cannot create on stderr, and
  // the writer then goes on with an invalid handle.
  if (!std::ofstream(tmp, std::ios::binary | std::ios::trunc)) {
    remove_tmp();
    throw Error(path.string() + ": cannot open output file for writing");
  }
  std::uintmax_t bytes = 0;
  try {
    std::string error;
    vtkNew<vtkCallbackCommand> on_error;
    on_error->SetCallback(keep_first_error);
    on_error->SetClientData(&error);
    vtkNew<vtkExodusIIWriter> writer;
    writer->AddObserver(vtkCommand::ErrorEvent, on_error);
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(tree);
    writer->SetBlockIdArrayName("ElementBlockIds");
    writer->SetStoreDoubles(1);
    writer->IgnoreMetaDataWarningOn();
    if (writer->Write() != 1 || !error.empty())
      throw Error(path.string() + ": cannot write Exodus file" +
                  (error.empty() ? std::string() : " (" + error + ")"));
    bytes = detail::written_size(tmp, path);
  } catch (...) {
    remove_tmp();
    throw;
  }
  commit_temporary(tmp, path);
  return bytes;
}

}  // namespace octometric::io
