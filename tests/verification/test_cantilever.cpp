// The oscillating plate of Gray, Monaghan & Swift (2001) against the plane-strain thin-plate
// period T = 0.254 s.
// - The paper formulation (the source's): at the resolutions CI affords (6 and 10 particles
//   through the thickness) the period is 32 % and 20 % long; with gradient_correction it is
//   12.8 %, 7.8 % and 6.8 % long at 10, 16 and 20 rows (cases/README.md). The test holds that
//   bound as measured — longer than theory, converging — so that a regression shows.
// - The corrected formulation with the hourglass control (issue #17): 12.4 %, 5.8 %, 2.9 %
//   and 2.1 % long at 6, 10, 16 and 20 rows. CI checks 6 and 10 rows; the bound
//   (within 5 % at 20 rows, the error halving from 10) is the hidden test "[long]", which
//   `ctest --test-dir build/release -L long` runs (about a minute and a half).
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/cantilever.hpp"
#include "tests/support/probes.hpp"

using namespace iksph;

namespace {

// Period from the tip's vertical velocity: its first two zero crossings are half a period
// apart.
// Artificial stress as in the source of the benchmark: without it the tension side of the
// 10-row plate starts to clump and the period jumps (0.37 s).
Real period(int rows, EffectSet effects = {Effect::viscosity, Effect::artificial_stress},
            Formulation formulation = Formulation::paper) {
  Simulation<2> sim = test::Cantilever::make(rows, 0.01, effects, formulation);
  if (effects.has(Effect::hourglass)) sim.parameters().modules.set(kHourglassStiffness, 1.0);
  const auto& s = sim.particles();
  Index tip = -1;
  Real best = -1;
  for (Index i = 0; i < s.size(); ++i) {
    const Vec<2> x = s.position_of(i);
    if (std::abs(x[1] - test::Cantilever::thickness / 2) < test::Cantilever::thickness / rows &&
        x[0] > best)
      best = x[0], tip = s.integer(Field::id)[i];
  }
  std::vector<Real> crossings;
  Real last_v = 1, last_t = 0;
  while (crossings.size() < 2 && sim.time() < 0.5) {
    sim.step();
    const Real v = s.real(Field::velocity, 1)[test::index_of_id(s, tip)];
    if ((last_v > 0) != (v > 0))
      crossings.push_back(last_t + last_v / (last_v - v) * (sim.time() - last_t));
    last_v = v, last_t = sim.time();
  }
  REQUIRE(crossings.size() == 2);
  return 2 * (crossings[1] - crossings[0]);
}

}  // namespace

TEST_CASE("cantilever plate period converges towards the thin-plate value",
          "[verification][cantilever]") {
  const Real theory = test::Cantilever::period();
  REQUIRE(theory == Approx(0.254).epsilon(0.002));
  const Real coarse = period(6), fine = period(10);
  INFO("period " << coarse << " s (6 rows), " << fine << " s (10 rows), theory " << theory);
  CHECK(coarse > fine);
  CHECK(fine > theory);
  // Measured 1.32 and 1.20 x theory; 1/rows convergence predicts the ratio of the errors
  // (6 -> 10 rows: 0.6) within the spread of a first-order fit.
  CHECK(fine / theory - 1 < 0.25);
  CHECK((fine / theory - 1) / (coarse / theory - 1) < 0.9);
}

// The corrected formulation keeps the tension side from clumping without the artificial
// stress once the hourglass control holds the particle-scale modes (with the artificial
// stress instead: 10.8 % at 10 rows, 5.8 % at 20).
Real corrected_period(int rows) {
  return period(rows, {Effect::viscosity, Effect::hourglass}, Formulation::corrected);
}

TEST_CASE("cantilever plate with the corrected formulation: within 6 % at 10 rows",
          "[verification][cantilever]") {
  const Real theory = test::Cantilever::period();
  const Real coarse = corrected_period(6), fine = corrected_period(10);
  INFO("period " << coarse << " s (6 rows), " << fine << " s (10 rows), theory " << theory);
  // Measured +12.4 % and +5.8 %: the paper formulation's 20 % at 10 rows cut to a third. The
  // bounds leave a tenth of the error for round-off of the crossing times; the ratio of the
  // errors (0.47) is what first-order convergence predicts (0.6) or better.
  CHECK(fine > theory);
  CHECK(fine / theory - 1 < 0.065);
  CHECK((fine / theory - 1) / (coarse / theory - 1) < 0.6);
}

TEST_CASE("cantilever plate with the corrected formulation: within 5 % at 20 rows", "[.][long]") {
  const Real theory = test::Cantilever::period();
  const Real coarse = corrected_period(10), fine = corrected_period(20);
  INFO("period " << coarse << " s (10 rows), " << fine << " s (20 rows), theory " << theory);
  // The bound. Measured +5.8 % and +2.1 %: the error falls by 0.37 from 10 to 20 rows.
  CHECK(std::abs(fine / theory - 1) < 0.05);
  CHECK(std::abs(fine / theory - 1) < 0.5 * std::abs(coarse / theory - 1));
}
