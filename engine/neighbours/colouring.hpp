// The C08 cell pairs (after AutoPas's C08 traversal) and the schedule that colours them.
//
// Every unordered pair of neighbouring cells (a, b) belongs to the base cell min(a, b), taken
// component by component, so both lie in the base's 2^D block. The cell pairs of one base are
// the pairs of block corners (s, t) with no common unit offset (s & t == 0 as bit masks).
//
// The bases are scheduled in slabs: slab s holds the bases whose last coordinate is s, in
// memory order. A base writes only its block, so slab s writes the cell layers s and s + 1,
// and two slabs of one parity never write a common cell: the slabs of a parity run in
// parallel, a slab on one thread, the even parity first. (Colouring every base by the parity
// of all its coordinates, 2^D colours, reads each cell once per colour; a slab sweeps its two
// layers once, so each cell is read twice a step and in memory order.) The order in which a
// particle receives its pairs depends only on the parity and the place in the slab, never on
// the threads.
#pragma once

#include <array>
#include <utility>

#include "engine/core/types.hpp"

namespace iksph {

template <int D>
struct C08 {
  static constexpr int corner_count = 1 << D;

  // Pairs of corner masks (bit d set: offset +1 along axis d) handled by one base cell.
  static constexpr auto cell_pairs = [] {
    constexpr int n = D == 2 ? 5 : 14;
    std::array<std::pair<int, int>, n> pairs{};
    int k = 0;
    for (int s = 0; s < corner_count; ++s)
      for (int t = s; t < corner_count; ++t)
        if ((s & t) == 0) pairs[k++] = {s, t};
    return pairs;
  }();

  static IVec<D> corner(int mask) {
    IVec<D> c;
    for (int d = 0; d < D; ++d)
      c[d] = (mask >> d) & 1;
    return c;
  }
};

template <int D>
struct SlabSchedule {
  static constexpr int parity_count = 2;

  // The slabs of a parity (0: even), and the j-th of them.
  static Index slabs_of_parity(const IVec<D>& dims, int parity) {
    return (dims[D - 1] - parity + 1) / 2;
  }
  static Index slab(int parity, Index j) { return 2 * j + parity; }

  static Index bases_per_slab(const IVec<D>& dims) {
    Index count = 1;
    for (int d = 0; d < D - 1; ++d)
      count *= dims[d];
    return count;
  }
  // The k-th base of a slab, in memory order.
  static IVec<D> base(const IVec<D>& dims, Index slab, Index k) {
    IVec<D> c;
    for (int d = 0; d < D - 1; ++d) {
      c[d] = k % dims[d];
      k /= dims[d];
    }
    c[D - 1] = slab;
    return c;
  }
};

}  // namespace iksph
