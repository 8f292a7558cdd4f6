// The pair terms in vector lanes (rate_pair_lanes.hpp) against RatePair's one pair at a time:
// the same pairs, the same rates to round-off, for the combinations of terms they take;
// and bit for bit the same for any thread count. Only builds with AVX-512 have the lanes (the
// release preset, which CI runs too).
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "engine/neighbours/pair_loop.hpp"
#include "engine/physics/gradient_correction/moment_lanes.hpp"
#include "engine/physics/rate_pair_lanes.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

#if IKSPH_RATE_PAIR_LANES

namespace {

constexpr Real kDx = 0.1, kH = 1.3 * kDx;

// A jittered lattice with random mid-step inputs, and room for the rates.
struct PairInputs {
  ParticleStore<2> store = test::lattice<2>(30, kDx, 0.3, 5);
  CellGrid<2> grid;
  // v (2), S (3), rho, c, volume, eta, M^-1 (3), Q = sigma M^-1 (4), 1 / rho
  std::vector<std::vector<Real>> inputs;
  std::vector<std::vector<Real>> rates;  // drho, acceleration (2), L (4), de

  PairInputs() {
    // Two coincident particles and one at almost exactly the support's radius.
    test::add_at(store, store.position_of(17));
    test::add_at(store, Vec<2>(store.position_of(40) + Vec<2>(2 * kH * (1 - 1e-15), 0)));
    grid.fit(store, 2 * kH, std::nullopt);
    grid.sort(store);
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    const Index n = store.size();
    inputs.assign(17, std::vector<Real>(n));
    for (Index i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k)
        inputs[k][i] = u(rng);  // v, m/s
      for (int k = 2; k < 5; ++k)
        inputs[k][i] = 0.1 * u(rng);             // sigma / rho^2: of the size of Pi_ij here
      inputs[5][i] = 1000 * (1 + 0.1 * u(rng));  // rho
      inputs[6][i] = 50 * (1 + 0.1 * u(rng));    // c
      inputs[7][i] = 0.01 * (1 + 0.1 * u(rng));  // m / rho
      inputs[8][i] = i % 5 == 0 ? 0 : 0.5 * (1 + u(rng));  // eta: some failed
      // An inverse moment near the identity, symmetric positive definite.
      inputs[9][i] = 1 + 0.2 * u(rng);
      inputs[10][i] = 1 + 0.2 * u(rng);
      inputs[11][i] = 0.2 * u(rng);
      // Q of the size of S rho^2, not symmetric.
      for (int k = 12; k < 16; ++k)
        inputs[k][i] = 1e5 * u(rng);
      inputs[16][i] = 1 / inputs[5][i];
    }
    auto mass = store.real(Field::mass);
    for (Index i = 0; i < n; ++i)
      mass[i] = 10 * (1 + 0.1 * u(rng));
  }

  RatePairData<2> data() {
    rates.assign(8, std::vector<Real>(store.size(), 0));
    RatePairData<2> d;
    for (int k = 0; k < 2; ++k) {
      d.v[k] = inputs[k].data();
      d.acceleration[k] = rates[1 + k].data();
    }
    for (int k = 0; k < 3; ++k)
      d.specific_stress[k] = inputs[2 + k].data();
    d.rho = inputs[5].data();
    d.sound_speed = inputs[6].data();
    d.volume = inputs[7].data();
    d.eta = inputs[8].data();
    for (int k = 0; k < 3; ++k)
      d.inverse_moment[k] = inputs[9 + k].data();
    for (int k = 0; k < 4; ++k)
      d.corrected_stress[k] = inputs[12 + k].data();
    d.inverse_density = inputs[16].data();
    d.mass = store.real(Field::mass).data();
    d.drho = rates[0].data();
    for (int k = 0; k < 4; ++k)
      d.velocity_gradient[k] = rates[3 + k].data();
    d.denergy = rates[7].data();
    d.set_smoothing_length(kH);
    d.alpha = 1.5;  // unequal, so that swapping them shows
    d.beta = 0.7;
    return d;
  }

  template <class Fn>
  std::size_t run(Fn&& fn, int threads) {
    omp_set_num_threads(threads);
    const std::size_t pairs = for_each_pair(grid, PositionView<2>(store), 2 * kH, fn);
    omp_set_num_threads(omp_get_num_procs());
    return pairs;
  }
};

