# Size sources beyond the geometric metric (doc/design.md §6): Zhu's size functions and
# Quadros's source points, evaluated on the octree's leaves.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(sizing SOURCES ${sources} DEPENDS octometric::skeleton octometric::octree
                  octometric::spatial octometric::curvature octometric::surface octometric::core)
