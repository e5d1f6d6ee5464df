file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(octree SOURCES ${sources} DEPENDS octometric::spatial octometric::curvature
                  octometric::surface octometric::core)
