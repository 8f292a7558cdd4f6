// Model `mie_gruneisen`: the source's eq. 2 (DESIGN.md 1.4), with mu = rho/rho0 - 1,
//   p_H = rho0 c0^2 mu (1 + mu) / (1 - (s - 1) mu)^2 for mu > 0, rho0 c0^2 mu otherwise,
//   p = (1 - Gamma mu / 2) p_H + Gamma rho e,
// and the deviator's shear modulus from E and nu. Needs the energy equation. No failure.
#pragma once

#include "engine/materials/linear_elastic.hpp"

namespace iksph {

inline constexpr KeySpec kMieGruneisenKeys[] = {
    kElasticKeys[0],
    kElasticKeys[1],
    {.table = "materials",
     .name = "c0",
     .kind = KeyKind::number,
     .unit = "m/s",
     .help = "bulk sound speed",
     .lower = above(0)},
    {.table = "materials",
     .name = "s",
     .kind = KeyKind::number,
     .help = "Hugoniot slope",
     .lower = at_least(1)},
    {.table = "materials",
     .name = "gamma",
     .kind = KeyKind::number,
     .help = "Gruneisen parameter",
     .lower = at_least(0)},
};

class MieGruneisen {
 public:
  static constexpr ModelInfo info{
      .name = "mie_gruneisen",
      .help =
          "the source's Mie-Gruneisen equation of state (DESIGN.md 1.4); needs the energy "
          "equation, which it switches on; never fails",
      .keys = kMieGruneisenKeys,
      .fields = {},
      .needs_energy = true,
  };
  explicit MieGruneisen(const Material& m) {
    const Real c0 = m.parameter("c0");
    elastic_ = ElasticResponse::linear(m.density, m.density * c0 * c0, m.shear_modulus());
    elastic_.gruneisen_law = true;
    elastic_.hugoniot_slope = m.parameter("s");
    elastic_.gruneisen = m.parameter("gamma");
  }
  ElasticResponse elastic() const { return elastic_; }

 private:
  ElasticResponse elastic_;
};

}  // namespace iksph
