file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(skeleton SOURCES ${sources} DEPENDS octometric::octree octometric::spatial
                  octometric::core)
