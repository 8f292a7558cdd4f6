// The oscillating elastic plate of Gray, Monaghan & Swift (2001): L = 0.2 m, H = 0.02 m,
// rho = 1000, E = 2 MPa, nu = 0.3975, clamped over L/4, started with the first bending mode's
// velocity profile scaled to a tip speed V_f c0 (c0 = sqrt(K / rho)).
#pragma once

#include <cmath>

#include "engine/sim/initial_conditions.hpp"
#include "engine/sim/lattice_fill.hpp"
#include "engine/sim/simulation.hpp"

namespace iksph::test {

struct Cantilever {
  static constexpr Real length = 0.2;
  static constexpr Real thickness = 0.02;
  static constexpr Real kl = 1.875104;  // first root of cos(kL) cosh(kL) = -1

  static Material material() {
    Material m;
    m.name = "rubber-like plate";
    m.density = 1000;
    m.youngs_modulus = 2e6;
    m.poisson_ratio = 0.3975;
    return m;
  }

  // Thin-plate (plane strain) first-mode period: omega^2 = E' H^2 k^4 / (12 rho), E' = E/(1-nu^2).
  static Real period() {
    const Material m = material();
    const Real e_plane = m.youngs_modulus / (1 - m.poisson_ratio * m.poisson_ratio);
    const Real k = kl / length;
    const Real omega =
        std::sqrt(e_plane * thickness * thickness * std::pow(k, 4) / (12 * m.density));
    return 2 * M_PI / omega;
  }

  // particles_across: rows through the thickness. The clamp is fixed particles over L/4.
  static Simulation<2> make(int particles_across, Real tip_speed_fraction, EffectSet effects,
                            Formulation formulation = Formulation::paper) {
    const Material m = material();
    const Real dx = thickness / particles_across;
    ParticleStore<2> store;
    fill_box(store, Box<2>{Vec<2>(0, 0), Vec<2>(length, thickness)}, dx,
             FillSpec<2>{0, Role::solid, m.density});
    fill_box(store, Box<2>{Vec<2>(-length / 4, 0), Vec<2>(0, thickness)}, dx,
             FillSpec<2>{0, Role::fixed, m.density});
    const Real c0 = std::sqrt(ConstitutiveModel(m).bulk_modulus() / m.density);
    const Real tip = tip_speed_fraction * c0;
    for (Index i = 0; i < store.size(); ++i) {
      const Real x = store.position_of(i)[0];
      if (x > 0) store.real(Field::velocity, 1)[i] = tip * cantilever_mode(x, length);
    }
    PhysicsParameters<2> p;
    p.dx = dx;
    p.modules.set(kViscosityAlpha, 1);
    p.modules.set(kViscosityBeta, 1);
    p.formulation = formulation;
    return Simulation<2>(std::move(store), {m}, effects, p);
  }
};

}  // namespace iksph::test
