#include "octree/frame.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace octometric::octree {

Frame Frame::around(const Box3& box, double padding) {
  if (!std::isfinite(padding) || padding < 0)
    throw BadOption("octree frame: padding must be finite and >= 0, got " +
                    std::to_string(padding));
  if (box.empty()) throw BadInput("octree frame: empty bounding box");
  if (!box.min.allFinite() || !box.max.allFinite())
    throw BadInput("octree frame: bounding box with non-finite coordinates");
  const double extent = box.extent().maxCoeff();
  if (!(extent > 0)) throw BadInput("octree frame: bounding box of zero size");
  Frame f;
  f.root_size = extent * (1 + 2 * padding);
  f.origin = box.center() - Vec3::Constant(0.5 * f.root_size);
  return f;
}

Box3 Frame::cell_box(const Octant& o) const {
  const double u = unit();
  const Vec3 lo(double(o.x), double(o.y), double(o.z));
  const double len = double(o.length());
  Box3 b;
  b.min = origin + u * lo;
  b.max = origin + u * (lo + Vec3::Constant(len));
  return b;
}

Vec3 Frame::cell_centre(const Octant& o) const {
  const double half = 0.5 * double(o.length());
  return origin + unit() * Vec3(double(o.x) + half, double(o.y) + half, double(o.z) + half);
}

bool Frame::to_index(const Vec3& p, std::uint32_t& x, std::uint32_t& y, std::uint32_t& z) const {
  const Vec3 t = (p - origin) / unit();
  std::uint32_t i[3];
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor(t[k]);
    if (!(f >= 0 && f < double(kRootLength))) return false;  // also rejects NaN
    i[k] = std::uint32_t(f);
  }
  x = i[0];
  y = i[1];
  z = i[2];
  return true;
}

int Frame::level_for_size(double size) const {
  int level = 0;
  while (level < kMaxLevel && cell_size(level + 1) >= size) ++level;
  return level;
}

}  // namespace octometric::octree
