#include "surface/weld.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/assert.hpp"
#include "core/compact_vertices.hpp"
#include "core/disjoint_sets.hpp"

namespace octometric::surface {
namespace {

std::uint64_t mix(std::uint64_t h) {  // splitmix64 finaliser
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

std::uint64_t hash3(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return mix(x * 0x9e3779b97f4a7c15ULL ^ y * 0xc2b2ae3d27d4eb4fULL ^ z * 0x165667b19e3779f9ULL);
}

// Open-addressing table (linear probing) of ids whose keys live elsewhere: the caller
// says how to compare. A slot keeps the low 32 hash bits, enough to skip most foreign
// keys and to rehash without the keys. Grows with its content, so a soup of 3M
// vertices with 0.5M positions gets a table of 0.5M-position size.
class IdTable {
 public:
  explicit IdTable(size_t expected) { reset(std::bit_ceil(std::max<size_t>(64, 2 * expected))); }

  // Id stored under an equal key, or `id` after inserting it.
  template <class Equal>
  Index find_or_insert(std::uint64_t h, Index id, Equal&& equal) {
    const auto tag = static_cast<std::uint32_t>(h);
    for (size_t i = tag & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.id < 0) {
        s = Slot{tag, id};
        if (2 * ++size_ > slots_.size()) grow();
        return id;
      }
      if (s.tag == tag && equal(s.id)) return s.id;
    }
  }
  void prefetch(std::uint64_t h) const {
    __builtin_prefetch(&slots_[static_cast<std::uint32_t>(h) & mask_]);
  }
  template <class Equal>
  Index find(std::uint64_t h, Equal&& equal) const {
    const auto tag = static_cast<std::uint32_t>(h);
    for (size_t i = tag & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.id < 0) return -1;
      if (s.tag == tag && equal(s.id)) return s.id;
    }
  }

