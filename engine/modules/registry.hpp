// The modules a scene can switch on, by name, from one registry: each module's declaration
// (its fields, keys and phase) lives beside its code; this table only lists them. A module
// that is off adds no field, no pass and no term to the pair loop.
#pragma once

#include <array>
#include <bitset>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "engine/boundaries/reactions.hpp"
#include "engine/boundaries/stress_boundary.hpp"
#include "engine/core/error.hpp"
#include "engine/cracks/cracks.hpp"
#include "engine/excavation/excavation.hpp"
#include "engine/failure/failure.hpp"
#include "engine/physics/artificial_stress/artificial_stress.hpp"
#include "engine/physics/damping/damping.hpp"
#include "engine/physics/energy/energy.hpp"
#include "engine/physics/gradient_correction/gradient_correction.hpp"
#include "engine/physics/gravity/gravity.hpp"
#include "engine/physics/hourglass/hourglass.hpp"
#include "engine/physics/viscosity/viscosity.hpp"

namespace iksph {

inline constexpr std::array<ModuleInfo, kEffectCount> kModules{
    kGravityModule,        kViscosityModule,  kArtificialStressModule,
    kEnergyModule,         kDampingModule,    kFailureModule,
    kStressBoundaryModule, kExcavationModule, kGradientCorrectionModule,
    kCracksModule,         kReactionsModule,  kHourglassModule,
};

consteval bool registry_matches_enum() {
  for (int k = 0; k < kEffectCount; ++k)
    if (static_cast<int>(kModules[k].effect) != k) return false;
  return true;
}
static_assert(registry_matches_enum(), "kModules must list the modules in enum order");

inline const ModuleInfo& module_of(Effect e) {
  return kModules[static_cast<int>(e)];
}

inline std::string_view name_of(Effect e) {
  return module_of(e).name;
}

inline std::string valid_effect_names() {
  std::string names;
  for (const auto& m : kModules)
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  return names;
}

// Throws InputError naming the valid effects.
inline Effect effect_from_name(std::string_view name) {
  for (const auto& m : kModules)
    if (m.name == name) return m.effect;
  throw InputError("unknown effect '" + std::string(name) + "'; valid: " + valid_effect_names());
}

class EffectSet {
 public:
  EffectSet() = default;
  EffectSet(std::initializer_list<Effect> effects) {
    for (Effect e : effects)
      on(e);
  }
  EffectSet& on(Effect e) {
    bits_.set(static_cast<int>(e));
    return *this;
  }
  EffectSet& off(Effect e) {
    bits_.reset(static_cast<int>(e));
    return *this;
  }
  bool has(Effect e) const { return bits_.test(static_cast<int>(e)); }
  std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    for (const auto& m : kModules)
      if (has(m.effect)) out.push_back(m.name);
    return out;
  }

 private:
  std::bitset<kEffectCount> bits_;
};

}  // namespace iksph
