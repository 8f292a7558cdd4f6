// Small bodies the physics tests build in code.
#pragma once

#include <cmath>

#include "engine/sim/lattice_fill.hpp"
#include "engine/sim/simulation.hpp"

namespace iksph::test {

inline Material soft_solid() {
  Material m;
  m.name = "test solid";
  m.density = 1000;
  m.youngs_modulus = 1e6;
  m.poisson_ratio = 0.3;
  return m;
}

inline Material gruneisen_solid() {
  Material m = soft_solid();
  m.model = "mie_gruneisen";
  // Bulk modulus rho0 c0^2 = 0.8 MPa, near the linear one of soft_solid (0.83 MPa).
  m.set("c0", std::sqrt(0.8e6 / 1000)).set("s", 1.5).set("gamma", 2.0);
  return m;
}

// A free square body of n x n particles, spacing dx, lower corner at the origin.
inline ParticleStore<2> square(int n, Real dx) {
  ParticleStore<2> store;
  fill_box(store, Box<2>{Vec<2>::Zero(), Vec<2>::Constant(n * dx)}, dx,
           FillSpec<2>{0, Role::solid, 1000});
  return store;
}

}  // namespace iksph::test