 private:
  struct Slot {
    std::uint32_t tag;
    Index id;
  };
  void reset(size_t cap) {
    slots_.assign(cap, Slot{0, -1});
    mask_ = cap - 1;
  }
  void grow() {
    OM_ASSERT(slots_.size() < (size_t(1) << 31), "weld hash table too large");
    std::vector<Slot> old;
    old.swap(slots_);
    reset(2 * old.size());
    for (const Slot& s : old)
      if (s.id >= 0) {
        size_t i = s.tag & mask_;
        while (slots_[i].id >= 0) i = (i + 1) & mask_;
        slots_[i] = s;
      }
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

std::uint64_t bits(double x) {
  x += 0.0;  // -0.0 and +0.0 weld
  return std::bit_cast<std::uint64_t>(x);
}

using Cell = std::array<std::int64_t, 3>;

constexpr size_t kPrefetch = 16;  // table look-ups issued ahead of use

Cell cell_of(const double* p, double inv_cell) {
  constexpr double limit = 4.0e18;  // keeps neighbour offsets inside int64
  Cell c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::int64_t>(std::clamp(std::floor(p[k] * inv_cell), -limit, limit));
  return c;
}

std::uint64_t hash_cell(const Cell& c) {
  return hash3(static_cast<std::uint64_t>(c[0]), static_cast<std::uint64_t>(c[1]),
               static_cast<std::uint64_t>(c[2]));
}

// Pass 1 of the weld: exact duplicates (most of an STL soup) collapse onto their first
// copy (parent[v] = that copy), so the tolerance pass sees each position once. Returns
// the used, finite vertices that are first copies, ascending.
std::vector<Index> collapse_exact_duplicates(const TriangleMesh& mesh,
                                             const std::vector<Index>& used_old2new,
                                             std::vector<Index>& parent) {
  const Index nV = mesh.num_vertices();
  auto finite = [&](Index v) {
    return std::isfinite(mesh.V(v, 0)) && std::isfinite(mesh.V(v, 1)) &&
           std::isfinite(mesh.V(v, 2));
  };
  std::vector<Index> unique;
  unique.reserve(static_cast<size_t>(nV));
  // Hashes first, so the table slot of a vertex a few steps ahead can be prefetched:
  // the inserts are bound by memory latency, not by arithmetic.
  std::vector<std::uint64_t> hash(static_cast<size_t>(nV), 0);
  std::vector<Index> todo;
  todo.reserve(static_cast<size_t>(nV));
  for (Index v = 0; v < nV; ++v) {
    parent[v] = v;
    if (used_old2new[v] < 0 || !finite(v)) continue;
    const double* p = &mesh.V(v, 0);
    hash[v] = hash3(bits(p[0]), bits(p[1]), bits(p[2]));
    todo.push_back(v);
  }
  IdTable table(todo.size() / 8);
  for (size_t i = 0; i < todo.size(); ++i) {
    if (i + kPrefetch < todo.size()) table.prefetch(hash[todo[i + kPrefetch]]);
    const Index v = todo[i];
    const double* p = &mesh.V(v, 0);
    const Index rep = table.find_or_insert(hash[v], v, [&](Index w) {
      const double* q = &mesh.V(w, 0);
      return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
    });
    parent[v] = rep;
    if (rep == v) unique.push_back(v);
  }
  return unique;
}

constexpr double kCell = 8;  // hash grid cell = kCell × tolerance

// The distinct positions `unique` bucketed into a hash grid of cells kCell × tolerance:
// per cell a list threaded through `next`, found by its key through `table`.
struct CellGrid {
  struct Entry {
    Cell key;
    Index head;  // first vertex of the cell's list in `next`
  };
  explicit CellGrid(size_t positions) : table(positions) {}
  std::vector<Entry> cells;
  std::vector<Index> next;  // #V: the next vertex of the same cell, -1 at the end
  std::vector<Cell> key;    // per entry of `unique`: its cell
  IdTable table;            // cell key -> index in `cells`
};

// Buckets the positions (table look-ups prefetched); each cell's list runs in reverse
// order of `unique`, the last position first.
void bucket_positions(const TriangleMesh& mesh, const std::vector<Index>& unique, double inv_cell,
                      CellGrid& grid) {
  const size_t nU = unique.size();
  grid.next.assign(static_cast<size_t>(mesh.num_vertices()), -1);
  grid.key.resize(nU);
  std::vector<std::uint64_t> hash(nU);
  for (size_t i = 0; i < nU; ++i) {
    grid.key[i] = cell_of(&mesh.V(unique[i], 0), inv_cell);
    hash[i] = hash_cell(grid.key[i]);
  }
  for (size_t i = 0; i < nU; ++i) {
    if (i + kPrefetch < nU) grid.table.prefetch(hash[i + kPrefetch]);
    const Index v = unique[i];
    const Index id =
        grid.table.find_or_insert(hash[i], static_cast<Index>(grid.cells.size()),
                                  [&](Index c) { return grid.cells[c].key == grid.key[i]; });
    if (id == static_cast<Index>(grid.cells.size())) {
      grid.cells.push_back({grid.key[i], v});
    } else {
      grid.next[v] = grid.cells[id].head;
      grid.cells[id].head = v;
    }
  }
}

// A position's look-up into a neighbouring cell.
struct CellQuery {
  Cell key;
  std::uint64_t hash;
  Index v;
};

// The neighbour cells each position must look into: those whose shared face, edge or
// corner lies within `near_lo` cell units of it (margins widened a little against
// rounding; extra look-ups are safe).
std::vector<CellQuery> neighbour_cell_queries(const TriangleMesh& mesh,
                                              const std::vector<Index>& unique,
                                              const CellGrid& grid, double inv_cell,
                                              double near_lo) {
  const double near_hi = 1.0 - near_lo;
  std::vector<CellQuery> queries;
  for (size_t i = 0; i < unique.size(); ++i) {
    const double* p = &mesh.V(unique[i], 0);
    const Cell& key = grid.key[i];
    int lo[3], hi[3];
    bool any = false;
    for (int k = 0; k < 3; ++k) {
      const double frac = p[k] * inv_cell - static_cast<double>(key[k]);
      lo[k] = frac < near_lo ? -1 : 0;
      hi[k] = frac > near_hi ? 1 : 0;
      any = any || lo[k] != 0 || hi[k] != 0;
    }
    if (!any) continue;
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Cell other = {key[0] + dx, key[1] + dy, key[2] + dz};
          queries.push_back({other, hash_cell(other), unique[i]});
        }
  }
  return queries;
}

// Pass 2 of the weld: joins (in `parent`) the distinct positions `unique` within
// `tolerance` of each other. Hash grid of cell = kCell × tolerance: pairs inside a cell
// are all tested; a point looks into a neighbouring cell only when it lies within the
// tolerance of the face, edge or corner they share (rarely, cells being large), which
// keeps the number of table look-ups near one per position.
void unite_within_tolerance(const TriangleMesh& mesh, const std::vector<Index>& unique,
                            double tolerance, std::vector<Index>& parent) {
  const double inv_cell = 1.0 / (kCell * tolerance);
  const double tol2 = tolerance * tolerance;
  // Margins in cell units, widened a little against rounding; extra look-ups are safe.
  const double near_lo = 1.0 / kCell + 1e-6;
  CellGrid grid(unique.size());
  bucket_positions(mesh, unique, inv_cell, grid);
  auto close = [&](Index a, Index b) {
    return (mesh.V.row(a) - mesh.V.row(b)).squaredNorm() <= tol2;
  };
  for (const CellGrid::Entry& cell : grid.cells)
    for (Index a = cell.head; a >= 0; a = grid.next[a])
      for (Index b = grid.next[a]; b >= 0; b = grid.next[b])
        if (close(a, b)) unite_sets(parent, a, b);
  // Neighbour cells each point must look into, then the look-ups (prefetched).
  const std::vector<CellQuery> queries =
      neighbour_cell_queries(mesh, unique, grid, inv_cell, near_lo);
  for (size_t i = 0; i < queries.size(); ++i) {
    if (i + kPrefetch < queries.size()) grid.table.prefetch(queries[i + kPrefetch].hash);
    const CellQuery& q = queries[i];
    const Index c = grid.table.find(q.hash, [&](Index j) { return grid.cells[j].key == q.key; });
    if (c < 0) continue;
    for (Index b = grid.cells[c].head; b >= 0; b = grid.next[b])
      if (close(q.v, b)) unite_sets(parent, q.v, b);
  }
}

// The welded mesh: representatives (lowest index of each class) keep their input order
// (the compaction of the triangles' corners mapped to their representatives), every
// used vertex maps to its representative's new index.
WeldResult compact_representatives(const TriangleMesh& mesh, const std::vector<Index>& used_old2new,
                                   std::vector<Index>& parent) {
  const Index nV = mesh.num_vertices();
  const Index nF = mesh.num_triangles();
  const VertexCompaction reps =
      compact_vertices(nV, nF, 3, [&](Index f, int c) { return find_root(parent, mesh.F(f, c)); });
  WeldResult r;
  r.old2new.assign(static_cast<size_t>(nV), -1);
  for (Index v = 0; v < nV; ++v) {
    if (used_old2new[v] < 0) continue;
    const Index root = find_root(parent, v);
    r.old2new[v] = reps.old2new[root];
    if (root != v) ++r.merged;
  }
  r.mesh.V.resize(reps.kept, 3);
  for (Index v = 0; v < nV; ++v)
    if (reps.old2new[v] >= 0) r.mesh.V.row(reps.old2new[v]) = mesh.V.row(v);
  r.mesh.F.resize(nF, 3);
  for (Index f = 0; f < nF; ++f)
    for (int c = 0; c < 3; ++c) r.mesh.F(f, c) = r.old2new[mesh.F(f, c)];
  return r;
}

}  // namespace

WeldResult weld_vertices(const TriangleMesh& mesh, double tolerance) {
  const VertexCompaction used = compact_vertices(mesh.num_vertices(), mesh.num_triangles(), 3,
                                                 [&](Index f, int c) { return mesh.F(f, c); });
  std::vector<Index> parent(static_cast<size_t>(mesh.num_vertices()));
  const std::vector<Index> unique = collapse_exact_duplicates(mesh, used.old2new, parent);
  if (tolerance > 0 && std::isfinite(tolerance) && unique.size() > 1)
    unite_within_tolerance(mesh, unique, tolerance, parent);
  return compact_representatives(mesh, used.old2new, parent);
}

}  // namespace octometric::surface
