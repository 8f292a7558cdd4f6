// The strength keys and the state the plastic models share (drucker_prager, mohr_coulomb):
// c, phi and the dilatancy angle psi as the soil's Mohr-Coulomb parameters, which each model
// fits its surface and potential to, the accumulated plastic shear strain they write, and the
// softening of c and phi with that strain.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/materials/material.hpp"
#include "engine/materials/model_info.hpp"
#include "engine/particles/role.hpp"

namespace iksph {

inline constexpr KeySpec kPlasticStrengthKeys[] = {
    {.table = "materials",
     .name = "cohesion",
     .kind = KeyKind::number,
     .unit = "Pa",
     .help = "c",
     .lower = at_least(0)},
    {.table = "materials",
     .name = "friction_angle",
     .kind = KeyKind::number,
     .fallback = "0.0",
     .unit = "degree",
     .help = "phi",
     .lower = at_least(0),
     .upper = below(90)},
    {.table = "materials",
     .name = "dilatancy_angle",
     .kind = KeyKind::number,
     .fallback = "0.0",
     .unit = "degree",
     .help = "psi, at most phi (psi = phi: associated flow)",
     .lower = at_least(0),
     .upper = below(90)},
};

// Softening of c and phi with the accumulated plastic shear strain kappa, shared by both
// plastic models: linear from the peak (cohesion, friction_angle) at kappa = 0 to the residual
// values at kappa = softening_strain, constant beyond. Absent residual keys: no softening.
inline constexpr KeySpec kSofteningKeys[] = {
    {.table = "materials",
     .name = "residual_cohesion",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .unit = "Pa",
     .help = "c once kappa reaches softening_strain, at most cohesion",
     .lower = at_least(0),
     .default_note = "cohesion (no softening of c)"},
    {.table = "materials",
     .name = "residual_friction_angle",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .unit = "degree",
     .help = "phi once kappa reaches softening_strain, at most friction_angle; psi is held "
             "at or below the softened phi",
     .lower = at_least(0),
     .upper = below(90),
     .default_note = "friction_angle (no softening of phi)"},
    {.table = "materials",
     .name = "softening_strain",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .help = "accumulated plastic shear strain kappa at which c and phi reach their residual "
             "values (linear from the peak); needed with either residual key",
     .lower = above(0),
     .default_note = "none"},
};

// The strength at a plastic shear strain: c, phi and psi (degrees).
struct PlasticStrength {
  Real cohesion = 0, friction = 0, dilatancy = 0;
};

// phi and psi of a material, psi checked against phi.
struct FrictionAngles {
  Real friction = 0, dilatancy = 0;  // degrees
};
inline FrictionAngles friction_angles(const Material& m) {
  const FrictionAngles a{m.parameter("friction_angle", 0), m.parameter("dilatancy_angle", 0)};
  if (a.dilatancy > a.friction)
    throw InputError("material '" + m.name + "': dilatancy_angle " + std::to_string(a.dilatancy) +
                     " exceeds friction_angle " + std::to_string(a.friction) +
                     " (a soil dilates at most as much as it rubs)");
  return a;
}

// A material's softening, read and checked once. Explicit in kappa: a step's return uses the
// strength at the kappa the step starts from, so a return lands on the surface of that
// strength and the next step's smaller surface takes up the rest.
class Softening {
 public:
  // None when the material names no residual value.
  static std::optional<Softening> of(const Material& m) {
    if (const auto p = problem(m))
      throw InputError("material '" + m.name + "': " + std::string(p->key) + " " + p->message);
    const Real c = m.parameter("cohesion"), phi = m.parameter("friction_angle", 0);
    if (!named(m)) return std::nullopt;
    const FrictionAngles peak = friction_angles(m);
    return Softening({c, peak.friction, peak.dilatancy}, m.parameter("residual_cohesion", c),
                     m.parameter("residual_friction_angle", phi), m.parameter("softening_strain"));
  }

  // What is wrong with a material's softening keys, and the key at fault; none when nothing.
  struct Problem {
    std::string_view key;
    std::string message;
  };
  static std::optional<Problem> problem(const Material& m) {
    const Real c = m.parameter("cohesion"), phi = m.parameter("friction_angle", 0);
    const bool strain = !std::isnan(m.parameter("softening_strain"));
    if (!named(m))
      return strain ? std::optional<Problem>({"softening_strain",
                                              "given without residual_cohesion or "
                                              "residual_friction_angle: nothing to soften"})
                    : std::nullopt;
    const std::string_view named_key = std::isnan(m.parameter("residual_cohesion"))
                                           ? "residual_friction_angle"
                                           : "residual_cohesion";
    if (!strain)
      return Problem{named_key,
                     "residual values need softening_strain, the plastic shear strain "
                     "at which they are reached"};
    if (m.parameter("residual_cohesion", c) > c)
      return Problem{"residual_cohesion", "exceeds cohesion " + number_text(c) +
                                              " (softening only lowers the strength)"};
    if (m.parameter("residual_friction_angle", phi) > phi)
      return Problem{"residual_friction_angle", "exceeds friction_angle " + number_text(phi) +
                                                    " (softening only lowers the strength)"};
    return std::nullopt;
  }

  PlasticStrength at(Real kappa) const {
    const Real w = std::min(kappa / strain_, Real(1));
    const Real phi = peak_.friction + w * (residual_friction_ - peak_.friction);
    return {peak_.cohesion + w * (residual_cohesion_ - peak_.cohesion), phi,
            std::min(peak_.dilatancy, phi)};
  }
  const PlasticStrength& peak() const { return peak_; }
  PlasticStrength residual() const { return at(strain_); }
  Real strain() const { return strain_; }

 private:
  Softening(PlasticStrength peak, Real residual_cohesion, Real residual_friction, Real strain)
      : peak_(peak),
        residual_cohesion_(residual_cohesion),
        residual_friction_(residual_friction),
        strain_(strain) {}
  static std::string number_text(Real v) {
    std::ostringstream text;
    text << v;
    return text.str();
  }
  static bool named(const Material& m) {
    return !std::isnan(m.parameter("residual_cohesion")) ||
           !std::isnan(m.parameter("residual_friction_angle"));
  }

  PlasticStrength peak_;
  Real residual_cohesion_ = 0, residual_friction_ = 0;  // psi follows phi (at())
  Real strain_ = 1;
};

// The plastic models' pressure law: K ln(rho / rho0), whose bulk modulus is K at any density
// (elastic_response.hpp says why).
inline ElasticResponse logarithmic(ElasticResponse e) {
  e.logarithmic_law = true;
  return e;
}

// Which particles a plastic model returns to its surface: fixed ones too, since their stress
// enters their neighbours' forces, and a boundary of fixed particles left elastic would carry
// more shear than the soil it bounds (a column collapsing on such a floor ran out 20 % less).
// Stress particles keep the state prescribed to them.
constexpr bool returns_role(Index role) {
  return role != role_of(Role::stress_boundary);
}

inline constexpr StateComponent kPlasticShearStrain[] = {{"plastic_shear_strain", "-"}};

}  // namespace iksph
