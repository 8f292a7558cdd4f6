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

// A jittered lattice with random mid-step inputs, and room for the rates. In 2D with two
// coincident particles and one at almost exactly the support's radius; in 3D, whose distance
// test may round r^2 unlike the gathered path's (within_support.hpp), without the latter.
template <int D>
struct PairInputs {
  static constexpr int NS = symmetric_components<D>;
  // the inputs' offsets: v (D), S (NS), rho, c, volume, eta, M^-1 (NS), Q = sigma M^-1
  // (D^2), 1 / rho
  static constexpr int kS = D, kRho = kS + NS, kC = kRho + 1, kVolume = kC + 1, kEta = kVolume + 1,
                       kMoment = kEta + 1, kQ = kMoment + NS, kInverseRho = kQ + D * D,
                       kInputs = kInverseRho + 1;
  // the rates' offsets: drho, acceleration (D), L (D^2), de
  static constexpr int kAcceleration = 1, kGradient = 1 + D, kEnergy = 1 + D + D * D,
                       kRates = kEnergy + 1;
  ParticleStore<D> store = test::lattice<D>(D == 2 ? 30 : 10, kDx, 0.3, 5);
  CellGrid<D> grid;
  std::vector<std::vector<Real>> inputs;
  std::vector<std::vector<Real>> rates;

  PairInputs() {
    if constexpr (D == 2) {
      test::add_at(store, store.position_of(17));
      test::add_at(store, Vec<2>(store.position_of(40) + Vec<2>(2 * kH * (1 - 1e-15), 0)));
    } else {
      test::add_at(store, store.position_of(17));
    }
    grid.fit(store, 2 * kH, std::nullopt);
    grid.sort(store);
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    const Index n = store.size();
    inputs.assign(kInputs, std::vector<Real>(n));
    for (Index i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k)
        inputs[k][i] = u(rng);  // v, m/s
      for (int k = 0; k < NS; ++k)
        inputs[kS + k][i] = 0.1 * u(rng);              // sigma / rho^2: of the size of Pi_ij here
      inputs[kRho][i] = 1000 * (1 + 0.1 * u(rng));     // rho
      inputs[kC][i] = 50 * (1 + 0.1 * u(rng));         // c
      inputs[kVolume][i] = 0.01 * (1 + 0.1 * u(rng));  // m / rho
      inputs[kEta][i] = i % 5 == 0 ? 0 : 0.5 * (1 + u(rng));  // eta: some failed
      // An inverse moment near the identity (symmetric; diagonal first, as tensor.hpp).
      for (int k = 0; k < NS; ++k)
        inputs[kMoment + k][i] = k < D ? 1 + 0.2 * u(rng) : 0.2 * u(rng);
      // Q of the size of S rho^2, not symmetric.
      for (int k = 0; k < D * D; ++k)
        inputs[kQ + k][i] = 1e5 * u(rng);
      inputs[kInverseRho][i] = 1 / inputs[kRho][i];
    }
    auto mass = store.real(Field::mass);
    for (Index i = 0; i < n; ++i)
      mass[i] = 10 * (1 + 0.1 * u(rng));
  }

  RatePairData<D> data() {
    rates.assign(kRates, std::vector<Real>(store.size(), 0));
    RatePairData<D> d;
    for (int k = 0; k < D; ++k) {
      d.v[k] = inputs[k].data();
      d.acceleration[k] = rates[kAcceleration + k].data();
    }
    for (int k = 0; k < NS; ++k) {
      d.specific_stress[k] = inputs[kS + k].data();
      d.inverse_moment[k] = inputs[kMoment + k].data();
    }
    d.rho = inputs[kRho].data();
    d.sound_speed = inputs[kC].data();
    d.volume = inputs[kVolume].data();
    d.eta = inputs[kEta].data();
    for (int k = 0; k < D * D; ++k) {
      d.corrected_stress[k] = inputs[kQ + k].data();
      d.velocity_gradient[k] = rates[kGradient + k].data();
    }
    d.inverse_density = inputs[kInverseRho].data();
    d.mass = store.real(Field::mass).data();
    d.drho = rates[0].data();
    d.denergy = rates[kEnergy].data();
    d.set_smoothing_length(kH);
    d.alpha = 1.5;  // unequal, so that swapping them shows
    d.beta = 0.7;
    return d;
  }

  template <class Fn>
  std::size_t run(Fn&& fn, int threads) {
    omp_set_num_threads(threads);
    const std::size_t pairs = for_each_pair(grid, PositionView<D>(store), 2 * kH, fn);
    omp_set_num_threads(omp_get_num_procs());
    return pairs;
  }
};

