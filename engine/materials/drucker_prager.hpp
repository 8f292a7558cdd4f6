// Model `drucker_prager`: elastic-perfectly-plastic Drucker-Prager in the plane-strain fit of
// Bui, Fukagawa, Sako & Ohno 2008 (IJNAMG 32:1537), tension positive, I1 = tr(sigma):
//   f = alpha I1 + sqrt(J2) - k_c,  alpha = tan(phi) / sqrt(9 + 12 tan^2 phi),
//                                   k_c = 3 c / sqrt(9 + 12 tan^2 phi).
// After each step's elastic update (the Jaumann rate with G; the pressure by the linear law
// plus the pressure shift this model writes) the stress returns to the surface as Bui et al.
// return it:
//   1. tension cracking: beyond the cone's apex (k_c - alpha I1 < 0) the mean stress moves
//      to the apex, I1 = k_c / alpha;
//   2. stress scaling: where sqrt(J2) > k_c - alpha I1 the deviator is scaled by
//      r = (k_c - alpha I1) / sqrt(J2).
// With psi = 0 the flow is deviatoric at fixed mean stress: the scaling is then the return map
// of the potential g = sqrt(J2), not an approximation of it. With psi > 0 the potential is
// g = alpha_psi I1 + sqrt(J2) (alpha_psi: alpha's fit at psi) and the return is the closed
// form along D dg/dsigma: dlambda = f / (G + 9 K alpha alpha_psi), sqrt(J2) -= G dlambda,
// I1 -= 9 K alpha_psi dlambda, to the apex where it would pass the cone's axis. A plane-strain
// limit state has s_zz = 0, where (s1 - s3)/2 = k_c - 3 alpha (s1 + s3)/2: for phi = 30
// degrees 0.832 c - 0.480 (s1 + s3)/2, against Mohr-Coulomb's 0.866 c - 0.5 (s1 + s3)/2.
// The accumulated plastic shear strain gamma_p grows by (sqrt(J2_trial) - sqrt(J2)) / G.
// With residual values (plastic_keys.hpp, Softening) the constants are those of c and phi at
// the particle's gamma_p, explicit in it.
#pragma once

#include <cmath>
#include <numbers>
#include <optional>

#include "engine/materials/linear_elastic.hpp"
#include "engine/materials/plastic_keys.hpp"
#include "engine/particles/role.hpp"

namespace iksph {

inline constexpr KeySpec kDruckerPragerKeys[] = {
    kElasticKeys[0],         kElasticKeys[1],   kPlasticStrengthKeys[0], kPlasticStrengthKeys[1],
    kPlasticStrengthKeys[2], kSofteningKeys[0], kSofteningKeys[1],       kSofteningKeys[2],
};

class DruckerPrager {
 public:
  static constexpr ModelInfo info{
      .name = "drucker_prager",
      .help =
          "elasto-plastic Drucker-Prager (Bui et al. 2008's plane-strain fit), tension "
          "cracking at the apex, the stress-scaling return, dilatancy psi; perfectly plastic or "
          "softening c and phi to residual values; writes `plastic_shear_strain`",
      .keys = kDruckerPragerKeys,
      .fields = {},
      .state = kPlasticShearStrain,
      .writes_pressure = true,
      .phase = Phase::plasticity,
  };

  // The cone of one strength.
  struct Cone {
    Real alpha = 0, k_c = 0, alpha_psi = 0;
    // The apex as a pressure, I1 = k_c / alpha (tension).
    Real apex_pressure() const { return -k_c / (3 * alpha); }
  };

  explicit DruckerPrager(const Material& m)
      : elastic_(logarithmic(linear_elastic_response(m))), softening_(Softening::of(m)) {
    const FrictionAngles angles = friction_angles(m);
    cone_ = cone_of({m.parameter("cohesion"), angles.friction, angles.dilatancy});
    residual_cone_ = softening_ ? cone_of(softening_->residual()) : cone_;
  }
  ElasticResponse elastic() const { return elastic_; }
  Real alpha() const { return cone_.alpha; }
  Real k_c() const { return cone_.k_c; }
  Real alpha_psi() const { return cone_.alpha_psi; }
  Real apex_pressure() const { return cone_.apex_pressure(); }
  const std::optional<Softening>& softening() const { return softening_; }
  // The cone at a strength: Bui et al.'s fit.
  static Cone cone_of(const PlasticStrength& strength) {
    const Real t = std::tan(strength.friction * std::numbers::pi / 180);
    return {fitted_alpha(strength.friction), 3 * strength.cohesion / std::sqrt(9 + 12 * t * t),
            fitted_alpha(strength.dilatancy)};
  }

