# The TetGen bridge (doc/design.md: TetGen is linked only here): a quality tetrahedral
# mesh of the prepared surface sized by the metric field. The only module that includes
# tetgen.h or links libtet.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet tetgen REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(tetmesh SOURCES ${sources} DEPENDS octometric::metric octometric::octree
                  octometric::surface octometric::core
                  PRIVATE_DEPENDS ${TETGEN_LIBRARY})
# tetgen.h comes in as SYSTEM (its own warnings are not ours); TETLIBRARY as libtet was
# built, so that TetGen reports failures by throwing instead of calling exit().
target_include_directories(octometric_tetmesh SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(octometric_tetmesh PRIVATE TETLIBRARY)
