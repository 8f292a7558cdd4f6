// The hourglass passes in vector lanes (hourglass_lanes.hpp) against the batched pairs
// (hourglass.hpp): the same pairs, the same sums to round-off, with two materials, failed
// particles and particles that take no part; and bit for bit the same for any thread count.
// Only builds with AVX-512 have the lanes (the release preset, which CI runs too).
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "engine/neighbours/pair_loop.hpp"
#include "engine/physics/hourglass/hourglass_lanes.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

#if IKSPH_HOURGLASS_LANES

namespace {

constexpr Real kDx = 0.1, kH = 1.3 * kDx;

struct HourglassInputs {
  ParticleStore<2> store = test::lattice<2>(30, kDx, 0.3, 5);
  CellGrid<2> grid;
  std::vector<std::vector<Real>> real;  // x0 (2), volume, member, F (4), rho, stiffness
  std::vector<Index> material;
  std::vector<std::vector<Real>> sums;  // M (3), N (4), acceleration (2)

  HourglassInputs() {
    grid.fit(store, 2 * kH, std::nullopt);
    grid.sort(store);
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    const Index n = store.size();
    real.assign(10, std::vector<Real>(n));
    material.resize(n);
    for (Index i = 0; i < n; ++i) {
      const Vec<2> x = store.position_of(i);
      for (int k = 0; k < 2; ++k)
        real[k][i] = 0.9 * x[k] + 0.05 * kDx * u(rng);  // a start that is not affine
      real[2][i] = kDx * kDx * (1 + 0.1 * u(rng));
      real[3][i] = i % 9 == 0 ? 0 : 1;  // some failed or yielded
      real[4][i] = 1.1 + 0.1 * u(rng), real[5][i] = 0.1 * u(rng);
      real[6][i] = 0.1 * u(rng), real[7][i] = 1.1 + 0.1 * u(rng);
      real[8][i] = 1000 * (1 + 0.1 * u(rng));
      real[9][i] = i % 11 == 0 ? 0 : 1e6 * (1 + 0.5 * u(rng));  // some take no part
      material[i] = i % 7 == 0 ? 1 : 0;
    }
    auto mass = store.real(Field::mass);
    for (Index i = 0; i < n; ++i)
      mass[i] = 10 * (1 + 0.1 * u(rng));
  }

  HourglassMomentPair<2> moments() {
    sums.assign(9, std::vector<Real>(store.size(), 0));
    HourglassMomentPair<2> d{CubicSpline<2>(kH)};
    for (int k = 0; k < 3; ++k)
      d.current[k] = sums[k].data();
    for (int k = 0; k < 4; ++k)
      d.start[k] = sums[3 + k].data();
    d.x0 = {real[0].data(), real[1].data()};
    d.volume = real[2].data();
    d.member = real[3].data();
    d.material = material.data();
    return d;
  }
  HourglassForcePair<2> forces() {
    sums.assign(9, std::vector<Real>(store.size(), 0));
    HourglassForcePair<2> d{CubicSpline<2>(kH)};
    for (int k = 0; k < 4; ++k)
      d.deformation[k] = real[4 + k].data();
    d.x0 = {real[0].data(), real[1].data()};
    d.acceleration = {sums[7].data(), sums[8].data()};
    d.mass = store.real(Field::mass).data();
    d.rho = real[8].data();
    d.stiffness = real[9].data();
    d.material = material.data();
    return d;
  }
  template <class Fn>
  void run(Fn&& fn, int threads) {
    omp_set_num_threads(threads);
    for_each_pair(grid, PositionView<2>(store), 2 * kH, fn);
    omp_set_num_threads(omp_get_num_procs());
  }
};

// Sums k of `lanes` against `pairs`: the same ~20 terms a particle, rounded otherwise and
// added in another order, so a few 1e-16 of the largest; 1e-12 of the largest sum leaves room
// for sums that cancel, and a wrong or missing term shows at 1e-2 or more.
void check_close(const std::vector<std::vector<Real>>& lanes,
                 const std::vector<std::vector<Real>>& pairs, int first, int last) {
  for (int k = first; k < last; ++k) {
    INFO("sum " << k);
    Real scale = 0;
    for (Real v : pairs[k])
      scale = std::max(scale, std::abs(v));
    REQUIRE(scale > 0);
    for (std::size_t i = 0; i < pairs[k].size(); ++i)
      REQUIRE(std::abs(lanes[k][i] - pairs[k][i]) <= 1e-12 * scale);
  }
}

}  // namespace

TEST_CASE("hourglass moments in lanes agree with the batched pairs", "[physics][hourglass]") {
  HourglassInputs in;
  auto pairs = in.moments();
  in.run(pairs, 1);
  const auto reference = in.sums;
  in.run(HourglassMomentLanes(in.moments()), 1);
  const auto lanes = in.sums;
  check_close(lanes, reference, 0, 7);
  for (int threads : {2, 3}) {
    in.run(HourglassMomentLanes(in.moments()), threads);
    REQUIRE(in.sums == lanes);
  }
}

TEST_CASE("hourglass forces in lanes agree with the batched pairs", "[physics][hourglass]") {
  HourglassInputs in;
  auto pairs = in.forces();
  in.run(pairs, 1);
  const auto reference = in.sums;
  in.run(HourglassForceLanes(in.forces()), 1);
  const auto lanes = in.sums;
  check_close(lanes, reference, 7, 9);
  for (int threads : {2, 3}) {
    in.run(HourglassForceLanes(in.forces()), threads);
    REQUIRE(in.sums == lanes);
  }
}

#endif
