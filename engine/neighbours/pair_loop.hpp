// Traversals of neighbour pairs over a sorted cell grid. They know nothing of physics: each
// calls a functor fn(i, j, x_ij, r2) for the pairs closer than the support radius, where
// x_ij = x_i - x_j and r2 = |x_ij|^2 (coincident particles included, r2 == 0).
//
// for_each_pair visits every unordered pair once and lets fn write both particles; for each
// particle i it runs over all of i's partners in one go, so fn may keep i's share in an
// accumulator (pair_functor.hpp). Threads share the slabs of one parity at a time
// (colouring.hpp), so no two threads ever write the same particle and no atomics are needed.
// The order in which a particle receives its pair contributions is fixed by parity, slab,
// base cell and position in the cells, never by the thread schedule: results are
// bit-identical for any thread count.
// for_each_pair gathers the pairs of a cell's particles first, a cell's worth at a time, and
// a batched functor (pair_functor.hpp) works out per-pair values for the whole batch in its
// prepare() before it takes the pairs; any other functor takes them as they are, except one
// that tests its candidates itself (CandidateRangeFn), which gets the same ranges of
// candidates in the same order instead. So no functor may move particles.
// It returns the number of pairs within the support it found (for a functor called pair by
// pair, the number of calls).
#pragma once

#include <array>
#include <vector>

#include "engine/neighbours/cell_grid.hpp"
#include "engine/neighbours/colouring.hpp"
#include "engine/neighbours/pair_functor.hpp"
#include "engine/neighbours/within_support.hpp"
#include "engine/particles/views.hpp"

namespace iksph {

namespace detail {

// The C08 cell pairs of a base (C08::cell_pairs), grouped by their first cell s, with second
// cells t and t + 1 (neighbours along x, hence adjacent in memory after the sort) merged into
// one range of particles.
template <int D>
struct BaseStencil {
  struct Group {
    int first_corner;
    bool with_next_along_x;
  };
  struct Source {
    int corner;
    int group_count;
    std::array<Group, C08<D>::corner_count / 2> groups;
  };
  static constexpr auto sources = [] {
    std::array<Source, C08<D>::corner_count> out{};
    int n = 0;
    for (const auto& [s, t] : C08<D>::cell_pairs) {  // ordered by s, then t
      if (n == 0 || out[n - 1].corner != s) out[n++] = Source{s, 0, {}};
      Source& src = out[n - 1];
      Group* last = src.group_count > 0 ? &src.groups[src.group_count - 1] : nullptr;
      if (last && t % 2 == 1 && last->first_corner == t - 1)
        last->with_next_along_x = true;
      else
        src.groups[src.group_count++] = Group{t, false};
    }
    return out;
  }();
};

struct ParticleRange {
  Index begin, end;
};

// The partner ranges of the particles of the source's cell a at a base, one per group; none
// when cell a is outside the grid or empty.
template <int D>
struct SourceRanges {
  Index a = 0;
  int count = 0;
  bool first_is_own = false;  // the first range is cell a itself: i's pairs start after i
  std::array<ParticleRange, C08<D>::corner_count / 2> ranges;
};

template <int D>
inline SourceRanges<D> source_ranges(const CellGrid<D>& grid, const IVec<D>& base,
                                     const typename BaseStencil<D>::Source& source) {
  SourceRanges<D> out;
  const IVec<D>& dims = grid.dims();
  const auto inside = [&](const IVec<D>& c) { return (c.array() < dims.array()).all(); };
  const IVec<D> ca = base + C08<D>::corner(source.corner);
  if (!inside(ca)) return out;
  out.a = grid.linear(ca);
  if (grid.begin(out.a) == grid.end(out.a)) return out;
  for (int g = 0; g < source.group_count; ++g) {
    const auto& group = source.groups[g];
    const IVec<D> cb = base + C08<D>::corner(group.first_corner);
    if (!inside(cb)) continue;
    const Index b = grid.linear(cb);
    const bool next = group.with_next_along_x && cb[0] + 1 < dims[0];
    const ParticleRange r{grid.begin(b), grid.end(next ? b + 1 : b)};
    if (r.begin < r.end) out.ranges[out.count++] = r;
  }
  // Only the first group can start at cell a itself (t == s == 0).
  out.first_is_own = source.groups[0].first_corner == source.corner;
  return out;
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
                         const SourceRanges<D>& s, Real r2max, BatchRoom<D>& room) {
  const Index begin = grid.begin(s.a), count = grid.end(s.a) - begin;
  Index candidates = 0;
  for (int k = 0; k < s.count; ++k)
    candidates += s.ranges[k].end - s.ranges[k].begin;
  room.first.resize(count + 1);
  Index* __restrict partner = room.batch.partner.data();
  Real* __restrict r2_out = room.batch.r2.data();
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
      const Index j_begin = (k == 0 && s.first_is_own) ? i + 1 : s.ranges[k].begin;
      n = append_within(pos, xi, j_begin, s.ranges[k].end, r2max, partner, r2_out, n);
    }
  }
  room.first[count] = n;
  room.batch.size = n;
}

