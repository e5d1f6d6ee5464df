# The only module that includes VTK.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(io SOURCES ${sources} DEPENDS octometric::surface octometric::curvature
                  octometric::octree octometric::metric
                  PRIVATE_DEPENDS ${VTK_LIBRARIES})
