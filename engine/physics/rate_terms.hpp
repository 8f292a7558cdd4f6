// The rate pair terms of a step summed over the traversal by the path this build and the
// terms allow: the vector lanes (rate_pair_lanes.hpp: 2D and 3D, double, AVX-512, the terms they
// take, no cracks) or RatePair pair by pair (rate_pair.hpp), through the crack filter when
// the scene has cracks. Both give the same pairs and agree to round-off
// (tests/unit/physics/test_rate_pair_lanes.cpp); the skeleton only asks for the sums.
#pragma once

#include "engine/cracks/crack_filter.hpp"
#include "engine/physics/rate_pair.hpp"
#include "engine/physics/rate_pair_lanes.hpp"

namespace iksph {

// Returns the pairs evaluated.
template <int D, class Terms>
std::size_t sum_rate_terms(const CellGrid<D>& grid, const PositionView<D>& positions,
                           const RatePairData<D>& data, const CubicSpline<D>& kernel,
                           const CrackCut<D>& cut) {
#if IKSPH_RATE_PAIR_LANES
  if constexpr (rate_pair_in_lanes<D, Terms>)
    if (!cut.cracks || cut.cracks->empty())  // the crack filter takes pairs one by one
      return for_each_pair(grid, positions, kernel.support(),
                           RatePairLanes<D, Terms>(data, kernel));
#endif
  return for_each_uncut_pair(grid, positions, kernel.support(), RatePair<D, Terms>{data, kernel},
                             cut);
}

}  // namespace iksph
