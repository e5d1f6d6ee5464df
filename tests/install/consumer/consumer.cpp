// A user's program: builds a torus, prepares it and checks its genus.
#include <octometric/shapes/shapes.hpp>
#include <octometric/surface/prepare_surface.hpp>

int main() {
  using namespace octometric;
  const auto torus = shapes::torus(3.0, 1.0, 48, 24);
  const auto s = surface::prepare_surface(torus, surface::Options{}, "torus");
  return (s.topology.components == 1 && s.topology.component[0].genus == 1) ? 0 : 1;
}
