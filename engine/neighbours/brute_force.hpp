// The O(N^2) reference for the cell traversals: every unordered pair (i < j) in index order,
// serial. Tests hold the cell-based loops against it; nothing else should call it.
#pragma once

#include "engine/neighbours/pair_functor.hpp"
#include "engine/particles/views.hpp"

namespace iksph {

template <int D, class PairFn>
void for_each_pair_brute_force(const PositionView<D>& pos, Real radius, PairFn&& fn) {
  const Real r2max = radius * radius;
  decltype(auto) acc = as_accumulating(fn);
  for (Index i = 0; i < pos.size; ++i) {
    auto own = acc.own(i);
    for (Index j = i + 1; j < pos.size; ++j) {
      const Vec<D> xij = pos[i] - pos[j];
      const Real r2 = xij.squaredNorm();
      if (r2 < r2max) acc(own, i, j, xij, r2);
    }
    acc.flush(own, i);
  }
}

}  // namespace iksph
