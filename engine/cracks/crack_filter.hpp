// Cracks (DESIGN.md 3, the crack plate): segments in 2D, planar convex polygons in 3D, across
// which no pair interacts. A pair is cut when the segment between its particles crosses a
// crack: the particles lie strictly on opposite sides of the crack's line (plane) and the
// crossing point is on the crack (an end or an edge counts as on it). A particle exactly on a
// crack's line (plane) is cut from nobody. Only particles within the support of a crack are
// tested, so a scene without cracks, and pairs far from one, pay nothing.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/error.hpp"
#include "engine/core/types.hpp"
#include "engine/neighbours/pair_functor.hpp"
#include "engine/neighbours/pair_loop.hpp"

namespace iksph {

struct Crack {
  Vec<2> a, b;
};

inline Real orientation(const Vec<2>& p, const Vec<2>& q, const Vec<2>& r) {
  return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

inline bool cuts(const Crack& c, const Vec<2>& xi, const Vec<2>& xj) {
  const Real si = orientation(c.a, c.b, xi), sj = orientation(c.a, c.b, xj);
  if (!((si > 0 && sj < 0) || (si < 0 && sj > 0))) return false;
  // A crack end on the pair's line, to round-off, counts as on it.
  const Real zero = 1e-12 * (xj - xi).norm() * (c.b - c.a).norm();
  const Real ta = orientation(xi, xj, c.a), tb = orientation(xi, xj, c.b);
  return !((ta > zero && tb > zero) || (ta < -zero && tb < -zero));
}

inline Real distance_to_crack(const Crack& c, const Vec<2>& p) {
  const Vec<2> ab = c.b - c.a;
  const Real t = std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), Real(0), Real(1));
  return (p - (c.a + t * ab)).norm();
}

// A 3D crack: a planar convex polygon, its vertices in order around it.
struct CrackPolygon {
  std::vector<Vec<3>> vertices;
  Vec<3> normal = Vec<3>::Zero();  // unit, by the right-hand rule on the vertex order
};

// Throws InputError when the vertices are fewer than 3, not in one plane, or not convex.
inline CrackPolygon make_crack_polygon(std::vector<Vec<3>> vertices) {
  if (vertices.size() < 3) throw InputError("a 3D crack needs at least 3 vertices");
  Vec<3> area = Vec<3>::Zero();  // Newell's normal: twice the vector area
  for (std::size_t k = 0; k < vertices.size(); ++k)
    area += vertices[k].cross(vertices[(k + 1) % vertices.size()]);
  Real size = 0;
  for (const auto& v : vertices)
    size = std::max(size, (v - vertices[0]).norm());
  if (area.norm() <= 1e-12 * size * size) throw InputError("the crack's vertices enclose no area");
  CrackPolygon c{std::move(vertices), area.normalized()};
  for (std::size_t k = 0; k < c.vertices.size(); ++k) {
    const Vec<3>& a = c.vertices[k];
    const Vec<3>& b = c.vertices[(k + 1) % c.vertices.size()];
    const Vec<3>& next = c.vertices[(k + 2) % c.vertices.size()];
    if (std::abs(c.normal.dot(a - c.vertices[0])) > 1e-9 * size)
      throw InputError("the crack's vertices are not in one plane");
    if ((b - a).cross(next - b).dot(c.normal) < -1e-12 * size * size)
      throw InputError("the crack's polygon is not convex");
  }
  return c;
}

// Whether p, in the crack's plane, lies on the polygon (edges included, to round-off).
inline bool on_polygon(const CrackPolygon& c, const Vec<3>& p) {
  const std::size_t n = c.vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec<3>& a = c.vertices[k];
    const Vec<3> edge = c.vertices[(k + 1) % n] - a;
    if (edge.cross(p - a).dot(c.normal) < -1e-12 * edge.squaredNorm()) return false;
  }
  return true;
}

inline bool cuts(const CrackPolygon& c, const Vec<3>& xi, const Vec<3>& xj) {
  const Real si = c.normal.dot(xi - c.vertices[0]), sj = c.normal.dot(xj - c.vertices[0]);
  if (!((si > 0 && sj < 0) || (si < 0 && sj > 0))) return false;
  return on_polygon(c, xi + (si / (si - sj)) * (xj - xi));
}

inline Real distance_to_crack(const CrackPolygon& c, const Vec<3>& p) {
  const Real height = c.normal.dot(p - c.vertices[0]);
  if (on_polygon(c, p - height * c.normal)) return std::abs(height);
  Real best = std::numeric_limits<Real>::infinity();
  for (std::size_t k = 0; k < c.vertices.size(); ++k) {
    const Vec<3> a = c.vertices[k], ab = c.vertices[(k + 1) % c.vertices.size()] - a;
    const Real t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), Real(0), Real(1));
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

template <int D>
using CrackOf = std::conditional_t<D == 2, Crack, CrackPolygon>;

// Wraps a pair functor: calls it only for the pairs no crack cuts.
template <class PairFn, int D = 2>
struct CrackFilter {
  PairFn inner;
  const std::vector<CrackOf<D>>* cracks;
  const std::uint8_t* near;        // per particle: within the support of some crack
  std::array<const Real*, D> x{};  // positions the pair loop uses

  using Own = typename std::decay_t<decltype(as_accumulating(std::declval<PairFn&>()))>::Own;
  Own own(Index i) { return as_accumulating(inner).own(i); }
  void flush(Own& o, Index i) { as_accumulating(inner).flush(o, i); }

  bool cut(Index i, Index j) const {
    if (!(near[i] && near[j])) return false;
    Vec<D> pi, pj;
    for (int d = 0; d < D; ++d)
      pi[d] = x[d][i], pj[d] = x[d][j];
    for (const auto& c : *cracks)
      if (cuts(c, pi, pj)) return true;
    return false;
  }

  void operator()(Own& o, Index i, Index j, const Vec<D>& xij, Real r2) {
    if (!cut(i, j)) as_accumulating(inner)(o, i, j, xij, r2);
  }

  // Batched when the wrapped functor is: the batch's per-pair values include the cut pairs.
  void prepare(PairBatch<D>& b) requires BatchedPairFn<PairFn, D> { inner.prepare(b); }
  void operator()(Own& o, Index i, const BatchedPair<D>& p) requires BatchedPairFn<PairFn, D> {
    if (!cut(i, p.j)) inner(o, i, p);
  }
};

// The scene's cracks and which particles lie within the support of one, for a traversal.
template <int D>
struct CrackCut {
  const std::vector<CrackOf<D>>* cracks = nullptr;
  const std::uint8_t* near = nullptr;
};

// for_each_pair over the pairs no crack cuts; with no cracks, over all of them.
template <int D, class PairFn>
std::size_t for_each_uncut_pair(const CellGrid<D>& grid, const PositionView<D>& positions,
                                Real support, PairFn&& fn, const CrackCut<D>& cut) {
  if (!cut.cracks || cut.cracks->empty()) return for_each_pair(grid, positions, support, fn);
  CrackFilter<std::decay_t<PairFn>, D> filter{fn, cut.cracks, cut.near};
  for (int d = 0; d < D; ++d)
    filter.x[d] = positions.x[d];
  return for_each_pair(grid, positions, support, filter);
}

}  // namespace iksph