template <int D, class PairFn>
inline std::size_t batched_pairs_of_base(const CellGrid<D>& grid, const PositionView<D>& pos,
                                         const IVec<D>& base, Real r2max, PairFn& fn,
                                         BatchRoom<D>& room) {
  std::size_t calls = 0;
  for (const auto& source : BaseStencil<D>::sources) {
    if (source.group_count == 0) break;
    const SourceRanges<D> s = source_ranges(grid, base, source);
    if (s.count == 0) continue;
    gather_batch(grid, pos, s, r2max, room);
    if (room.batch.size == 0) continue;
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
    calls += room.batch.size;
  }
  return calls;
}

// The same cells and ranges for a functor that tests its candidates itself.
template <int D, class PairFn>
inline std::size_t candidate_ranges_of_base(const CellGrid<D>& grid, const PositionView<D>& pos,
                                            const IVec<D>& base, Real r2max, PairFn& fn) {
  std::size_t kept = 0;
  for (const auto& source : BaseStencil<D>::sources) {
    if (source.group_count == 0) break;
    const SourceRanges<D> s = source_ranges(grid, base, source);
    if (s.count == 0) continue;
    for (Index i = grid.begin(s.a); i < grid.end(s.a); ++i) {
      auto own = fn.own(i);
      for (int k = 0; k < s.count; ++k) {
        const Index j_begin = (k == 0 && s.first_is_own) ? i + 1 : s.ranges[k].begin;
        kept += fn.candidates(own, i, pos, j_begin, s.ranges[k].end, r2max);
      }
      fn.flush(own, i);
    }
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

// Runs base_fn(base) for every base cell, slab by slab, the slabs of one parity in parallel.
// Static blocks of slabs, not dynamic chunks: neighbouring chunks on different threads write
// adjacent cells, whose particles share cache lines (dynamic(8) over C08 colours ran slower
// on 2 threads than on 1, perf/RESULTS.md). The implicit barrier at the end of the loop
// separates the parities.
template <int D, class BaseFn>
void for_each_base_by_slabs(const IVec<D>& dims, BaseFn& base_fn) {
  using Slabs = SlabSchedule<D>;
  const Index per_slab = Slabs::bases_per_slab(dims);
  for (int parity = 0; parity < Slabs::parity_count; ++parity) {
    const Index slabs = Slabs::slabs_of_parity(dims, parity);
#pragma omp for schedule(static)
    for (Index j = 0; j < slabs; ++j) {
      const Index slab = Slabs::slab(parity, j);
      for (Index k = 0; k < per_slab; ++k)
        base_fn(Slabs::base(dims, slab, k));
    }
  }
}

}  // namespace detail

template <int D, class PairFn>
std::size_t for_each_pair(const CellGrid<D>& grid, const PositionView<D>& pos, Real radius,
                          PairFn&& fn) {
  const Real r2max = radius * radius;
  const IVec<D> dims = grid.dims();
  // pairs_of_base(base) for every base, with one per thread, made by make_pairs_of_base().
  const auto traverse = [&](auto make_pairs_of_base) {
    std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
    {
      auto pairs_of_base = make_pairs_of_base();
      auto base_fn = [&](const IVec<D>& base) { pairs += pairs_of_base(base); };
      detail::for_each_base_by_slabs(dims, base_fn);
    }
    return pairs;
  };
  const auto batched = [&](auto& batched_fn) {
    return traverse([&] {
      return [&, room = detail::BatchRoom<D>{}](const IVec<D>& base) mutable {
        return detail::batched_pairs_of_base(grid, pos, base, r2max, batched_fn, room);
      };
    });
  };
  if constexpr (CandidateRangeFn<std::decay_t<PairFn>, D>) {
    return traverse([&] {
      return [&](const IVec<D>& base) {
        return detail::candidate_ranges_of_base(grid, pos, base, r2max, fn);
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

}  // namespace iksph