template <class Terms>
void check_lanes_against_pairs() {
  PairInputs in;
  const CubicSpline<2> kernel(kH);
  const std::size_t pairs = in.run(RatePair<2, Terms>{in.data(), kernel}, 1);
  const auto reference = in.rates;
  const std::size_t lane_pairs = in.run(RatePairLanes<Terms>(in.data(), kernel), 1);
  REQUIRE(lane_pairs == pairs);
  const auto lanes = in.rates;
  for (std::size_t r = 0; r < lanes.size(); ++r) {
    INFO("rate " << r);
    Real scale = 0;
    for (Real v : reference[r])
      scale = std::max(scale, std::abs(v));
    if ((r == 7 && !Terms::energy) || (r == 0 && Terms::corrected)) {
      REQUIRE(scale == 0);
      continue;
    }
    REQUIRE(scale > 0);
    // The same ~10 terms a particle, rounded a little otherwise and summed in another order
    // (i's in eight lanes, added across at the end): round-off of a few 1e-16 of the largest
    // term; 1e-12 of the largest rate leaves room for sums that cancel, and a wrong term shows
    // at 1e-3 or more (the stress and viscosity terms are of a size here).
    for (std::size_t i = 0; i < lanes[r].size(); ++i)
      REQUIRE(std::abs(lanes[r][i] - reference[r][i]) <= 1e-12 * scale);
  }
  // The traversal is the same: the lanes' rounding does not depend on the thread count.
  for (int threads : {2, 3}) {
    in.run(RatePairLanes<Terms>(in.data(), kernel), threads);
    REQUIRE(in.rates == lanes);
  }
}

}  // namespace

TEST_CASE("a particle's eight lane sums are added across the lanes, each to its own",
          "[physics][pairs]") {
  using Lanes = RatePairLanes<PairTerms<true, false, false, Coupling::none, PairGradient::plain>>;
  Lanes::V s[8];
  for (int m = 0; m < 8; ++m)
    for (int lane = 0; lane < 8; ++lane)
      s[m][lane] = 8 * m + lane + (lane == 5 ? 0.25 : 0);  // exact in double
  const Lanes::V total = Lanes::sums_across_lanes(s);
  for (int m = 0; m < 8; ++m)
    REQUIRE(total[m] == 64 * m + 28.25);
}

TEST_CASE("pair terms in vector lanes equal the one-pair-at-a-time terms", "[physics][pairs]") {
  SECTION("viscosity") {
    check_lanes_against_pairs<PairTerms<true, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("no viscosity") {
    check_lanes_against_pairs<
        PairTerms<false, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("viscosity and energy") {
    check_lanes_against_pairs<PairTerms<true, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("energy") {
    check_lanes_against_pairs<PairTerms<false, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("pairwise coupling") {
    check_lanes_against_pairs<
        PairTerms<true, false, true, Coupling::pairwise, PairGradient::plain>>();
  }
  SECTION("gradient correction") {
    check_lanes_against_pairs<
        PairTerms<true, false, true, Coupling::none, PairGradient::mean_corrected>>();
  }
  SECTION("corrected formulation") {
    check_lanes_against_pairs<
        PairTerms<true, false, true, Coupling::none, PairGradient::corrected>>();
  }
  SECTION("corrected formulation, pairwise coupling") {
    check_lanes_against_pairs<
        PairTerms<true, false, true, Coupling::pairwise, PairGradient::corrected>>();
  }
  SECTION("all the lanes take") {
    check_lanes_against_pairs<
        PairTerms<true, false, true, Coupling::pairwise, PairGradient::mean_corrected>>();
  }
}

TEST_CASE("the gradient correction's moments in vector lanes equal MomentPair's",
          "[physics][pairs]") {
  PairInputs in;
  const CubicSpline<2> kernel(kH);
  const Index n = in.store.size();
  std::vector<std::vector<Real>> pairs(3, std::vector<Real>(n, 0)), lanes = pairs;
  const auto moment_pass = [&](std::vector<std::vector<Real>>& out) {
    MomentPair<2> m{{}, in.inputs[7].data(), kernel};
    for (int k = 0; k < 3; ++k)
      m.moment[k] = out[k].data();
    return m;
  };
  const std::size_t one = in.run(moment_pass(pairs), 1);
  const std::size_t eight = in.run(MomentLanes(moment_pass(lanes)), 1);
  REQUIRE(eight == one);
  for (int k = 0; k < 3; ++k) {
    Real scale = 0;
    for (Real v : pairs[k])
      scale = std::max(scale, std::abs(v));
    REQUIRE(scale > 0);
    // ~20 terms of one sign a particle on the diagonal: round-off of a few 1e-16 of the sum.
    for (Index i = 0; i < n; ++i)
      REQUIRE(std::abs(lanes[k][i] - pairs[k][i]) <= 1e-12 * scale);
  }
  for (int threads : {2, 3}) {
    std::vector<std::vector<Real>> again(3, std::vector<Real>(n, 0));
    in.run(MomentLanes(moment_pass(again)), threads);
    REQUIRE(again == lanes);
  }
}

#else

TEST_CASE("pair terms in vector lanes equal the one-pair-at-a-time terms", "[physics][pairs]") {
  WARN("built without AVX-512 (or in float): every scene takes RatePair, nothing to compare");
}

#endif