  template <int D>
  void update(const StressUpdate<D>& s, Index i) const {
    if (!returns_role(s.role[i])) return;
    const Cone cone = cone_at(softening_ ? s.model_state[0][i] : 0);
    Real p = s.pressure(i, elastic_);
    Real capacity = cone.k_c + cone.alpha * 3 * p;  // k_c - alpha I1, I1 = -3 p
    if (capacity < 0) {                             // beyond the apex: the mean stress to the apex
      s.pressure_shift[i] += cone.apex_pressure() - p;
      p = cone.apex_pressure();
      capacity = 0;
    }
    Real tau[StressUpdate<D>::ND];
    Real j2 = 0;
    for (int k = 0; k < StressUpdate<D>::ND; ++k) {
      tau[k] = s.deviatoric_stress[k][i];
      // Diagonal terms count once, shear terms twice in s:s (layouts of tensor.hpp).
      const bool diagonal = D == 2 ? (k == 0 || k == 1 || k == 3) : k < 3;
      j2 += (diagonal ? Real(0.5) : Real(1)) * tau[k] * tau[k];
    }
    const Real radius = std::sqrt(j2);
    // A returned state recomputes to within a few ulp of the surface; it must not be scaled
    // again by 1 - 1e-16 (the return is idempotent). 1e-12 in double, 1e-4 in float, as
    // mohr_coulomb's.
    constexpr Real kRoundOff = sizeof(Real) == sizeof(double) ? Real(1e-12) : Real(1e-4);
    if (radius <= capacity + kRoundOff * radius) return;
    // Beyond the apex the mean stress went to it above: no dilatant return from there.
    if (cone.alpha_psi > 0 && capacity > 0) capacity = dilate(s, i, cone, p, radius, capacity);
    const Real scale = capacity / radius;
    for (int k = 0; k < StressUpdate<D>::ND; ++k)
      s.deviatoric_stress[k][i] = scale * tau[k];
    s.model_state[0][i] += (radius - capacity) / elastic_.shear;
  }

 private:
  // The cone at plastic shear strain kappa: the peak's and the residual's worked out once.
  Cone cone_at(Real kappa) const {
    if (kappa <= 0) return cone_;
    if (kappa >= softening_->strain()) return residual_cone_;
    return cone_of(softening_->at(kappa));
  }

  // The dilatant return of sqrt(J2) = radius to the cone: the mean stress moves by
  // 3 K alpha_psi dlambda (compression), the returned sqrt(J2), or 0 at the apex, is returned.
  template <int D>
  Real dilate(const StressUpdate<D>& s, Index i, const Cone& cone, Real p, Real radius,
              Real capacity) const {
    const Real dlambda =
        (radius - capacity) / (elastic_.shear + 9 * elastic_.bulk * cone.alpha * cone.alpha_psi);
    Real returned = radius - elastic_.shear * dlambda;
    Real p_new = p + 3 * elastic_.bulk * cone.alpha_psi * dlambda;
    if (returned < 0) {  // past the axis: to the apex
      returned = 0;
      p_new = cone.apex_pressure();
    }
    s.pressure_shift[i] += p_new - p;
    return returned;
  }

  // Bui et al.'s plane-strain fit of an angle: tan / sqrt(9 + 12 tan^2).
  static Real fitted_alpha(Real degrees) {
    const Real t = std::tan(degrees * std::numbers::pi / 180);
    return t / std::sqrt(9 + 12 * t * t);
  }

  ElasticResponse elastic_;
  std::optional<Softening> softening_;
  Cone cone_, residual_cone_;  // at the peak and the residual strength (the peak's without)
};

}  // namespace iksph
