// Model `mark`: the source's failure mark (its eq. 9-12; DESIGN.md 1.6) on linear
// elasticity. After each step an intact soil or wall particle whose stress reaches the
// strength fails for good: tension cut-off first, then Mohr-Coulomb (failure_criterion.hpp);
// eta = 0 switches its kernel gradient off, and the mode and the step are recorded. Needs the
// effect `failure`, which holds the mark and says how it enters the sums.
#pragma once

#include "engine/failure/failure_criterion.hpp"
#include "engine/materials/linear_elastic.hpp"
#include "engine/particles/role.hpp"

namespace iksph {

inline constexpr KeySpec kFailureMarkKeys[] = {
    kElasticKeys[0],
    kElasticKeys[1],
    {.table = "materials",
     .name = "cohesion",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .unit = "Pa",
     .help = "Mohr-Coulomb c",
     .lower = at_least(0),
     .default_note = "none (never fails in shear)"},
    {.table = "materials",
     .name = "friction_angle",
     .kind = KeyKind::number,
     .fallback = "0.0",
     .unit = "degree",
     .help = "Mohr-Coulomb phi",
     .lower = at_least(0),
     .upper = below(90)},
    {.table = "materials",
     .name = "tensile_strength",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .unit = "Pa",
     .help = "tension cut-off sigma_t",
     .lower = at_least(0),
     .default_note = "none (never fails in tension)"},
};

class FailureMark {
 public:
  static constexpr ModelInfo info{
      .name = "mark",
      .help =
          "linear elastic with the source's failure mark: tension cut-off, then "
          "Mohr-Coulomb; needs the effect `failure`",
      .keys = kFailureMarkKeys,
      .fields = {},
      .needs_effect = Effect::failure,
      .phase = Phase::failure,
  };
  explicit FailureMark(const Material& m)
      : elastic_(linear_elastic_response(m)), strength_(strength_of(m)) {}
  ElasticResponse elastic() const { return elastic_; }
  const Strength& strength() const { return strength_; }

  static Strength strength_of(const Material& m) {
    constexpr Real never = std::numeric_limits<Real>::infinity();
    return Strength(m.parameter("tensile_strength", never), m.parameter("cohesion", never),
                    m.parameter("friction_angle", 0));
  }

  template <int D>
  void update(const StressUpdate<D>& s, Index i) const {
    if (s.failure_mark[i] == 0) return;
    if (s.role[i] != role_of(Role::solid) && s.role[i] != role_of(Role::wall)) return;
    Mat3 sigma = s.deviator(i);
    sigma.diagonal().array() -= s.pressure(i, elastic_);
    const FailureMode mode = failure_mode(sigma, strength_, D == 2);
    if (mode == FailureMode::intact) return;
    s.failure_mark[i] = 0;
    s.failure_mode[i] = static_cast<Index>(mode);
    s.failure_step[i] = s.step;
  }

 private:
  ElasticResponse elastic_;
  Strength strength_;
};

}  // namespace iksph
