// Traversals of neighbour pairs over a sorted cell grid. They know nothing of physics: each
// calls a functor fn(i, j, x_ij, r2) for the pairs closer than the support radius, where
// x_ij = x_i - x_j and r2 = |x_ij|^2 (coincident particles included, r2 == 0).
//
// for_each_pair visits every unordered pair once and lets fn write both particles; for each
// particle i it runs over all of i's partners in one go, so fn may keep i's share in an
// accumulator (pair_functor.hpp). Threads share the slabs of one parity at a time
// (colouring.hpp), so no two threads ever write the same particle and no atomics are needed.
// The order in which a particle receives its pair contributions is fixed by parity, slab,
// cell and position in the rows, never by the thread schedule: results are bit-identical
// for any thread count.
// for_each_pair gathers the pairs of a cell's particles first, a cell's worth at a time, and
// a batched functor (pair_functor.hpp) works out per-pair values for the whole batch in its
// prepare() before it takes the pairs; any other functor takes them as they are, except one
// that tests its candidates itself (CandidateRangeFn), which gets the whole rows of cells
// instead, in the same order. So no functor may move particles.
// It returns the number of pairs within the support it found (for a functor called pair by
// pair, the number of calls). The positions must be those the grid was sorted by: the
// gathering cuts the rows to their reach. for_each_pair_moved, at the end, takes particles
// that have moved since.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/core/parallel.hpp"
#include "engine/neighbours/cell_grid.hpp"
#include "engine/neighbours/colouring.hpp"
#include "engine/neighbours/pair_functor.hpp"
#include "engine/neighbours/within_support.hpp"
#include "engine/particles/views.hpp"

