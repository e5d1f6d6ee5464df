#include <algorithm>
#include <cstddef>
#include <utility>

#include "core/assert.hpp"
#include "core/disjoint_sets.hpp"
#include "octree/build_steps.hpp"

namespace octometric::octree::detail {
namespace {

bool touches_root_faces(const Octant& o) {
  const std::uint32_t end = kRootLength - o.length();
  return o.x == 0 || o.y == 0 || o.z == 0 || o.x == end || o.y == end || o.z == end;
}

// Every non-boundary leaf without a prior class on its own, by the winding number at
// its centre (> 0.5: interior): the classification of a surface that is not watertight.
std::vector<CellClass> classify_each_leaf(const LinearOctree& tree, const Frame& frame,
                                          const spatial::TriangleBVH& bvh,
                                          const std::vector<char>& boundary,
                                          const std::vector<CellClass>& prior) {
  const Index n = tree.size();
  std::vector<CellClass> cls(size_t(n), CellClass::boundary);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (boundary[size_t(i)]) continue;
    if (!prior.empty() && prior[size_t(i)] != CellClass::boundary) {
      cls[size_t(i)] = prior[size_t(i)];
      continue;
    }
    cls[size_t(i)] = bvh.winding_number(frame.cell_centre(tree.leaf(i))) > 0.5
                         ? CellClass::interior
                         : CellClass::exterior;
  }
  return cls;
}

// Face-connected components of the non-boundary leaves `open` as disjoint sets over the
// leaf ids. Two face-adjacent non-boundary leaves lie on the same side of the surface: a
// triangle meeting their common face would make both boundary leaves (touching counts as
// overlap).
std::vector<Index> face_connected_sets(const LinearOctree& tree, const std::vector<char>& boundary,
                                       const std::vector<Index>& open) {
  std::vector<Index> sets = singleton_sets(tree.size());
  constexpr size_t kSlice = size_t(1) << 16;  // bounds the memory of the neighbour lists
  for (size_t s = 0; s < open.size(); s += kSlice) {
    const std::span<const Index> slice(open.data() + s, std::min(kSlice, open.size() - s));
    const Adjacency adj = leaf_neighbours(tree, slice, Connectivity::face);
    for (size_t k = 0; k < slice.size(); ++k)
      for (const Index j : adj.of(k))
        if (j > slice[k] && !boundary[size_t(j)]) unite_sets(sets, slice[k], j);
  }
  return sets;
}

struct Component {
  Index size = 0;
  bool exterior = false;  // touches the root's faces
  CellClass prior = CellClass::boundary;
};

// Components numbered in the order of their first leaf (component[i] for each open
// leaf), with their size, whether they touch the root's faces and the first prior class
// among their leaves. A set's root is its smallest leaf, hence met first:
// component[root] is set before any other member reads it.
std::vector<Component> number_components(const LinearOctree& tree, const std::vector<Index>& open,
                                         std::vector<Index>& sets,
                                         const std::vector<CellClass>& prior,
                                         std::vector<Index>& component) {
  component.assign(size_t(tree.size()), -1);
  std::vector<Component> components;
  for (const Index i : open) {
    const Index r = find_root(sets, i);
    if (component[size_t(r)] < 0) {
      component[size_t(r)] = Index(components.size());
      components.emplace_back();
    }
    const Index c = component[size_t(r)];
    component[size_t(i)] = c;
    Component& comp = components[size_t(c)];
    ++comp.size;
    comp.exterior = comp.exterior || touches_root_faces(tree.leaf(i));
    if (comp.prior == CellClass::boundary && !prior.empty() &&
        prior[size_t(i)] != CellClass::boundary)
      comp.prior = prior[size_t(i)];
  }
  return components;
}

// Winding-number votes for the components that nothing else decides: up to
// kClassVotes leaves each, at ranks spread evenly over the component's leaf order.
// Per component, the sum of its votes' winding numbers and their count.
void winding_votes(const LinearOctree& tree, const Frame& frame, const spatial::TriangleBVH& bvh,
                   const std::vector<Index>& open, const std::vector<Index>& component,
                   const std::vector<Component>& components, std::vector<double>& sum,
                   std::vector<Index>& count) {
  auto undecided = [](const Component& c) { return !c.exterior && c.prior == CellClass::boundary; };
  std::vector<Index> seen(components.size(), 0), next_vote(components.size(), 0);
  std::vector<std::pair<Index, Index>> votes;  // (component, leaf), in leaf order
  for (const Index i : open) {
    const Index c = component[size_t(i)];
    const Component& comp = components[size_t(c)];
    if (!undecided(comp)) continue;
    const Index m = std::min<Index>(kClassVotes, comp.size);
    const Index v = next_vote[size_t(c)];
    if (v < m && seen[size_t(c)] == Index((std::int64_t(2 * v + 1) * comp.size) / (2 * m))) {
      votes.emplace_back(c, i);
      ++next_vote[size_t(c)];
    }
    ++seen[size_t(c)];
  }
  std::vector<double> winding(votes.size());
#pragma omp parallel for schedule(dynamic, 1) if (votes.size() > 8)
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(votes.size()); ++k)
    winding[size_t(k)] = bvh.winding_number(frame.cell_centre(tree.leaf(votes[size_t(k)].second)));
  sum.assign(components.size(), 0.0);
  count.assign(components.size(), 0);
  for (size_t k = 0; k < votes.size(); ++k) {
    sum[size_t(votes[k].first)] += winding[k];
    ++count[size_t(votes[k].first)];
  }
}

}  // namespace

