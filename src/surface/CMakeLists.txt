file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
octometric_module(surface SOURCES ${sources} DEPENDS octometric::core)
