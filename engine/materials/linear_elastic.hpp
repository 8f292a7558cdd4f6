// Model `linear`: linear elasticity, p = K (rho / rho0 - 1) with K = E / (3 (1 - 2 nu)), and
// the Jaumann rate of the deviator with G = E / (2 (1 + nu)) (DESIGN.md 1.3-1.4). No failure.
#pragma once

#include "engine/materials/material.hpp"
#include "engine/materials/model_info.hpp"

namespace iksph {

inline constexpr KeySpec kElasticKeys[] = {
    {.table = "materials",
     .name = "youngs_modulus",
     .kind = KeyKind::number,
     .unit = "Pa",
     .help = "E",
     .lower = above(0)},
    {.table = "materials",
     .name = "poisson_ratio",
     .kind = KeyKind::number,
     .help = "nu",
     .lower = above(-1),
     .upper = below(0.5)},
};

inline ElasticResponse linear_elastic_response(const Material& m) {
  return ElasticResponse::linear(m.density, m.youngs_modulus / (3 * (1 - 2 * m.poisson_ratio)),
                                 m.shear_modulus());
}

class LinearElastic {
 public:
  static constexpr ModelInfo info{
      .name = "linear",
      .help = "linear elastic: p = K (rho/rho0 - 1), K = E / (3 (1 - 2 nu)); never fails",
      .keys = kElasticKeys,
      .fields = {},
  };
  explicit LinearElastic(const Material& m) : elastic_(linear_elastic_response(m)) {}
  ElasticResponse elastic() const { return elastic_; }

 private:
  ElasticResponse elastic_;
};

}  // namespace iksph