template <int D, class Terms>
void check_lanes_against_pairs() {
  using Inputs = PairInputs<D>;
  Inputs in;
  const CubicSpline<D> kernel(kH);
  const std::size_t pairs = in.run(RatePair<D, Terms>{in.data(), kernel}, 1);
  const auto reference = in.rates;
  const std::size_t lane_pairs = in.run(RatePairLanes<D, Terms>(in.data(), kernel), 1);
  REQUIRE(lane_pairs == pairs);
  const auto lanes = in.rates;
  for (int r = 0; r < Inputs::kRates; ++r) {
    INFO("rate " << r);
    Real scale = 0;
    for (Real v : reference[r])
      scale = std::max(scale, std::abs(v));
    if ((r == Inputs::kEnergy && !Terms::energy) || (r == 0 && Terms::corrected)) {
      REQUIRE(scale == 0);
      continue;
    }
    REQUIRE(scale > 0);
    // The same ~10 (2D) or ~40 (3D) terms a particle, rounded a little otherwise and summed
    // in another order (i's in eight lanes, added across at the end): round-off of a few
    // 1e-16 of the largest term; 1e-12 of the largest rate leaves room for sums that cancel,
    // and a wrong term shows at 1e-3 or more (the stress and viscosity terms are of a size).
    for (std::size_t i = 0; i < lanes[r].size(); ++i)
      REQUIRE(std::abs(lanes[r][i] - reference[r][i]) <= 1e-12 * scale);
  }
  // The traversal is the same: the lanes' rounding does not depend on the thread count.
  for (int threads : {2, 3}) {
    in.run(RatePairLanes<D, Terms>(in.data(), kernel), threads);
    REQUIRE(in.rates == lanes);
  }
}

}  // namespace

TEST_CASE("a particle's eight lane sums are added across the lanes, each to its own",
          "[physics][pairs]") {
  using Lanes =
      RatePairLanes<2, PairTerms<true, false, false, Coupling::none, PairGradient::plain>>;
  Lanes::V s[8];
  for (int m = 0; m < 8; ++m)
    for (int lane = 0; lane < 8; ++lane)
      s[m][lane] = 8 * m + lane + (lane == 5 ? 0.25 : 0);  // exact in double
  const Lanes::V total = Lanes::sums_across_lanes(s);
  for (int m = 0; m < 8; ++m)
    REQUIRE(total[m] == 64 * m + 28.25);
}

TEMPLATE_TEST_CASE_SIG("pair terms in vector lanes equal the one-pair-at-a-time terms",
                       "[physics][pairs]", ((int D), D), 2, 3) {
  SECTION("viscosity") {
    check_lanes_against_pairs<D,
                              PairTerms<true, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("no viscosity") {
    check_lanes_against_pairs<
        D, PairTerms<false, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("viscosity and energy") {
    check_lanes_against_pairs<D,
                              PairTerms<true, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("energy") {
    check_lanes_against_pairs<D,
                              PairTerms<false, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("pairwise coupling") {
    check_lanes_against_pairs<
        D, PairTerms<true, false, true, Coupling::pairwise, PairGradient::plain>>();
  }
  SECTION("gradient correction") {
    check_lanes_against_pairs<
        D, PairTerms<true, false, true, Coupling::none, PairGradient::mean_corrected>>();
  }
  SECTION("corrected formulation") {
    check_lanes_against_pairs<
        D, PairTerms<true, false, true, Coupling::none, PairGradient::corrected>>();
  }
  SECTION("corrected formulation, pairwise coupling") {
    check_lanes_against_pairs<
        D, PairTerms<true, false, true, Coupling::pairwise, PairGradient::corrected>>();
  }
  SECTION("all the lanes take") {
    check_lanes_against_pairs<
        D, PairTerms<true, false, true, Coupling::pairwise, PairGradient::mean_corrected>>();
  }
}

TEST_CASE("the gradient correction's moments in vector lanes equal MomentPair's",
          "[physics][pairs]") {
  PairInputs<2> in;
  const CubicSpline<2> kernel(kH);
  const Index n = in.store.size();
  std::vector<std::vector<Real>> pairs(3, std::vector<Real>(n, 0)), lanes = pairs;
  const auto moment_pass = [&](std::vector<std::vector<Real>>& out) {
    MomentPair<2> m{{}, in.inputs[PairInputs<2>::kVolume].data(), kernel};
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
