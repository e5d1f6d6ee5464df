// Writes a shape built in code as a binary STL, for cases and benchmarks.
//   make_shape torus R r n_u n_v OUT.stl
//   make_shape sphere r subdivisions OUT.stl
//   make_shape box lx ly lz n OUT.stl
//   make_shape cylinder r length n_around n_along OUT.stl
//   make_shape plates L t gap OUT.stl     (two L x L x t plates, a gap apart along z)
#include <iostream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

int main(int argc, char** argv) {
  using namespace octometric;
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    auto num = [&](size_t i) { return std::stod(a.at(i)); };
    auto count = [&](size_t i) { return std::stoi(a.at(i)); };
    surface::TriangleMesh m;
    std::string out;
    if (a.size() == 6 && a[0] == "torus") {
      m = shapes::torus(num(1), num(2), count(3), count(4));
      out = a[5];
    } else if (a.size() == 4 && a[0] == "sphere") {
      m = shapes::icosphere(num(1), count(2));
      out = a[3];
    } else if (a.size() == 6 && a[0] == "box") {
      m = shapes::box(Vec3::Zero(), Vec3(num(1), num(2), num(3)), count(4));
      out = a[5];
    } else if (a.size() == 6 && a[0] == "cylinder") {
      m = shapes::cylinder(num(1), num(2), count(3), count(4));
      out = a[5];
    } else if (a.size() == 5 && a[0] == "plates") {
      // Two square plates L x L x t, a gap g apart along z.
      const double L = num(1), t = num(2), g = num(3);
      m = shapes::concatenate(shapes::box(Vec3(0, 0, 0), Vec3(L, L, t), 4),
                              shapes::box(Vec3(0, 0, t + g), Vec3(L, L, 2 * t + g), 4));
      out = a[4];
    } else {
      std::cerr << "usage: make_shape torus R r n_u n_v OUT.stl | sphere r subdivisions OUT.stl |"
                   " box lx ly lz n OUT.stl | cylinder r length n_around n_along OUT.stl |"
                   " plates L t gap OUT.stl\n";
      return 2;
    }
    surface::write_stl_binary(out, m);
    std::cout << out << ": " << m.num_triangles() << " triangles\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "make_shape: error: " << e.what() << "\n";
    return 1;
  }
}
