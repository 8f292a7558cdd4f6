// A material as a scene names it: its constitutive model (engine/materials/model_registry.hpp)
// and the values of the model's keys. The elastic constants every model has are fields; the
// rest (a strength, an equation of state's coefficients) are the model's parameters, by key.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <string_view>

#include "engine/core/types.hpp"

namespace iksph {

struct Material {
  std::string name = "material";
  std::string model = "linear";  // a name of the model registry
  Real density = 0;              // rho0, kg/m^3
  Real youngs_modulus = 0;       // Pa
  Real poisson_ratio = 0;
  std::map<std::string, Real, std::less<>> parameters;  // the model's other keys

  Real parameter(std::string_view key,
                 Real fallback = std::numeric_limits<Real>::quiet_NaN()) const {
    const auto it = parameters.find(key);
    return it == parameters.end() ? fallback : it->second;
  }
  Material& set(std::string key, Real value) {
    parameters[std::move(key)] = value;
    return *this;
  }
  Real shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
};

}  // namespace iksph
