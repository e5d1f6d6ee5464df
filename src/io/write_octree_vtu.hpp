#pragma once
// Writes an octree as a VTK XML unstructured grid for ParaView: one hexahedron per leaf
// (corners shared between leaves), cell data `level`, `morton` and any number of extra
// per-leaf fields (class, flags, δ, τ, metric tensors as 9-component "Tensors", ...).
// Written atomically (temporary file renamed into place).
#include <filesystem>
#include <string>
#include <vector>

#include "octree/frame.hpp"
#include "octree/linear_octree.hpp"

namespace octometric::io {

/// A per-leaf array: `values` holds #leaves × components numbers, leaf-major.
struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;
  bool integer = false;  ///< written as Int32 (flags, classes) rather than Float64
};

void write_octree_vtu(const std::filesystem::path& path, const octree::Frame& frame,
                      const octree::LinearOctree& tree, const std::vector<CellField>& fields);

/// The same for any set of cells (a subset of the leaves: the skeleton cells, say); the
/// fields are per cell of `cells`.
void write_cells_vtu(const std::filesystem::path& path, const octree::Frame& frame,
                     const std::vector<octree::Octant>& cells,
                     const std::vector<CellField>& fields);

}  // namespace octometric::io
