#include "metric/field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "octree/leaf_search.hpp"

namespace octometric::metric {
namespace {

// Batches at least this large are looked up in Morton order (below it the sort does not
// pay).
constexpr size_t kMortonBatch = size_t(1) << 14;

// The indices of `points` in Morton order of their cells at the frame's finest level
// (an LSD radix sort, 4 passes of 8 bits, of the top 32 bits of the 63-bit point key;
// ties and points outside the frame keep their input order), so that consecutive lookups
// walk neighbouring leaves.
std::vector<std::uint32_t> morton_order(const octree::Frame& frame, std::span<const Vec3> points) {
  const size_t n = points.size();
  std::vector<std::uint32_t> key(n), order(n), next(n);
  const std::ptrdiff_t sn = std::ptrdiff_t(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    std::uint32_t x = 0, y = 0, z = 0;
    const bool in = frame.to_index(points[size_t(i)], x, y, z);
    key[size_t(i)] = in ? std::uint32_t(octree::leaf_search::point_key(x, y, z) >> 31) : 0;
  }
  for (size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  for (int shift = 0; shift < 32; shift += 8) {
    std::array<size_t, 257> start{};
    for (const std::uint32_t i : order) ++start[((key[i] >> shift) & 0xff) + 1];
    for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    for (const std::uint32_t i : order) next[start[(key[i] >> shift) & 0xff]++] = i;
    order.swap(next);
  }
  return order;
}

constexpr char kMagic[8] = {'O', 'M', 'F', 'I', 'E', 'L', 'D', '\0'};
constexpr std::uint32_t kVersion = 3;  // 1: without provenance, 2: without scale; still read
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 5 * 8 + 8;
constexpr size_t kLeafBytes = 16 + 6 * 8;

std::uint64_t fnv1a(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= std::uint8_t(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <typename T>
T get(const std::string& in, size_t& at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

}  // namespace

// Per leaf, ids of its 8 corners (bit 0 → +x, bit 1 → +y, bit 2 → +z) into `log`.
struct MetricField::Corners {
  std::vector<std::array<Index, 8>> ids;
  std::vector<Packed> log;
  /// Exterior leaves on whose faces or edges smaller leaves have corners (virtual_rows
  /// below): per leaf its row in `nodes`, or -1.
  std::vector<std::int32_t> virtual_row;
  /// Per such leaf, the 3×3×3 nodes of its 2×2×2 virtual children (x fastest): the
  /// corner's index where a corner sits there, else -1 (the leaf's own trilinear value).
  std::vector<std::array<Index, 27>> nodes;
};

MetricField::MetricField(octree::Frame frame, octree::LinearOctree tree,
                         std::vector<Metric> metrics, double h_inf,
                         std::vector<Provenance> provenance, double scale)
    : frame_(frame),
      tree_(std::move(tree)),
      metrics_(std::move(metrics)),
      provenance_(std::move(provenance)),
      h_inf_(h_inf),
      scale_(scale),
      outside_(Metric::identity_scaled(h_inf)),
      corners_once_(std::make_unique<std::once_flag>()) {
  if (metrics_.size() != size_t(tree_.size()))
    throw InternalError("MetricField: " + std::to_string(metrics_.size()) + " metrics for " +
                        std::to_string(tree_.size()) + " leaves");
  if (provenance_.empty()) provenance_.assign(metrics_.size(), Provenance::unknown);
  if (provenance_.size() != metrics_.size())
    throw InternalError("MetricField: " + std::to_string(provenance_.size()) +
                        " provenance labels for " + std::to_string(metrics_.size()) + " leaves");
  if (!(std::isfinite(scale_) && scale_ > 0))
    throw InternalError("MetricField: scale " + std::to_string(scale_) + " not finite and > 0");
  locator_ = octree::LeafLocator(tree_);
}

MetricField::MetricField(MetricField&&) noexcept = default;
MetricField::~MetricField() = default;

namespace {

// A leaf corner in index space.
struct CornerKey {
  std::uint32_t x, y, z;
  auto operator<=>(const CornerKey&) const = default;
};

// Corner k of leaf o (bit 0 → +x, bit 1 → +y, bit 2 → +z).
CornerKey corner_key(const octree::Octant& o, int k) {
  const std::uint32_t l = o.length();
  return CornerKey{o.x + ((k & 1) ? l : 0), o.y + ((k & 2) ? l : 0), o.z + ((k & 4) ? l : 0)};
}

// The distinct corners of all leaves, sorted: the corner table's rows.
std::vector<CornerKey> sorted_corner_keys(const std::vector<octree::Octant>& leaves) {
  std::vector<CornerKey> keys;
  keys.reserve(8 * leaves.size());
  for (const auto& o : leaves)
    for (int k = 0; k < 8; ++k) keys.push_back(corner_key(o, k));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

// Per leaf, the ids of its 8 corners in `keys`.
std::vector<std::array<Index, 8>> leaf_corner_ids(const std::vector<octree::Octant>& leaves,
                                                  const std::vector<CornerKey>& keys) {
  const std::ptrdiff_t n = std::ptrdiff_t(leaves.size());
  std::vector<std::array<Index, 8>> ids(leaves.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    for (int k = 0; k < 8; ++k)
      ids[size_t(i)][size_t(k)] =
          Index(std::lower_bound(keys.begin(), keys.end(), corner_key(leaves[size_t(i)], k)) -
                keys.begin());
  return ids;
}

// The distinct leaves around a corner (those holding the 8 unit cells at it), ascending;
// where the solid meets the outside, the solid's leaves alone: exterior leaves
// (I / h_inf²) would coarsen the surface's sizes (only with provenance recorded).
// Returns how many of `around` are set.
int leaves_around_corner(const CornerKey& key, const octree::LinearOctree& tree,
                         const octree::LeafLocator& locator,
                         const std::vector<Provenance>& provenance, std::array<Index, 8>& around) {
  int count = 0;
  for (int d = 0; d < 8; ++d) {
    const std::int64_t x = std::int64_t(key.x) - ((d & 1) ? 1 : 0);
    const std::int64_t y = std::int64_t(key.y) - ((d & 2) ? 1 : 0);
    const std::int64_t z = std::int64_t(key.z) - ((d & 4) ? 1 : 0);
    if (x < 0 || y < 0 || z < 0 || x >= octree::kRootLength || y >= octree::kRootLength ||
        z >= octree::kRootLength)
      continue;
    const Index leaf = locator.find(tree, std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
    if (std::find(around.begin(), around.begin() + count, leaf) == around.begin() + count)
      around[size_t(count++)] = leaf;
  }
  bool solid = false;
  for (int a = 0; a < count; ++a)
    solid = solid || provenance[size_t(around[size_t(a)])] != Provenance::exterior;
  if (solid) {
    int kept = 0;
    for (int a = 0; a < count; ++a)
      if (provenance[size_t(around[size_t(a)])] != Provenance::exterior)
        around[size_t(kept++)] = around[size_t(a)];
    count = kept;
  }
  for (int a = 1; a < count; ++a)  // ascending: a fixed order of the sum
    for (int b = a; b > 0 && around[size_t(b - 1)] > around[size_t(b)]; --b)
      std::swap(around[size_t(b - 1)], around[size_t(b)]);
  return count;
}

// The leaf a corner hangs on: among the first `count` of `around`, the largest (then the
// lowest id) that does not have `key` as one of its corners, or -1 for a regular corner.
Index hanging_on_leaf(const CornerKey& key, const std::vector<octree::Octant>& leaves,
                      const std::array<Index, 8>& around, int count) {
  Index on = -1;
  for (int a = 0; a < count; ++a) {
    const auto& o = leaves[size_t(around[size_t(a)])];
    const std::uint32_t l = o.length();
    const bool is_corner = (key.x == o.x || key.x == o.x + l) &&
                           (key.y == o.y || key.y == o.y + l) && (key.z == o.z || key.z == o.z + l);
    if (!is_corner && (on < 0 || o.level < leaves[size_t(on)].level)) on = around[size_t(a)];
  }
  return on;
}

// Regular corners: the mean of log M over the leaves around them, into `log`. Returns,
// per corner, the leaf it hangs on (-1 for a regular one, whose `log` is set).
std::vector<Index> average_regular_corners(const std::vector<CornerKey>& keys,
                                           const octree::LinearOctree& tree,
                                           const octree::LeafLocator& locator,
                                           const std::vector<Provenance>& provenance,
                                           const std::vector<Packed>& leaf_log,
                                           std::vector<Packed>& log) {
  const auto& leaves = tree.leaves();
  const std::ptrdiff_t m = std::ptrdiff_t(keys.size());
  std::vector<Index> hanging_on(size_t(m), -1);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < m; ++k) {
    const CornerKey& key = keys[size_t(k)];
    std::array<Index, 8> around;
    const int count = leaves_around_corner(key, tree, locator, provenance, around);
    const Index on = hanging_on_leaf(key, leaves, around, count);
    hanging_on[size_t(k)] = on;
    if (on >= 0) continue;
    Packed mean{};
    for (int a = 0; a < count; ++a)
      for (int q = 0; q < 6; ++q) mean[size_t(q)] += leaf_log[size_t(around[size_t(a)])][size_t(q)];
    for (auto& v : mean) v /= double(count);
    log[size_t(k)] = mean;
  }
  return hanging_on;
}

// Hanging corners: the trilinear interpolation of log M over the corners of the leaf
// they hang on, coarsest constraining leaf first: that leaf's own corners are regular or
// hang on a still larger leaf, done in an earlier batch.
void interpolate_hanging_corners(const std::vector<CornerKey>& keys,
                                 const std::vector<octree::Octant>& leaves,
                                 const std::vector<Index>& hanging_on,
                                 const std::vector<std::array<Index, 8>>& ids,
                                 std::vector<Packed>& log) {
  std::vector<std::pair<int, Index>> hanging;  // (level of the leaf it hangs on, corner)
  for (Index k = 0; k < Index(keys.size()); ++k)
    if (hanging_on[size_t(k)] >= 0)
      hanging.emplace_back(leaves[size_t(hanging_on[size_t(k)])].level, k);
  std::sort(hanging.begin(), hanging.end());
  for (size_t first = 0; first < hanging.size();) {
    size_t last = first;
    while (last < hanging.size() && hanging[last].first == hanging[first].first) ++last;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t h = std::ptrdiff_t(first); h < std::ptrdiff_t(last); ++h) {
      const Index k = hanging[size_t(h)].second;
      const Index on = hanging_on[size_t(k)];
      const auto& o = leaves[size_t(on)];
      const CornerKey& key = keys[size_t(k)];
      const double l = double(o.length());
      const double t[3] = {(double(key.x) - double(o.x)) / l, (double(key.y) - double(o.y)) / l,
                           (double(key.z) - double(o.z)) / l};
      Packed v{};
      for (int q = 0; q < 8; ++q) {
        const double w =
            ((q & 1) ? t[0] : 1 - t[0]) * ((q & 2) ? t[1] : 1 - t[1]) * ((q & 4) ? t[2] : 1 - t[2]);
        if (w == 0) continue;
        const Packed& corner_log = log[size_t(ids[size_t(on)][size_t(q)])];
        for (int r = 0; r < 6; ++r) v[size_t(r)] += w * corner_log[size_t(r)];
      }
      log[size_t(k)] = v;
    }
    first = last;
  }
}

// The 27 nodes of exterior leaf o's virtual children that are corners of the table, by
// index (-1 where none is); false when none but o's own 8 corners is.
bool virtual_nodes(const octree::Octant& o, const std::vector<CornerKey>& keys,
                   std::array<Index, 27>& nodes) {
  const std::uint32_t half = o.length() / 2;
  bool any = false;
  for (int n = 0; n < 27; ++n) {
    const int i = n % 3, j = (n / 3) % 3, k = n / 9;
    const CornerKey key{o.x + std::uint32_t(i) * half, o.y + std::uint32_t(j) * half,
                        o.z + std::uint32_t(k) * half};
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    nodes[size_t(n)] = it != keys.end() && *it == key ? Index(it - keys.begin()) : -1;
    const bool own_corner = i != 1 && j != 1 && k != 1;
    any = any || (!own_corner && nodes[size_t(n)] >= 0);
  }
  return any;
}

// Where the solid meets the outside a regular corner averages the solid's leaves only,
// so a corner that a smaller solid leaf has on a larger exterior leaf's face or edge is
// not that leaf's interpolation there. Such an exterior leaf is interpolated over its
// 2×2×2 virtual children instead, whose nodes are those corners where they exist: the two
// sides of its faces then agree (2:1 across faces), and the solid keeps its own values.
// Fills row (per leaf) and nodes (rows in leaf order).
void virtual_rows(const std::vector<octree::Octant>& leaves,
                  const std::vector<Provenance>& provenance, const std::vector<CornerKey>& keys,
                  std::vector<std::int32_t>& row, std::vector<std::array<Index, 27>>& rows) {
  const std::ptrdiff_t n = std::ptrdiff_t(leaves.size());
  std::vector<char> has(leaves.size(), 0);  // a flag per leaf, the 27 nodes only per row
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const octree::Octant& o = leaves[size_t(i)];
    std::array<Index, 27> nodes;
    has[size_t(i)] = provenance[size_t(i)] == Provenance::exterior && o.length() >= 2 &&
                     virtual_nodes(o, keys, nodes);
  }
  row.assign(leaves.size(), -1);
  std::vector<Index> leaf_of;
  for (size_t i = 0; i < leaves.size(); ++i)
    if (has[i]) {
      row[i] = std::int32_t(leaf_of.size());
      leaf_of.push_back(Index(i));
    }
  rows.resize(leaf_of.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t r = 0; r < std::ptrdiff_t(rows.size()); ++r)
    virtual_nodes(leaves[size_t(leaf_of[size_t(r)])], keys, rows[size_t(r)]);
}

// Σ_k w_k(t) v_k, w_k the trilinear weight at t of the unit cube's corner k (bit 0 → +x,
// bit 1 → +y, bit 2 → +z).
Packed trilinear(const std::array<Packed, 8>& v, const Vec3& t) {
  Packed s{};
  for (int k = 0; k < 8; ++k) {
    const double w = ((k & 1) ? t.x() : 1 - t.x()) * ((k & 2) ? t.y() : 1 - t.y()) *
                     ((k & 4) ? t.z() : 1 - t.z());
    for (int q = 0; q < 6; ++q) s[size_t(q)] += w * v[size_t(k)][size_t(q)];
  }
  return s;
}

}  // namespace

// A corner inside a face or an edge of a larger leaf (a hanging corner) takes that
// leaf's interpolation there, so the two sides of a 2:1 face agree; the others take the
// mean of log M over the leaves touching them.
const MetricField::Corners& MetricField::corners() const {
  std::call_once(*corners_once_, [this] {
    auto c = std::make_unique<Corners>();
    const auto& leaves = tree_.leaves();
    const std::ptrdiff_t n = std::ptrdiff_t(leaves.size());
    const std::vector<CornerKey> keys = sorted_corner_keys(leaves);
    std::vector<Packed> leaf_log(leaves.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) leaf_log[size_t(i)] = metrics_[size_t(i)].log_packed();
    c->ids = leaf_corner_ids(leaves, keys);
    c->log.resize(keys.size());
    const std::vector<Index> hanging_on =
        average_regular_corners(keys, tree_, locator_, provenance_, leaf_log, c->log);
    interpolate_hanging_corners(keys, leaves, hanging_on, c->ids, c->log);
    virtual_rows(leaves, provenance_, keys, c->virtual_row, c->nodes);
    corners_ = std::move(c);
  });
  return *corners_;
}

// s² M per leaf, and the corner logs (if built) plus 2 ln s · I, so that both
// interpolations of the copy are s² times this field's.
MetricField MetricField::scaled_lengths(double s) const {
  if (!(std::isfinite(s) && s > 0))
    throw InternalError("MetricField::scaled_lengths: factor " + std::to_string(s));
  std::vector<Metric> metrics(metrics_.size());
  const std::ptrdiff_t n = std::ptrdiff_t(metrics_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) metrics[size_t(i)] = metrics_[size_t(i)].scaled(s * s);
  MetricField out(frame_, tree_, std::move(metrics), h_inf_ / s, provenance_, scale_ * s);
  out.outside_ = outside_.scaled(s * s);
  const Corners& mine = corners();
  auto c = std::make_unique<Corners>();
  c->ids = mine.ids;
  c->log = mine.log;
  c->virtual_row = mine.virtual_row;
  c->nodes = mine.nodes;
  const double shift = 2 * std::log(s);
  for (auto& l : c->log)
    for (int q = 0; q < 3; ++q) l[size_t(q)] += shift;  // xx, yy, zz: the diagonal
  std::call_once(*out.corners_once_, [&] { out.corners_ = std::move(c); });
  return out;
}

Metric MetricField::metric_at(const Vec3& p, Interpolation how) const {
  std::uint32_t x, y, z;
  if (!frame_.to_index(p, x, y, z)) return outside_;
  return metric_in_leaf(p, locator_.find(tree_, x, y, z), how);
}

Metric MetricField::metric_in_leaf(const Vec3& p, Index leaf, Interpolation how) const {
  if (how == Interpolation::cell) return metrics_[size_t(leaf)];
  const auto& c = corners();
  const auto& o = tree_.leaf(leaf);
  const Vec3 t =
      ((p - frame_.origin) / frame_.unit() - Vec3(double(o.x), double(o.y), double(o.z))) /
      double(o.length());
  std::array<Packed, 8> own;
  for (int k = 0; k < 8; ++k) own[size_t(k)] = c.log[size_t(c.ids[size_t(leaf)][size_t(k)])];
  const std::int32_t row = c.virtual_row[size_t(leaf)];
  if (row < 0) return Metric::exp(trilinear(own, t));
  // The virtual child holding t, and trilinear over its 8 nodes.
  int child[3];
  Vec3 u;
  for (int a = 0; a < 3; ++a) {
    child[a] = t[a] >= 0.5 ? 1 : 0;
    u[a] = 2 * t[a] - child[a];
  }
  std::array<Packed, 8> node;
  for (int k = 0; k < 8; ++k) {
    const int i = child[0] + (k & 1), j = child[1] + ((k >> 1) & 1), l = child[2] + ((k >> 2) & 1);
    const Index id = c.nodes[size_t(row)][size_t(i + 3 * j + 9 * l)];
    node[size_t(k)] = id >= 0 ? c.log[size_t(id)] : trilinear(own, Vec3(i, j, l) / 2);
  }
  return Metric::exp(trilinear(node, u));
}

double MetricField::size_at(const Vec3& p, Interpolation how) const {
  return metric_at(p, how).h_min();
}

Provenance MetricField::provenance_at(const Vec3& p) const {
  std::uint32_t x, y, z;
  if (!frame_.to_index(p, x, y, z)) return Provenance::exterior;
  return provenance_[size_t(locator_.find(tree_, x, y, z))];
}

void MetricField::metrics_at(std::span<const Vec3> points, std::span<Metric> out,
                             Interpolation how) const {
  if (out.size() != points.size())
    throw InternalError("MetricField::metrics_at: output size differs from the point count");
  if (how == Interpolation::log_euclidean) corners();  // built once, before the threads
  const std::ptrdiff_t n = std::ptrdiff_t(points.size());
  if (points.size() < kMortonBatch || points.size() > std::numeric_limits<std::uint32_t>::max()) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) out[size_t(i)] = metric_at(points[size_t(i)], how);
    return;
  }
  const std::vector<std::uint32_t> order = morton_order(frame_, points);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const size_t j = order[size_t(i)];
    out[j] = metric_at(points[j], how);
  }
}

void MetricField::metrics_at(std::span<const Vec3> points, std::span<Metric> out, Interpolation how,
                             std::span<Index> leaf_hint) const {
  if (out.size() != points.size() || leaf_hint.size() != points.size())
    throw InternalError("MetricField::metrics_at: output or hint size differs from the points");
  if (how == Interpolation::log_euclidean) corners();  // built once, before the threads
  const std::ptrdiff_t n = std::ptrdiff_t(points.size());
  const Index leaves = Index(tree_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3& p = points[size_t(i)];
    std::uint32_t x, y, z;
    if (!frame_.to_index(p, x, y, z)) {
      out[size_t(i)] = outside_;
      continue;
    }
    Index& leaf = leaf_hint[size_t(i)];
    bool inside = leaf >= 0 && leaf < leaves;
    if (inside) {
      const auto& o = tree_.leaf(leaf);
      const std::uint32_t l = o.length();
      inside = x - o.x < l && y - o.y < l && z - o.z < l;  // unsigned: also x >= o.x
    }
    if (!inside) leaf = locator_.find(tree_, x, y, z);
    out[size_t(i)] = metric_in_leaf(p, leaf, how);
  }
}

void MetricField::save(const std::filesystem::path& path) const {
  std::string buf;
  const size_t n = metrics_.size();
  buf.reserve(kHeaderBytes + n * (kLeafBytes + 1) + 8);
  buf.append(kMagic, 8);
  put<std::uint32_t>(buf, kVersion);
  put<std::uint32_t>(buf, 0);
  for (int k = 0; k < 3; ++k) put<double>(buf, frame_.origin[k]);
  put<double>(buf, frame_.root_size);
  put<double>(buf, h_inf_);
  put<std::uint64_t>(buf, n);
  for (const auto& o : tree_.leaves()) {
    put<std::uint32_t>(buf, o.x);
    put<std::uint32_t>(buf, o.y);
    put<std::uint32_t>(buf, o.z);
    put<std::uint32_t>(buf, std::uint32_t(o.level));
  }
  for (const auto& m : metrics_)
    for (const double v : m.m) put<double>(buf, v);
  for (const auto p : provenance_) put<std::uint8_t>(buf, std::uint8_t(p));
  put<double>(buf, scale_);
  put<std::uint64_t>(buf, fnv1a(buf.data(), buf.size()));
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(buf.data(), std::streamsize(buf.size())); });
}

