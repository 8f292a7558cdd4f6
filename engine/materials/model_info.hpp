// The seam of a constitutive model. A model is a class with
//   static constexpr ModelInfo info;          its name, help, keys and state fields
//   explicit Model(const Material&);          constants worked out once per material
//   ElasticResponse elastic() const;          its pressure law and elastic constants
// and, where the model does more than elastic response after the step (a return map to a
// yield surface, the failure mark), a stress update run once per step after the corrector:
//   template <int D> void update(const StressUpdate<D>&, Index i) const;
// It may rewrite the deviatoric stress, the pressure shift (so that pressure is state a
// model can write, not only a function of density) and its own state fields.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "engine/core/tensor.hpp"
#include "engine/materials/elastic_response.hpp"
#include "engine/particles/field.hpp"
#include "engine/scene/key_spec.hpp"

namespace iksph {

struct ModelInfo {
  std::string_view name;
  std::string_view help;
  KeySpecs keys;                  // its [[materials]] keys beyond name, model and density
  std::span<const Field> fields;  // its state, allocated when a material uses the model
  bool needs_energy = false;      // its pressure depends on the internal energy
};

// What a model's stress update sees of the particles, after the step's corrector.
template <int D>
struct StressUpdate {
  static constexpr int ND = component_count(FieldShape::deviatoric, D);
  std::array<Real*, ND> deviatoric_stress{};
  const Real* density = nullptr;
  const Real* energy = nullptr;  // null without the energy equation
  const Index* role = nullptr;
  // The failure mark's fields (the failure module's), null without it.
  Real* failure_mark = nullptr;
  Index* failure_mode = nullptr;
  Index* failure_step = nullptr;
  Index step = 0;  // the step just completed

  Mat3 deviator(Index i) const {
    Real t[ND];
    for (int k = 0; k < ND; ++k)
      t[k] = deviatoric_stress[k][i];
    return deviatoric_matrix<D>(t);
  }
};

}  // namespace iksph
