// What the pair traversals call. A plain functor is fn(i, j, x_ij, r2) and writes both
// particles at once. An accumulating one keeps particle i's share of its pairs in a local
// `Own` while a traversal runs over i's partners, so that share stays in registers instead of
// going to memory once per pair:
//   Own own(i);  fn(own, i, j, x_ij, r2);  (writes j's share)  flush(own, i);
// for_each_pair first gathers the pairs of all particles of a cell, for every functor but
// one that tests its candidates itself (CandidateRangeFn, below). A batched one also has
// prepare(PairBatch&), where it works out per-pair values (the kernel's square root and
// division) for the whole batch in vector lanes before it takes the pairs one by one:
//   prepare(batch);  Own own(i);  fn(own, i, BatchedPair{j, x_ij, r2, r, f});  flush(own, i);
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <vector>

#include "engine/core/types.hpp"
#include "engine/particles/views.hpp"

namespace iksph {

template <class Fn>
concept AccumulatingPairFn = requires(Fn& fn, typename Fn::Own& own, Index i) {
  { fn.own(i) } -> std::same_as<typename Fn::Own>;
  fn.flush(own, i);
};

// The pairs within the support found for the particles of one cell, in traversal order, and
// two per-pair values that the functor's prepare() fills in. Owned by one thread.
template <int D>
struct PairBatch {
  std::vector<Index> partner;
  std::vector<Real> r2;
  std::vector<Real> r, gradient_factor;  // written by prepare()
  Index size = 0;

  Index room() const { return static_cast<Index>(partner.size()); }
  // Room for `pairs` pairs at least, what is stored kept; grows geometrically.
  void make_room(Index pairs) {
    if (room() >= pairs) return;
    const auto grown = std::max<std::size_t>(pairs, 2 * partner.size());
    partner.resize(grown);
    for (auto* v : {&r2, &r, &gradient_factor})
      v->resize(grown);
  }
};

// One pair of a batch as the functor takes it (x_ij is worked out again from the positions:
// cheaper than storing it for every candidate, two of three of which are not kept).
template <int D>
struct BatchedPair {
  Index j;
  Vec<D> xij;
  Real r2, r, gradient_factor;
};

template <class Fn, int D>
concept BatchedPairFn = AccumulatingPairFn<Fn> &&
    requires(Fn& fn, typename Fn::Own& own, PairBatch<D>& batch, Index i) {
  fn.prepare(batch);
  fn(own, i, BatchedPair<D>{});
};

// One that tests its candidates itself, in vector lanes: for_each_pair hands it each range
// of i's candidates as it stands in the cell-sorted arrays, without gathering the pairs first:
//   Own own(i);  kept += fn.candidates(own, i, positions, j_begin, j_end, r2max);  ...
//   flush(own, i);
template <class Fn, int D>
concept CandidateRangeFn = AccumulatingPairFn<Fn> &&
    requires(Fn& fn, typename Fn::Own& own, Index i, const PositionView<D>& pos, Real r2max) {
  { fn.candidates(own, i, pos, i, i, r2max) } -> std::convertible_to<std::size_t>;
};

// A plain functor seen as one that accumulates nothing.
template <class Fn>
struct Immediate {
  Fn& fn;
  struct Own {};
  Own own(Index) const { return {}; }
  template <class V>
  void operator()(Own&, Index i, Index j, const V& xij, Real r2) const {
    fn(i, j, xij, r2);
  }
  void flush(Own&, Index) const {}
};

// The functor itself if it accumulates, otherwise a view of it that does not.
template <class Fn>
decltype(auto) as_accumulating(Fn& fn) {
  if constexpr (AccumulatingPairFn<Fn>)
    return (fn);
  else
    return Immediate<Fn>{fn};
}

}  // namespace iksph
