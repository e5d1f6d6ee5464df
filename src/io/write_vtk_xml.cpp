#include "io/write_vtk_xml.hpp"

#include <system_error>

#include "core/error.hpp"
#include "core/output_files.hpp"

namespace octometric::io::detail {

void write_vtk_xml(vtkXMLWriter& writer, vtkDataObject* data, const std::filesystem::path& path) {
  const auto tmp = temporary_sibling(path);
  writer.SetFileName(tmp.c_str());
  writer.SetInputData(data);
  writer.SetDataModeToAppended();
  writer.EncodeAppendedDataOff();
  if (writer.Write() != 1) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(path.string() + ": cannot write VTK file");
  }
  commit_temporary(tmp, path);
}

}  // namespace octometric::io::detail
