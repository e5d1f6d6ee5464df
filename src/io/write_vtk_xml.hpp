#pragma once
// Internal to io: writes a VTK data object with an XML writer, atomically (a temporary
// file beside `path`, renamed into place), binary appended data.
#include <vtkDataObject.h>
#include <vtkXMLWriter.h>

#include <filesystem>

namespace octometric::io::detail {

/// Throws octometric::Error naming `path` if the writer fails; leaves no temporary.
void write_vtk_xml(vtkXMLWriter& writer, vtkDataObject* data, const std::filesystem::path& path);

}  // namespace octometric::io::detail
