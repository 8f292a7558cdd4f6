// The `energy` module: the specific internal energy equation (DESIGN.md 1.3),
//   de_i/dt = -1/2 sum_j m_j (S_i + S_j - Pi_ij I) : (v_ij (x) G_ij),
// a pair term of the rates; implied by any material whose model needs it (mie_gruneisen).
#pragma once

#include "engine/modules/module_info.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

inline constexpr Field kEnergyFields[] = {Field::energy, Field::energy_rate};

inline constexpr ModuleInfo kEnergyModule{
    .effect = Effect::energy,
    .name = "energy",
    .help = "specific internal energy equation (implied by a mie_gruneisen material)",
    .fields = kEnergyFields,
    .keys = {},
    .phase = std::nullopt,
};

// The energy's pair term is in pair_terms.hpp; per particle it has its mid-step value for the
// pressure and its own corrector.
struct EnergyHooks {
  static constexpr Effect effect = Effect::energy;
  template <int D>
  static void mid_step(const StepView<D>& s, Index i, Real half, Real& energy) {
    energy = s.energy[i] + half * s.denergy[i];
  }
  template <int D>
  static void correct(const StepView<D>& s, Index i, Real dt, Real& written) {
    s.energy[i] += dt * s.denergy[i];
    written += s.energy[i] - s.energy[i];
  }
};

}  // namespace iksph
