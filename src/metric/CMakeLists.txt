file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(metric SOURCES ${sources} DEPENDS octometric::skeleton octometric::octree
                  octometric::spatial octometric::curvature octometric::surface octometric::core)
