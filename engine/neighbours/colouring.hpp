// The half stencil by rows of cells and the schedule that colours it.
//
// A particle of cell a = (ax, ay[, az]) takes its partners from rows of cells along x: its own
// row (cell a after it, then a + x) and the rows above it, each three cells ax - 1 .. ax + 1
// wide: in 2D the row at ay + 1; in 3D the rows at (ay + 1, az) and (ay - 1 .. ay + 1, az + 1).
// So every unordered pair of neighbouring cells is taken once, from its lower cell in the
// order (last axis, ..., x). A row's cells are adjacent in memory (x varies fastest), so each
// row is one range of particles (the gathering cuts it to the columns within reach,
// pair_loop.hpp). The C08 base cells this replaced split the same cells into more, shorter
// ranges, whose tails cost the vector lanes most of a vector each (perf/RESULTS.md, "Rows of
// cells").
//
// The cells are scheduled in slabs: slab s holds the cells whose last coordinate is s, in
// memory order. A cell's rows lie in its own layer and the next, so slab s writes the layers
// s and s + 1, and two slabs of one parity never write a common cell: the slabs of a parity
// run in parallel, a slab on one thread, the even parity first. The order in which a particle
// receives its pairs depends only on the parity and the place in the slab, never on the
// threads.
#pragma once

#include <array>

#include "engine/core/types.hpp"

namespace iksph {

template <int D>
struct HalfRows {
  // The rows other than a cell's own, as offsets along the axes 1 .. D - 1, in memory order.
  static constexpr int count = D == 2 ? 1 : 4;
  static constexpr std::array<std::array<int, 2>, count> offsets = [] {
    if constexpr (D == 2)
      return std::array<std::array<int, 2>, 1>{{{1, 0}}};
    else
      return std::array<std::array<int, 2>, 4>{{{1, 0}, {-1, 1}, {0, 1}, {1, 1}}};
  }();
};

template <int D>
struct SlabSchedule {
  static constexpr int parity_count = 2;

  // The slabs of a parity (0: even), and the j-th of them.
  static Index slabs_of_parity(const IVec<D>& dims, int parity) {
    return (dims[D - 1] - parity + 1) / 2;
  }
  static Index slab(int parity, Index j) { return 2 * j + parity; }

  static Index cells_per_slab(const IVec<D>& dims) {
    Index count = 1;
    for (int d = 0; d < D - 1; ++d)
      count *= dims[d];
    return count;
  }
  // The k-th cell of a slab, in memory order.
  static IVec<D> cell(const IVec<D>& dims, Index slab, Index k) {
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
