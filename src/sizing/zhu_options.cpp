#include "sizing/zhu_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/option_error.hpp"

namespace octometric::sizing {
namespace {

constexpr OptionError bad{"sizing"};

constexpr EnumName<ProximitySide> kProximitySides[] = {{ProximitySide::inside, "inside"},
                                                       {ProximitySide::outside, "outside"},
                                                       {ProximitySide::both, "both"}};

[[noreturn]] void bad_fixed(const std::string& text, const std::string& why) {
  throw BadOption("--sizing.fixed = " + text + ": " + why +
                  " (patch:ID[,ID…]:SIZE, box:X0,Y0,Z0,X1,Y1,Z1:SIZE or points:FILE:SIZE)");
}

// The whole of `text` as a finite double, or false.
bool to_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(out);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream s(text);
  while (std::getline(s, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

void check_growth(const std::string& key, double g) {
  if (!(std::isfinite(g) && g >= 1)) bad(key, g, ">= 1");
}

void check_limit(const std::string& key, double limit) {
  if (!(std::isfinite(limit) && limit >= 0)) bad(key, limit, ">= 0 (0: the octree's h_max)");
}

}  // namespace

const char* to_string(ProximitySide side) {
  return enum_name(kProximitySides, side);
}

ProximitySide parse_proximity_side(const std::string& text) {
  return parse_enum(kProximitySides, bad, "proximity-side", text);
}

FixedSize parse_fixed_size(const std::string& text) {
  const auto first = text.find(':');
  const auto last = text.rfind(':');
  if (first == std::string::npos || first == last) bad_fixed(text, "expected KIND:WHAT:SIZE");
  const std::string kind = text.substr(0, first);
  const std::string what = text.substr(first + 1, last - first - 1);
  FixedSize f;
  if (!to_double(text.substr(last + 1), f.size) || !(f.size > 0))
    bad_fixed(text, "the size must be a number > 0");
  if (kind == "patch" || kind == "patches") {
    f.kind = FixedSize::Kind::patches;
    for (const auto& id : split(what, ',')) {
      double v = 0;
      if (!to_double(id, v) || v < 0 || v != std::floor(v) || v > 2147483647.0)
        bad_fixed(text, "patch ids must be integers >= 0");
      f.patches.push_back(Index(v));
    }
    if (f.patches.empty()) bad_fixed(text, "no patch id");
  } else if (kind == "box") {
    f.kind = FixedSize::Kind::box;
    const auto c = split(what, ',');
    if (c.size() != 6) bad_fixed(text, "a box takes six numbers");
    double v[6];
    for (int k = 0; k < 6; ++k)
      if (!to_double(c[size_t(k)], v[k])) bad_fixed(text, "a box takes six numbers");
    f.box.min = Vec3(v[0], v[1], v[2]);
    f.box.max = Vec3(v[3], v[4], v[5]);
    if (f.box.empty()) bad_fixed(text, "the box's min corner must not exceed its max corner");
  } else if (kind == "points") {
    f.kind = FixedSize::Kind::points;
    f.file = what;
    if (f.file.empty()) bad_fixed(text, "no file");
  } else {
    bad_fixed(text, "unknown kind '" + kind + "'");
  }
  return f;
}

std::vector<Vec3> read_points_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw BadInput(file + ": cannot open the points file");
  std::vector<Vec3> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream s(line);
    std::string word;
    std::vector<double> v;
    while (s >> word) {
      double x = 0;
      if (!to_double(word, x))
        throw BadInput(file + ":" + std::to_string(number) + ": '" + word + "' is not a number");
      v.push_back(x);
    }
    if (v.empty()) continue;
    if (v.size() != 3)
      throw BadInput(file + ":" + std::to_string(number) + ": expected 'x y z', found " +
                     std::to_string(v.size()) + " numbers");
    points.emplace_back(v[0], v[1], v[2]);
  }
  if (in.bad()) throw BadInput(file + ": read error");
  return points;
}

void ZhuOptions::validate() const {
  for (const auto& f : fixed) parse_fixed_size(f);
  check_growth("fixed-growth", fixed_growth);
  check_limit("fixed-limit", fixed_limit);
  if (!(curvature_angle > 0 && curvature_angle < std::numbers::pi))
    bad("curvature-angle", to_degrees(curvature_angle), "in (0, 180) degrees");
  check_growth("curvature-growth", curvature_growth);
  check_limit("curvature-limit", curvature_limit);
  if (!(std::isfinite(proximity_cells) && proximity_cells > 0))
    bad("proximity-cells", proximity_cells, "> 0");
  check_growth("proximity-growth", proximity_growth);
  check_limit("proximity-limit", proximity_limit);
}

}  // namespace octometric::sizing
