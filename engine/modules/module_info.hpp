// What a module (an effect a scene switches on) declares about itself, in one place: its name
// and help, the fields it needs, its scene keys and the phase its work is timed under. The
// effect registry (engine/modules/registry.hpp) lists these; the scene reader, the key
// reference, `iksph check` and the field set of a Simulation read them from there.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "engine/core/phase_timer.hpp"
#include "engine/particles/field.hpp"
#include "engine/scene/key_spec.hpp"

namespace iksph {

enum class Effect : int {
  gravity,
  viscosity,
  artificial_stress,
  energy,
  damping,
  failure,
  stress_boundary,
  excavation,
  gradient_correction,
  cracks,
  reactions,
  hourglass,
  count
};
inline constexpr int kEffectCount = static_cast<int>(Effect::count);

struct ModuleInfo {
  Effect effect;
  std::string_view name;
  std::string_view help;
  std::span<const Field> fields;  // allocated only when the module is on
  KeySpecs keys;                  // read whether or not it is on (defaults filled in)
  std::optional<Phase> phase;     // its own row of the timing table; none: inside another's
};

}  // namespace iksph
