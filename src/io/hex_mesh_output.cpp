#include "io/hex_mesh_output.hpp"

#include <set>
#include <string>
#include <system_error>

#include "core/error.hpp"

namespace octometric::io::detail {
namespace {

template <class Rows>
void check_ids(const Rows& ids, Eigen::Index points, const std::string& who, const char* what) {
  if (ids.size() == 0) return;
  if (ids.minCoeff() < 0 || ids.maxCoeff() >= points)
    throw InternalError(who + ": a " + what + " corner is not one of the " +
                        std::to_string(points) + " points");
}

}  // namespace

void check_hex_mesh_data(const HexMeshData& mesh, const char* who) {
  const std::string w(who);
  if (mesh.V == nullptr || mesh.H == nullptr) throw InternalError(w + ": no points or no hexes");
  check_ids(*mesh.H, mesh.V->rows(), w, "hex");
  if (mesh.boundary != nullptr) check_ids(*mesh.boundary, mesh.V->rows(), w, "boundary quad");
  const size_t hexes = size_t(mesh.H->rows());
  std::set<std::string> names;
  for (const auto& f : mesh.hex_fields) {
    if (f.components != 1)
      throw InternalError(w + ": field '" + f.name + "' has " + std::to_string(f.components) +
                          " components, not 1");
    if (f.values.size() != hexes)
      throw InternalError(w + ": field '" + f.name + "' has " + std::to_string(f.values.size()) +
                          " values for " + std::to_string(hexes) + " hexes");
    if (f.name.empty() || f.name.find_first_of("\"\n\r") != std::string::npos)
      throw InternalError(w + ": field name '" + f.name +
                          "' is empty or holds a quote or a line end");
    if (!names.insert(f.name).second)
      throw InternalError(w + ": two fields are named '" + f.name + "'");
  }
}

std::uintmax_t written_size(const std::filesystem::path& file,
                            const std::filesystem::path& target) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (ec || bytes == 0)
    throw Error(target.string() + ": output file missing or empty after writing" +
                (ec ? " (" + ec.message() + ")" : std::string()));
  return bytes;
}

}  // namespace octometric::io::detail
