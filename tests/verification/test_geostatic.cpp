// A laterally confined column under gravity, brought to rest by damping: the in-situ stress
// of a soil layer (DESIGN.md 1.10). Exact solution: sigma_v = -rho g depth and, in plane
// strain with eps_xx = eps_zz = 0, sigma_h = nu / (1 - nu) sigma_v.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/bodies.hpp"
#include "tests/support/probes.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.02;
constexpr Real kWidth = 0.6;
constexpr Real kHeight = 1.0;
constexpr Real kGravity = 9.81;

// Column particles, three layers of rollers (v_x held) each side and three fixed layers below.
Simulation<2> column(Real poisson_ratio) {
  Material m = test::soft_solid();
  m.poisson_ratio = poisson_ratio;
  ParticleStore<2> store;
  store.enable(Field::fixed_axes);
  const FillSpec<2> solid{0, Role::solid, m.density};
  fill_box(store, Box<2>{Vec<2>(0, 0), Vec<2>(kWidth, kHeight)}, kDx, solid);
  const Index column_end = store.size();
  fill_box(store, Box<2>{Vec<2>(-3 * kDx, 0), Vec<2>(0, kHeight)}, kDx, solid);
  fill_box(store, Box<2>{Vec<2>(kWidth, 0), Vec<2>(kWidth + 3 * kDx, kHeight)}, kDx, solid);
  for (Index i = column_end; i < store.size(); ++i)
    store.integer(Field::fixed_axes)[i] = 0b01;
  fill_box(store, Box<2>{Vec<2>(-3 * kDx, -3 * kDx), Vec<2>(kWidth + 3 * kDx, 0)}, kDx,
           FillSpec<2>{0, Role::fixed, m.density});
  PhysicsParameters<2> p;
  p.dx = kDx;
  p.gravity = Vec<2>(0, -kGravity);
  // About the fundamental mode's angular frequency pi c / (2 H): close to critical.
  p.damped = true;
  p.modules.set(kDampingRate, M_PI * ConstitutiveModel(m).wave_speed() / (2 * kHeight));
  // gradient_correction: without it the truncated supports at the free top soften the
  // lateral response, and K0 at 3.5 h below the surface came out 5.2 % low (0.4 % with it).
  return Simulation<2>(
      std::move(store), {m},
      {Effect::gravity, Effect::damping, Effect::viscosity, Effect::gradient_correction}, p);
}

struct Settled {
  Real worst_vertical = 0;    // max |sigma_yy / (-rho g depth) - 1|
  Real worst_ratio = 0;       // max |sigma_xx / sigma_yy / k0 - 1| (k0 > 0)
  Real worst_horizontal = 0;  // max |sigma_xx| / rho g H (for k0 = 0)
  Real kinetic_fraction = 0;  // final / peak kinetic energy
  int probed = 0;
};

Settled settle(Real poisson_ratio) {
  Simulation<2> sim = column(poisson_ratio);
  Real peak = 0;
  // 0.25 s: about four damping times of the fundamental mode.
  while (sim.time() < 0.25) {
    sim.step();
    peak = std::max(peak, sim.energies().kinetic);
  }
  Settled out;
  out.kinetic_fraction = sim.energies().kinetic / peak;
  const auto& s = sim.particles();
  const Real rho_g = sim.materials()[0].density * kGravity;
  const Real k0 = poisson_ratio / (1 - poisson_ratio);
  const Real margin = 3 * sim.kernel().h();
  // The particle stresses carry a small odd-even layering (rows alternate by up to 4 % near
  // the fixed base, SPH's zero-energy mode, which damping of velocities does not remove);
  // the field is read as SPH reads any field, its kernel (Shepard) average.
  std::vector<Real> sxx(s.size()), syy(s.size());
  for (Index i = 0; i < s.size(); ++i) {
    sxx[i] = test::sigma_xx(sim, i);
    syy[i] = -sim.pressure(i) + s.real(Field::deviatoric_stress, 1)[i];
  }
  for (Index i = 0; i < s.size(); ++i) {
    const Vec<2> x0(s.real(Field::initial_position, 0)[i], s.real(Field::initial_position, 1)[i]);
    // More than 3h from every boundary: the sides, the base and the free top.
    if (x0[0] < margin || x0[0] > kWidth - margin || x0[1] < margin || x0[1] > kHeight - margin)
      continue;
    const Real depth = kHeight - x0[1];
    Real weight = 0, mean_xx = 0, mean_yy = 0;
    for (Index j = 0; j < s.size(); ++j) {
      const Real w = sim.kernel().value((s.position_of(i) - s.position_of(j)).norm()) *
                     s.real(Field::mass)[j] / s.real(Field::density)[j];
      weight += w, mean_xx += w * sxx[j], mean_yy += w * syy[j];
    }
    mean_xx /= weight, mean_yy /= weight;
    out.worst_vertical = std::max(out.worst_vertical, std::abs(mean_yy / (-rho_g * depth) - 1));
    if (k0 > 0) out.worst_ratio = std::max(out.worst_ratio, std::abs(mean_xx / mean_yy / k0 - 1));
    out.worst_horizontal = std::max(out.worst_horizontal, std::abs(mean_xx) / (rho_g * kHeight));
    ++out.probed;
  }
  return out;
}

}  // namespace

TEST_CASE("geostatic column: sigma_v = rho g z and sigma_h / sigma_v = nu / (1 - nu)",
          "[verification][geostatic]") {
  const Settled r = settle(0.3);
  INFO("vertical error " << r.worst_vertical << ", K0 error " << r.worst_ratio
                         << ", kinetic energy left " << r.kinetic_fraction);
  REQUIRE(r.probed > 100);
  CHECK(r.kinetic_fraction < 1e-3);  // at rest: the stresses are the static ones
  CHECK(r.worst_vertical < 0.03);    // the 3 %
  CHECK(r.worst_ratio < 0.05);       // the 5 %
}

TEST_CASE("geostatic column with nu = 0 has no horizontal stress", "[verification][geostatic]") {
  const Settled r = settle(0.0);
  INFO("largest |sigma_h| / rho g H " << r.worst_horizontal);
  CHECK(r.worst_vertical < 0.03);
  // Without tau_zz the in-plane deviator would carry a spurious share; 1 % of the base stress.
  CHECK(r.worst_horizontal < 0.01);
}
