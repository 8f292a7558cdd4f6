// A material: elastic constants, equation of state (DESIGN.md 1.4) and strength (1.6).
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "engine/core/types.hpp"

namespace iksph {

enum class EquationOfState { linear, mie_gruneisen };

struct Material {
  std::string name = "material";
  Real density = 0;         // rho0, kg/m^3
  Real youngs_modulus = 0;  // Pa
  Real poisson_ratio = 0;
  EquationOfState eos = EquationOfState::linear;
  // Mie-Gruneisen: bulk sound speed c0 (m/s), Hugoniot slope s, Gruneisen parameter Gamma.
  Real gruneisen_c0 = 0;
  Real gruneisen_s = 0;
  Real gruneisen_gamma = 0;
  // Strength; the defaults never fail.
  Real cohesion = std::numeric_limits<Real>::infinity();  // Pa
  Real friction_angle_deg = 0;
  Real tensile_strength = std::numeric_limits<Real>::infinity();  // Pa

  Real shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
  Real bulk_modulus() const {
    if (eos == EquationOfState::mie_gruneisen) return density * gruneisen_c0 * gruneisen_c0;
    return youngs_modulus / (3 * (1 - 2 * poisson_ratio));
  }
  // P-wave speed, the signal speed of the time step.
  Real wave_speed() const {
    return std::sqrt((bulk_modulus() + Real(4) / 3 * shear_modulus()) / density);
  }
  bool needs_energy() const { return eos == EquationOfState::mie_gruneisen; }

  // Pressure (compression positive) from density and specific internal energy.
  Real pressure(Real rho, Real energy) const;
};

// A material with its derived constants worked out once, for the per-particle loops of a step
// (each would otherwise cost divisions, a square root and trigonometry per particle).
class MaterialModel {
 public:
  explicit MaterialModel(const Material& m)
      : m_(m),
        bulk_(m.bulk_modulus()),
        shear_(m.shear_modulus()),
        wave_speed_(m.wave_speed()),
        inverse_density_(1 / m.density) {}

  Real bulk_modulus() const { return bulk_; }
  Real shear_modulus() const { return shear_; }
  Real wave_speed() const { return wave_speed_; }
  const Material& material() const { return m_; }

  Real pressure(Real rho, Real energy) const {
    // rho - rho0 is exact near rho0 (and zero at it: a body at rest density has no pressure).
    const Real mu = (rho - m_.density) * inverse_density_;
    if (m_.eos == EquationOfState::linear) return bulk_ * mu;
    Real hugoniot = bulk_ * mu;
    if (mu > 0) {
      const Real denominator = 1 - (m_.gruneisen_s - 1) * mu;
      hugoniot = bulk_ * mu * (1 + mu) / (denominator * denominator);
    }
    return (1 - m_.gruneisen_gamma * mu / 2) * hugoniot + m_.gruneisen_gamma * rho * energy;
  }

 private:
  Material m_;
  Real bulk_, shear_, wave_speed_, inverse_density_;
};

inline Real Material::pressure(Real rho, Real energy) const {
  return MaterialModel(*this).pressure(rho, energy);
}

}  // namespace iksph