MetricField MetricField::load(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(name + ": cannot open metric field file");
  const std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < kHeaderBytes + 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    throw BadInput(name + ": not an octometric metric field (.omf) file");
  size_t at = 8;
  const auto version = get<std::uint32_t>(buf, at);
  if (version < 1 || version > kVersion)
    throw BadInput(name + ": metric field format version " + std::to_string(version) +
                   " (this build reads version " + std::to_string(kVersion) + ")");
  at += 4;
  octree::Frame frame;
  for (int k = 0; k < 3; ++k) frame.origin[k] = get<double>(buf, at);
  frame.root_size = get<double>(buf, at);
  const double h_inf = get<double>(buf, at);
  const auto n = get<std::uint64_t>(buf, at);
  const size_t leaf_bytes = kLeafBytes + (version >= 2 ? 1 : 0);
  const size_t trailer = (version >= 3 ? 8 : 0) + 8;  // the scale, the digest
  if (buf.size() < kHeaderBytes + trailer ||
      n > (buf.size() - kHeaderBytes - trailer) / leaf_bytes ||
      buf.size() != kHeaderBytes + n * leaf_bytes + trailer)
    throw BadInput(name + ": truncated or padded: " + std::to_string(buf.size()) + " bytes for " +
                   std::to_string(n) + " leaves");
  const size_t body = buf.size() - 8;
  size_t digest_at = body;
  if (get<std::uint64_t>(buf, digest_at) != fnv1a(buf.data(), body))
    throw BadInput(name + ": checksum mismatch: the file is corrupted");
  std::vector<octree::Octant> leaves(n);
  for (auto& o : leaves) {
    o.x = get<std::uint32_t>(buf, at);
    o.y = get<std::uint32_t>(buf, at);
    o.z = get<std::uint32_t>(buf, at);
    const auto level = get<std::uint32_t>(buf, at);
    if (level > std::uint32_t(octree::kMaxLevel))
      throw BadInput(name + ": leaf level " + std::to_string(level) + " out of range");
    o.level = std::int8_t(level);
  }
  std::vector<Metric> metrics(n);
  for (auto& m : metrics)
    for (auto& v : m.m) v = get<double>(buf, at);
  std::vector<Provenance> provenance(n, Provenance::unknown);
  if (version >= 2)
    for (auto& p : provenance) {
      const auto v = get<std::uint8_t>(buf, at);
      if (v >= kProvenanceCount && v != std::uint8_t(Provenance::unknown))
        throw BadInput(name + ": provenance label " + std::to_string(v) + " out of range");
      p = Provenance(v);
    }
  const double scale = version >= 3 ? get<double>(buf, at) : 1.0;
  if (!(std::isfinite(scale) && scale > 0))
    throw BadInput(name + ": scale " + std::to_string(scale) + " not finite and > 0");
  if (!(frame.root_size > 0) || !(h_inf > 0))
    throw BadInput(name + ": invalid frame or size at infinity");
  octree::LinearOctree tree;
  try {
    tree = octree::LinearOctree(std::move(leaves));
  } catch (const Error& e) {
    throw BadInput(name + ": the leaves do not form an octree (" + e.what() + ")");
  }
  return MetricField(frame, std::move(tree), std::move(metrics), h_inf, std::move(provenance),
                     scale);
}

}  // namespace octometric::metric