std::vector<char> follow_boundary(const LinearOctree& tree, const Frame& frame,
                                  const spatial::TriangleBVH& bvh, const LeafRemap& remap,
                                  const std::vector<char>& old_boundary) {
  OM_ASSERT(remap.new2old.size() == size_t(tree.size()), "follow_boundary: remap mismatch");
  OM_ASSERT(remap.old2new.size() == old_boundary.size() + 1, "follow_boundary: flags mismatch");
  const Index n = tree.size();
  std::vector<char> boundary(size_t(n), 0);
#pragma omp parallel for schedule(dynamic, 256) if (n > 1024)
  for (Index i = 0; i < n; ++i) {
    const Index old = remap.new2old[size_t(i)];
    if (!old_boundary[size_t(old)]) continue;
    const bool refined = remap.old2new[size_t(old) + 1] - remap.old2new[size_t(old)] > 1;
    boundary[size_t(i)] =
        refined ? char(bvh.any_triangle_overlaps(frame.cell_box(tree.leaf(i)))) : char(1);
  }
  return boundary;
}

std::vector<CellClass> classify_leaves(const LinearOctree& tree, const Frame& frame,
                                       const spatial::TriangleBVH& bvh,
                                       const std::vector<char>& boundary,
                                       const std::vector<CellClass>& prior, bool watertight) {
  const Index n = tree.size();
  OM_ASSERT(boundary.size() == size_t(n), "classify_leaves: boundary flags mismatch");
  OM_ASSERT(prior.empty() || prior.size() == size_t(n), "classify_leaves: prior mismatch");
  if (!watertight) return classify_each_leaf(tree, frame, bvh, boundary, prior);

  std::vector<Index> open;
  for (Index i = 0; i < n; ++i)
    if (!boundary[size_t(i)]) open.push_back(i);
  std::vector<Index> sets = face_connected_sets(tree, boundary, open);
  std::vector<Index> component;
  const std::vector<Component> components = number_components(tree, open, sets, prior, component);
  std::vector<double> sum;
  std::vector<Index> count;
  winding_votes(tree, frame, bvh, open, component, components, sum, count);

  std::vector<CellClass> decided(components.size());
  for (size_t c = 0; c < components.size(); ++c) {
    const Component& comp = components[c];
    if (comp.exterior)
      decided[c] = CellClass::exterior;
    else if (comp.prior != CellClass::boundary)
      decided[c] = comp.prior;
    else
      decided[c] = sum[c] > 0.5 * count[c] ? CellClass::interior : CellClass::exterior;
  }
  std::vector<CellClass> cls(size_t(n), CellClass::boundary);
  for (const Index i : open) cls[size_t(i)] = decided[size_t(component[size_t(i)])];
  return cls;
}

}  // namespace octometric::octree::detail
