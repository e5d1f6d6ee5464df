octometric_module(core
  SOURCES assert.cpp compact_vertices.cpp log.cpp memory.cpp output_files.cpp solid_angle.cpp summary.cpp
  DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