namespace iksph {

namespace detail {

struct ParticleRange {
  Index begin, end;
};

// One row of cells a particle's partners come from (colouring.hpp): its columns along x,
// first to last, counted from column_base (the linear index of the row's column 0), its
// lateral offset from the source cell, and its bounds across x.
template <int D>
struct CellRow {
  Index column_base = 0, first_column = 0, last_column = -1;
  std::array<int, 2> offset{};
  Vec<D> lower = Vec<D>::Zero(), upper = Vec<D>::Zero();
};

// The rows of the particles of cell a: rows[0] is a's own (a, then a + x); none when a is
// empty.
template <int D>
struct SourceRows {
  Index a = 0;
  int count = 0;
  std::array<CellRow<D>, HalfRows<D>::count + 1> rows;
};

template <int D>
inline SourceRows<D> source_rows(const CellGrid<D>& grid, const IVec<D>& ca) {
  constexpr int n = CellGrid<D>::kColumnsPerCell;
  SourceRows<D> out;
  out.a = grid.linear(ca);
  if (grid.begin(out.a) == grid.end(out.a)) return out;
  const IVec<D>& dims = grid.dims();
  const auto row_at = [&](const IVec<D>& c, Index first_cell, Index last_cell,
                          std::array<int, 2> offset) {
    IVec<D> start = c;
    start[0] = 0;
    CellRow<D> row;
    row.column_base = grid.linear(start) * n;
    row.first_column = first_cell * n;
    row.last_column = last_cell * n + n - 1;
    row.offset = offset;
    for (int d = 1; d < D; ++d) {
      row.lower[d] = grid.origin()[d] + c[d] * grid.cell_size();
      row.upper[d] = row.lower[d] + grid.cell_size();
    }
    return row;
  };
  out.rows[out.count++] = row_at(ca, ca[0], std::min<Index>(ca[0] + 1, dims[0] - 1), {0, 0});
  for (const auto& offset : HalfRows<D>::offsets) {
    IVec<D> c = ca;
    bool inside = true;
    for (int d = 1; d < D; ++d) {
      c[d] += offset[d - 1];
      inside = inside && c[d] >= 0 && c[d] < dims[d];
    }
    if (!inside) continue;
    const CellRow<D> row =
        row_at(c, std::max<Index>(ca[0] - 1, 0), std::min<Index>(ca[0] + 1, dims[0] - 1), offset);
    if (grid.column_begin(row.column_base + row.first_column) <
        grid.column_end(row.column_base + row.last_column))
      out.rows[out.count++] = row;
  }
  return out;
}

// The particles of row k that i takes as candidates: the whole row, the own row after i.
// What the functors that test their candidates in vector lanes get: cutting the rows to the
// support (below) saves them only lanes that hold no pair, and costs more than those
// (perf/RESULTS.md, "Rows of cells").
template <int D>
inline bool whole_row(const CellGrid<D>& grid, const SourceRows<D>& s, int k, Index i,
                      ParticleRange& out) {
  const CellRow<D>& row = s.rows[k];
  out.end = grid.column_end(row.column_base + row.last_column);
  out.begin = k == 0 ? i + 1 : grid.column_begin(row.column_base + row.first_column);
  return out.begin < out.end;
}

// The particles of row k that can lie within the support of i (at xi): the columns that the
// support reaches, narrowed by i's distance to the row across x; the own row starts after i.
// Conservative by `pad` (far above round-off, far below a column): the distance test still
// decides each pair, so the pairs are exactly those of the whole rows. Along an axis where the
// row is in i's own layer the distance counts as zero: particles clamped into the grid's edge
// cells may lie far outside on either side, together.
template <int D>
inline bool row_within_reach(const CellGrid<D>& grid, const SourceRows<D>& s, int k, Index i,
                             const Vec<D>& xi, Real r2max, Real pad, ParticleRange& out) {
  const CellRow<D>& row = s.rows[k];
  Real across2 = 0;
  for (int d = 1; d < D; ++d) {
    const int offset = row.offset[d - 1];
    const Real gap = offset > 0   ? row.lower[d] - xi[d] - pad
                     : offset < 0 ? xi[d] - row.upper[d] - pad
                                  : Real(0);
    if (gap > 0) across2 += gap * gap;
  }
  if (across2 >= r2max) return false;
  const Real reach = std::sqrt(r2max - across2) + pad;
  const Index last = std::min(grid.column_of(xi[0] + reach), row.last_column);
  out.end = grid.column_end(row.column_base + last);
  if (k == 0) {
    out.begin = i + 1;
  } else {
    const Index first = std::max(grid.column_of(xi[0] - reach), row.first_column);
    out.begin = grid.column_begin(row.column_base + first);
  }
  return out.begin < out.end;
}

// The pad of row_within_reach: a billionth of a cell, and enough for the rounding of the
// bounds and of x_i +- reach at the grid's largest coordinates (in float, or far from 0).
template <int D>
inline Real row_pad(const CellGrid<D>& grid) {
  const Real farthest = grid.origin().cwiseAbs().maxCoeff() +
                        static_cast<Real>(grid.dims().maxCoeff()) * grid.cell_size();
  return Real(1e-9) * grid.cell_size() + 16 * std::numeric_limits<Real>::epsilon() * farthest;
}

// Thread-private room of the batched traversal.
template <int D>
struct BatchRoom {
  PairBatch<D> batch;
  std::vector<Index> first;  // per particle of the cell: its first pair in the batch
};

// The pairs of all particles of cell a within the support go into one batch, with the offset
// of each particle's first.
template <int D>
inline void gather_batch(const CellGrid<D>& grid, const PositionView<D>& pos,
                         const SourceRows<D>& s, Real r2max, BatchRoom<D>& room) {
  const Index begin = grid.begin(s.a), count = grid.end(s.a) - begin;
  Index candidates = 0;
  for (int k = 0; k < s.count; ++k) {
    const CellRow<D>& row = s.rows[k];
    candidates += grid.column_end(row.column_base + row.last_column) -
                  grid.column_begin(row.column_base + row.first_column);
  }
  room.first.resize(count + 1);
  Index* __restrict partner = room.batch.partner.data();
  Real* __restrict r2_out = room.batch.r2.data();
  const Real pad = row_pad(grid);
  Index n = 0;
  for (Index k_i = 0; k_i < count; ++k_i) {
    const Index i = begin + k_i;
    room.first[k_i] = n;
    // Room for all of i's candidates; grown by the particle, not by the whole cell's bound,
    // which a cell crowded by clamped particles would make huge.
    if (room.batch.room() < n + candidates + kWithinSupportSlack) {
      room.batch.make_room(n + candidates + kWithinSupportSlack);
      partner = room.batch.partner.data();
      r2_out = room.batch.r2.data();
    }
    const Vec<D> xi = pos[i];
    for (int k = 0; k < s.count; ++k) {
      ParticleRange r;
      if (row_within_reach(grid, s, k, i, xi, r2max, pad, r))
        n = append_within(pos, xi, r.begin, r.end, r2max, partner, r2_out, n);
    }
  }
  room.first[count] = n;
  room.batch.size = n;
}

template <int D, class PairFn>
inline std::size_t batched_pairs_of_cell(const CellGrid<D>& grid, const PositionView<D>& pos,
                                         const IVec<D>& cell, Real r2max, PairFn& fn,
                                         BatchRoom<D>& room) {
  const SourceRows<D> s = source_rows(grid, cell);
  if (s.count == 0) return 0;
  gather_batch(grid, pos, s, r2max, room);
  if (room.batch.size == 0) return 0;
  fn.prepare(room.batch);
  const Index begin = grid.begin(s.a), count = grid.end(s.a) - begin;
  const Index* partner = room.batch.partner.data();
  const Real *r2 = room.batch.r2.data(), *r = room.batch.r.data(),
             *factor = room.batch.gradient_factor.data();
  for (Index k_i = 0; k_i < count; ++k_i) {
    const Index i = begin + k_i;
    const Vec<D> xi = pos[i];
    auto own = fn.own(i);
    for (Index p = room.first[k_i]; p < room.first[k_i + 1]; ++p) {
      const Index j = partner[p];
      fn(own, i, BatchedPair<D>{j, xi - pos[j], r2[p], r[p], factor[p]});
    }
    fn.flush(own, i);
  }
  return room.batch.size;
}

// The same rows, whole, for a functor that tests its candidates itself.
template <int D, class PairFn>
inline std::size_t candidate_ranges_of_cell(const CellGrid<D>& grid, const PositionView<D>& pos,
                                            const IVec<D>& cell, Real r2max, PairFn& fn) {
  const SourceRows<D> s = source_rows(grid, cell);
  if (s.count == 0) return 0;
  std::size_t kept = 0;
  for (Index i = grid.begin(s.a); i < grid.end(s.a); ++i) {
    auto own = fn.own(i);
    for (int k = 0; k < s.count; ++k) {
      ParticleRange r;
      if (whole_row(grid, s, k, i, r)) kept += fn.candidates(own, i, pos, r.begin, r.end, r2max);
    }
    fn.flush(own, i);
  }
  return kept;
}

// An accumulating functor without prepare() taken through the batched traversal: the same
// pairs in the same order, with the gathering's vector distance test for it too. A cell
// whose particles have no pair calls neither own() nor flush(): nothing to add.
template <int D, class PairFn>
struct AsBatched {
  PairFn& fn;
  using Own = typename PairFn::Own;
  Own own(Index i) const { return fn.own(i); }
  void flush(Own& o, Index i) const { fn.flush(o, i); }
  void prepare(PairBatch<D>&) const {}
  void operator()(Own& o, Index i, const BatchedPair<D>& p) const { fn(o, i, p.j, p.xij, p.r2); }
};

// Runs cell_fn(cell) for every cell, slab by slab, the slabs of one parity in parallel.
// Static blocks of slabs, not dynamic chunks: neighbouring chunks on different threads write
// adjacent cells, whose particles share cache lines (dynamic(8) over C08 colours ran slower
// on 2 threads than on 1, perf/RESULTS.md). The implicit barrier at the end of the loop
// separates the parities.
template <int D, class CellFn>
void for_each_cell_by_slabs(const IVec<D>& dims, CellFn& cell_fn) {
  using Slabs = SlabSchedule<D>;
  const Index per_slab = Slabs::cells_per_slab(dims);
  for (int parity = 0; parity < Slabs::parity_count; ++parity) {
    const Index slabs = Slabs::slabs_of_parity(dims, parity);
#pragma omp for schedule(static)
    for (Index j = 0; j < slabs; ++j) {
      const Index slab = Slabs::slab(parity, j);
      for (Index k = 0; k < per_slab; ++k)
        cell_fn(Slabs::cell(dims, slab, k));
    }
  }
}

}  // namespace detail

template <int D, class PairFn>
std::size_t for_each_pair(const CellGrid<D>& grid, const PositionView<D>& pos, Real radius,
                          PairFn&& fn) {
  const Real r2max = radius * radius;
  const IVec<D> dims = grid.dims();
  // pairs_of_cell(cell) for every cell, with one per thread, made by make_pairs_of_cell().
  const auto traverse = [&](auto make_pairs_of_cell) {
    std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
    {
      auto pairs_of_cell = make_pairs_of_cell();
      auto cell_fn = [&](const IVec<D>& cell) { pairs += pairs_of_cell(cell); };
      detail::for_each_cell_by_slabs(dims, cell_fn);
    }
    return pairs;
  };
  const auto batched = [&](auto& batched_fn) {
    return traverse([&] {
      return [&, room = detail::BatchRoom<D>{}](const IVec<D>& cell) mutable {
        return detail::batched_pairs_of_cell(grid, pos, cell, r2max, batched_fn, room);
      };
    });
  };
  if constexpr (CandidateRangeFn<std::decay_t<PairFn>, D>) {
    return traverse([&] {
      return [&](const IVec<D>& cell) {
        return detail::candidate_ranges_of_cell(grid, pos, cell, r2max, fn);
      };
    });
  } else if constexpr (BatchedPairFn<std::decay_t<PairFn>, D>) {
    return batched(fn);
  } else {
    decltype(auto) acc = as_accumulating(fn);
    detail::AsBatched<D, std::remove_reference_t<decltype(acc)>> as_batched{acc};
    return batched(as_batched);
  }
}

// for_each_pair for particles that have moved since the grid was sorted (by `keys`): fn(i, j,
// x_ij, r2) for the pairs closer than `radius` at the positions `now`. The search runs on the
// keys with its radius widened by twice the farthest any particle has moved, at most the
// cell size: the caller makes sure no particle moved further than (cell size - radius) / 2.
template <int D, class PairFn>
void for_each_pair_moved(const CellGrid<D>& grid, const PositionView<D>& keys,
                         const PositionView<D>& now, Real radius, PairFn&& fn) {
  const Real moved = max_over_particles(
      now.size, [&](Index i) { return (now[i] - keys[i]).norm(); }, Real(0));
  const Real search = std::min(radius + 2 * moved, grid.cell_size());
  for_each_pair(grid, keys, search, [&](Index i, Index j, const Vec<D>&, Real) {
    const Vec<D> xij = now[i] - now[j];
    const Real r2 = xij.squaredNorm();
    if (r2 < radius * radius) fn(i, j, xij, r2);
  });
}

}  // namespace iksph
