file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(pipeline SOURCES ${sources} DEPENDS octometric::io octometric::tetmesh octometric::hexmesh octometric::sizing octometric::metric octometric::skeleton octometric::octree octometric::curvature
                  octometric::surface octometric::core)
