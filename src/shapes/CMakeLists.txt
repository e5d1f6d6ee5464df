octometric_module(shapes SOURCES shapes.cpp DEPENDS octometric::surface)
