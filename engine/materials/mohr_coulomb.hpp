// Model `mohr_coulomb`: elastic-perfectly-plastic Mohr-Coulomb with a tension cut-off and
// non-associated flow (dilatancy angle psi), returned in principal stress space. Tension
// positive, sigma_1 >= sigma_2 >= sigma_3 (plane strain: sigma_zz is one of the three):
//   Mohr-Coulomb  f = k sigma_1 - sigma_3 - sigma_c,  k = (1 + sin phi) / (1 - sin phi),
//                                                     sigma_c = 2 c cos phi / (1 - sin phi)
//   potential     g = m sigma_1 - sigma_3,            m = (1 + sin psi) / (1 - sin psi)
//   cut-off       sigma_a <= sigma_t (a = 1, 2, 3), associated (Rankine).
// The return is that of Clausen, Damkilde & Andersen (Computers & Structures 85, 2007) for
// linear criteria in principal space, found by its active set: sigma = sigma_trial
// - D sum_j dlambda_j b_j over the active planes j, with D the isotropic stiffness in principal
// space and b_j their flow vectors, dlambda_j >= 0 and every plane satisfied. The planes are the
// sextant's Mohr-Coulomb plane, the two it meets at its edges (sigma_1 = sigma_2 and sigma_2 =
// sigma_3, which keep the order) and the three cut-offs; the sets are tried one plane, then two
// (an edge, or a plane and a cut-off), then three (the apex, a corner): the plane, line and
// point returns of Clausen et al. Where no set is admissible — a trial beyond the apex, whose
// cone of flows the sextant's three planes do not span (all six Mohr-Coulomb planes meet
// there) — the stress goes to the apex (min(sigma_t, c cot phi) on all three), as de Souza
// Neto, Peric & Owen's (2008, 8.2) apex return does. The principal directions stay (isotropy). The
// accumulated plastic shear strain grows by sqrt(2 e:e), e the deviator of the plastic strain
// increment (drucker_prager's measure: (sqrt(J2_trial) - sqrt(J2)) / G for a deviatoric return).
// With residual values (plastic_keys.hpp, Softening) c and phi fall linearly with that strain:
// a yielding particle's surface is made at its own strain (the same planes, the sets' matrices
// inverted when tried), explicit in the strain; without them nothing of this is done.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "engine/core/error.hpp"
#include "engine/materials/linear_elastic.hpp"
#include "engine/materials/plastic_keys.hpp"
#include "engine/particles/role.hpp"

namespace iksph {

inline constexpr KeySpec kMohrCoulombKeys[] = {
    kElasticKeys[0],
    kElasticKeys[1],
    kPlasticStrengthKeys[0],
    kPlasticStrengthKeys[1],
    kPlasticStrengthKeys[2],
    {.table = "materials",
     .name = "tensile_strength",
     .kind = KeyKind::number,
     .fallback = kOptional,
     .unit = "Pa",
     .help = "tension cut-off sigma_t on every principal stress",
     .lower = at_least(0),
     .default_note = "none (the Mohr-Coulomb surface alone, apex at c cot phi)"},
    kSofteningKeys[0],
    kSofteningKeys[1],
    kSofteningKeys[2],
};

// The return in principal space, apart from the particles: what the element tests check. A
// template of its scalar so that the tests check the float build's return too.
template <class Scalar>
class BasicMohrCoulombReturn {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  static constexpr Scalar kNoCutOff = std::numeric_limits<Scalar>::infinity();

  BasicMohrCoulombReturn(Scalar cohesion, Scalar friction_deg, Scalar dilatancy_deg,
                         Scalar tensile_strength, Scalar bulk, Scalar shear)
      : tensile_strength_(tensile_strength), count_(tensile_strength < kNoCutOff ? 6 : 3) {
    own_ = surface_at(cohesion, friction_deg, dilatancy_deg);
    const Scalar lame = bulk - Scalar(2) / 3 * shear;
    stiffness_ = lame * Mat3::Ones() + 2 * shear * Mat3::Identity();
    compliance_ = stiffness_.inverse();
    prepare_active_sets();
  }

  struct Plane {
    Vec3 normal, flow;
    Scalar limit = 0;
  };
  // The planes at one strength: what softening changes. The cut-off, the stiffness and the
  // sets a return may end on stay the material's.
  struct Surface {
    std::array<Plane, 6> planes{};
    Scalar k = 1, sigma_c = 0, strength_scale = 0, apex = kNoCutOff;
  };
  // The surface of this material at another c, phi and psi (degrees).
  Surface surface_at(Scalar cohesion, Scalar friction_deg, Scalar dilatancy_deg) const {
    Surface f;
    const Scalar sin_phi = std::sin(friction_deg * std::numbers::pi / 180);
    const Scalar sin_psi = std::sin(dilatancy_deg * std::numbers::pi / 180);
    const Scalar cos_phi = std::sqrt(1 - sin_phi * sin_phi);
    f.k = (1 + sin_phi) / (1 - sin_phi);
    const Scalar m = (1 + sin_psi) / (1 - sin_psi);
    f.sigma_c = 2 * cohesion * cos_phi / (1 - sin_phi);
    f.planes[0] = {Vec3(f.k, 0, -1), Vec3(m, 0, -1), f.sigma_c};  // the sextant's plane
    f.planes[1] = {Vec3(0, f.k, -1), Vec3(0, m, -1), f.sigma_c};  // beyond sigma_1 = sigma_2
    f.planes[2] = {Vec3(f.k, -1, 0), Vec3(m, -1, 0), f.sigma_c};  // beyond sigma_2 = sigma_3
    f.apex = sin_phi > 0 ? cohesion * cos_phi / sin_phi : kNoCutOff;
    if (count_ == 6) {
      f.apex = std::min(f.apex, tensile_strength_);
      for (int a = 0; a < 3; ++a)
        f.planes[3 + a] = {Vec3::Unit(a), Vec3::Unit(a), tensile_strength_};
    }
    f.strength_scale = std::max(
        {f.sigma_c, count_ == 6 ? tensile_strength_ : 0, std::numeric_limits<Scalar>::min()});
    return f;
  }
  const Surface& surface() const { return own_; }

  Scalar k() const { return own_.k; }
  // The hydrostatic corner of the admissible region: c cot phi, or sigma_t below it; none
  // (infinite) for phi = 0 without a cut-off.
  Scalar apex() const { return own_.apex; }
  Scalar sigma_c() const { return own_.sigma_c; }
  int plane_count() const { return count_; }
  // n . sigma - limit of plane j: positive outside.
  Scalar violation(int j, const Vec3& sigma, const Surface& f) const {
    return f.planes[j].normal.dot(sigma) - f.planes[j].limit;
  }
  Scalar violation(int j, const Vec3& sigma) const { return violation(j, sigma, own_); }
  // The largest violation over the planes, relative to the stress's and strength's size.
  Scalar worst_violation(const Vec3& sigma, const Surface& f) const {
    Scalar worst = -std::numeric_limits<Scalar>::infinity();
    for (int j = 0; j < count_; ++j)
      worst = std::max(worst, violation(j, sigma, f));
    return worst / scale_of(sigma, f);
  }
  Scalar worst_violation(const Vec3& sigma) const { return worst_violation(sigma, own_); }

  struct Outcome {
    bool plastic = false;
    Vec3 plastic_strain = Vec3::Zero();  // D^-1 (sigma_trial - sigma)
    int active = 0;                      // bit j: plane j active
    bool to_apex = false;                // no admissible set: at the apex
  };

  // Whether sorted principal stresses lie on or inside every plane to round-off: elastic,
  // unchanged (a returned state recomputes to a few ulp of its surface and is not returned
  // again). Sorted, only the sextant's plane and sigma_1's cut-off can be the worst.
  bool inside(const Vec3& sorted, const Surface& f) const {
    const Scalar tolerance = kInsideTolerance * scale_of(sorted, f);
    return violation(0, sorted, f) <= tolerance &&
           (count_ == 3 || violation(3, sorted, f) <= tolerance);
  }
  bool inside(const Vec3& sorted) const { return inside(sorted, own_); }

  // Returns sorted principal stresses (sigma_1 >= sigma_2 >= sigma_3) to the surface in place.
  Outcome apply(Vec3& sigma) const {
    return apply_with(sigma, own_, [&](int k) { return &sets_[k].inverse; });
  }
  // The same to another surface of this material (surface_at): each set's matrix is inverted
  // when the set is tried, as prepare_active_sets inverts it, so that at the material's own
  // strength both give the same bits.
  Outcome apply(Vec3& sigma, const Surface& f) const {
    Mat3 inverse;
    return apply_with(sigma, f, [&](int k) -> const Mat3* {
      return invert_set(sets_[k], f, inverse) ? &inverse : nullptr;
    });
  }

 private:
  template <class InverseOf>
  Outcome apply_with(Vec3& sigma, const Surface& f, InverseOf inverse_of) const {
    const Scalar scale = scale_of(sigma, f);
    if (inside(sigma, f)) return {};
    std::array<Scalar, 6> violations{};
    for (int j = 0; j < count_; ++j)
      violations[j] = violation(j, sigma, f);
    for (int k = 0; k < set_count_; ++k) {
      const Mat3* inverse = inverse_of(k);
      if (Vec3 returned;
          inverse && try_active_set(sets_[k], *inverse, f, sigma, violations, scale, returned)) {
        Outcome o{true, compliance_ * (sigma - returned), sets_[k].mask, false};
        sigma = returned;
        return o;
      }
    }
    if (f.apex < kNoCutOff) {
      const Vec3 returned = Vec3::Constant(f.apex);
      Outcome o{true, compliance_ * (sigma - returned), 0, true};
      sigma = returned;
      return o;
    }
    throw InternalError("mohr_coulomb: no active set returns the principal stresses (" +
                        std::to_string(sigma[0]) + ", " + std::to_string(sigma[1]) + ", " +
                        std::to_string(sigma[2]) + ") Pa to the surface");
  }

  // A set of planes taken as active, with the inverse of its matrix a_i . D b_j (a property of
  // the material, worked out once).
  struct ActiveSet {
    int mask = 0, size = 0;
    std::array<int, 3> plane{};
    Mat3 inverse = Mat3::Zero();
  };
  // Round-off, of the stress's size: in double about 4500 and 45,000 ulp. In float (the
  // release-float build) a return lands some 1e-5 of the trial stress off its planes (the
  // solve's terms are several times the stress), so there 1e-4 and 1e-3: a return refused for
  // round-off would fall through to another set or to the apex.
  static constexpr bool kDouble = sizeof(Scalar) == sizeof(double);
  static constexpr Scalar kInsideTolerance = kDouble ? Scalar(1e-12) : Scalar(1e-4);
  static constexpr Scalar kAcceptTolerance = kDouble ? Scalar(1e-11) : Scalar(1e-3);

  // The sets a return may end on, one plane first, then two, then three; the singular ones
  // (the three Mohr-Coulomb planes at phi = 0) left out. Solved in double whatever the
  // scalar: padded with the identity, a(r, c) of some 1e7 Pa leaves float's rank test (its
  // threshold eps x the largest pivot) calling the padding's 1 zero, and no set invertible.
  // A softened surface keeps the sets of the peak's (invert_set refuses those singular at
  // its strength: the three Mohr-Coulomb planes once phi reaches 0).
  void prepare_active_sets() {
    for (int size = 1; size <= 3; ++size)
      for (int mask = 1; mask < (1 << count_); ++mask) {
        if (std::popcount(static_cast<unsigned>(mask)) != size || !meaningful(mask)) continue;
        ActiveSet set{mask, size};
        for (int j = 0, n = 0; j < count_; ++j)
          if (mask & (1 << j)) set.plane[n++] = j;
        if (!invert_set(set, own_, set.inverse)) continue;
        sets_[set_count_++] = set;
      }
  }

  // The inverse of the set's matrix a_i . D b_j at surface f; false where it is singular.
  bool invert_set(const ActiveSet& set, const Surface& f, Mat3& inverse) const {
    const Eigen::Matrix3d stiffness = stiffness_.template cast<double>();
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
    for (int r = 0; r < set.size; ++r)
      for (int c = 0; c < set.size; ++c)
        a(r, c) = f.planes[set.plane[r]].normal.template cast<double>().dot(
            stiffness * f.planes[set.plane[c]].flow.template cast<double>());
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
    if (!lu.isInvertible()) return false;
    inverse = lu.inverse().template cast<Scalar>();
    return true;
  }

  Scalar scale_of(const Vec3& sigma, const Surface& f) const {
    return std::max(sigma.cwiseAbs().maxCoeff(), f.strength_scale);
  }

  // The planes of `set` all active: sigma = trial - D sum dlambda_j b_j with n_i . sigma =
  // limit_i. Accepted when every dlambda_j >= 0 and no plane is violated.
  bool try_active_set(const ActiveSet& set, const Mat3& inverse, const Surface& f,
                      const Vec3& trial, const std::array<Scalar, 6>& violations, Scalar scale,
                      Vec3& returned) const {
    Vec3 rhs = Vec3::Zero();
    for (int r = 0; r < set.size; ++r)
      rhs[r] = violations[set.plane[r]];
    const Vec3 dlambda = inverse * rhs;
    Vec3 flow = Vec3::Zero();
    for (int r = 0; r < set.size; ++r) {
      if (dlambda[r] < 0) return false;
      flow += dlambda[r] * f.planes[set.plane[r]].flow;
    }
    returned = trial - stiffness_ * flow;
    for (int j = 0; j < count_; ++j)
      if (!(set.mask & (1 << j)) && violation(j, returned, f) > kAcceptTolerance * scale)
        return false;
    // Still sorted: the planes beyond the edges stand for the sextant's order only together
    // with the plane they meet, and a set of them alone can land in another sextant.
    const Scalar order_tolerance = kAcceptTolerance * scale;
    return returned[0] >= returned[1] - order_tolerance &&
           returned[1] >= returned[2] - order_tolerance;
  }

  // The sets a sorted return can end on: an edge plane (1, 2) only with the sextant's plane
  // (0); the cut-off of sigma_2 only with that of sigma_1, of sigma_3 only with both.
  static bool meaningful(int set) {
    const auto has = [&](int j) { return (set & (1 << j)) != 0; };
    if ((has(1) || has(2)) && !has(0)) return false;
    if (has(4) && !has(3)) return false;
    if (has(5) && !has(4)) return false;
    return true;
  }

  Scalar tensile_strength_ = kNoCutOff;
  int count_ = 3;
  Surface own_;
  std::array<ActiveSet, 41> sets_{};  // at most C(6,1) + C(6,2) + C(6,3) sets
  int set_count_ = 0;
  Mat3 stiffness_, compliance_;
};

using MohrCoulombReturn = BasicMohrCoulombReturn<Real>;

class MohrCoulomb {
 public:
  using Vec3 = MohrCoulombReturn::Vec3;
  static constexpr ModelInfo info{
      .name = "mohr_coulomb",
      .help =
          "elasto-plastic Mohr-Coulomb with a tension cut-off and dilatancy psi, returned in "
          "principal space (apex and edges included); perfectly plastic, or softening c and phi "
          "with the plastic shear strain to residual values; writes `plastic_shear_strain`",
      .keys = kMohrCoulombKeys,
      .fields = {},
      .state = kPlasticShearStrain,
      .writes_pressure = true,
      .phase = Phase::plasticity,
  };

  explicit MohrCoulomb(const Material& m)
      : elastic_(logarithmic(linear_elastic_response(m))),
        return_(surface_of(m, elastic_)),
        softening_(Softening::of(m)),
        residual_(softening_ ? return_at(m, softening_->residual()) : return_) {}
  ElasticResponse elastic() const { return elastic_; }
  const MohrCoulombReturn& surface() const { return return_; }
  const std::optional<Softening>& softening() const { return softening_; }

  template <int D>
  void update(const StressUpdate<D>& s, Index i) const {
    if (!returns_role(s.role[i])) return;
    const Real p = s.pressure(i, elastic_);
    const Mat3 sigma = s.deviator(i) - p * Mat3::Identity();
    Mat3 frame;  // columns: the principal directions (in 2D found only for a particle that yields)
    Vec3 principal_trial;
    if constexpr (D == 2)
      principal_trial = principal_values<D>(sigma);
    else
      principal_trial = principal_stresses<D>(sigma, frame);
    // Sorted, largest (most tensile) first, by three swaps; order[k] is the direction of sorted
    // value k. Most particles are inside: that test first.
    std::array<int, 3> order{0, 1, 2};
    const auto sort_pair = [&](int a, int b) {
      if (principal_trial[order[a]] < principal_trial[order[b]]) std::swap(order[a], order[b]);
    };
    sort_pair(0, 1), sort_pair(1, 2), sort_pair(0, 1);
    Vec3 sorted(principal_trial[order[0]], principal_trial[order[1]], principal_trial[order[2]]);
    const std::optional<MohrCoulombReturn::Outcome> returned_to =
        softening_ ? softened_return(sorted, s.model_state[0][i]) : plain_return(sorted);
    if (!returned_to) return;
    const MohrCoulombReturn::Outcome& o = *returned_to;
    if constexpr (D == 2) frame = in_plane_frame(sigma);
    Vec3 principal;
    for (int k = 0; k < 3; ++k)
      principal[order[k]] = sorted[k];
    const Mat3 returned = frame * principal.asDiagonal() * frame.transpose();
    const Real mean = returned.trace() / 3;
    Real tau[StressUpdate<D>::ND];
    store_deviatoric<D>(returned - mean * Mat3::Identity(), tau);
    for (int k = 0; k < StressUpdate<D>::ND; ++k)
      s.deviatoric_stress[k][i] = tau[k];
    s.pressure_shift[i] += -mean - p;
    const Vec3 e = o.plastic_strain - Vec3::Constant(o.plastic_strain.sum() / 3);
    s.model_state[0][i] += std::sqrt(2 * e.squaredNorm());
  }

  // Principal stresses and directions: in plane strain the in-plane pair in closed form (the
  // accuracy the surface test asks for) and sigma_zz; in 3D by Eigen's iterative solver.
  // principal_values gives the same values, in the same order, without the directions.
  template <int D>
  static Vec3 principal_values(const Mat3& sigma) {
    if constexpr (D == 2) {
      const Real centre = Real(0.5) * (sigma(0, 0) + sigma(1, 1));
      const Real half_difference = Real(0.5) * (sigma(0, 0) - sigma(1, 1));
      // Not std::hypot: its care for overflow costs more than the rest of the check, and
      // stresses are far from overflowing a square.
      const Real radius = std::sqrt(half_difference * half_difference + sigma(0, 1) * sigma(0, 1));
      return Vec3(centre + radius, centre - radius, sigma(2, 2));
    } else {
      Mat3 frame;
      return principal_stresses<D>(sigma, frame);
    }
  }
  template <int D>
  static Vec3 principal_stresses(const Mat3& sigma, Mat3& frame) {
    if constexpr (D == 2) {
      frame = in_plane_frame(sigma);
      return principal_values<D>(sigma);
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat3> eigen(sigma);
      frame = eigen.eigenvectors();
      return eigen.eigenvalues();
    }
  }

  // Plane strain: the major in-plane direction at angle theta, cos 2 theta = (sxx - syy) / 2
  // over the radius, then the minor one and z, as principal_values orders the values.
  static Mat3 in_plane_frame(const Mat3& sigma) {
    const Real theta = Real(0.5) * std::atan2(sigma(0, 1), Real(0.5) * (sigma(0, 0) - sigma(1, 1)));
    const Real c = std::cos(theta), s = std::sin(theta);
    Mat3 frame;
    frame << c, -s, 0, s, c, 0, 0, 0, 1;
    return frame;
  }

 private:
  // Sorted principal stresses returned in place; none when they were inside.
  std::optional<MohrCoulombReturn::Outcome> plain_return(Vec3& sorted) const {
    if (return_.inside(sorted)) return std::nullopt;
    return return_.apply(sorted);
  }
  // The same at the strength of plastic shear strain kappa: the peak's and the residual's
  // returns are the material's, worked out once; between them the surface is made for the
  // particle and its sets inverted as they are tried.
  std::optional<MohrCoulombReturn::Outcome> softened_return(Vec3& sorted, Real kappa) const {
    if (kappa <= 0) return plain_return(sorted);
    if (kappa >= softening_->strain()) {
      if (residual_.inside(sorted)) return std::nullopt;
      return residual_.apply(sorted);
    }
    const PlasticStrength now = softening_->at(kappa);
    const MohrCoulombReturn::Surface surface =
        return_.surface_at(now.cohesion, now.friction, now.dilatancy);
    if (return_.inside(sorted, surface)) return std::nullopt;
    return return_.apply(sorted, surface);
  }

  static MohrCoulombReturn surface_of(const Material& m, const ElasticResponse& e) {
    const FrictionAngles angles = friction_angles(m);
    return MohrCoulombReturn(m.parameter("cohesion"), angles.friction, angles.dilatancy,
                             m.parameter("tensile_strength", MohrCoulombReturn::kNoCutOff), e.bulk,
                             e.shear);
  }
  MohrCoulombReturn return_at(const Material& m, const PlasticStrength& strength) const {
    return MohrCoulombReturn(strength.cohesion, strength.friction, strength.dilatancy,
                             m.parameter("tensile_strength", MohrCoulombReturn::kNoCutOff),
                             elastic_.bulk, elastic_.shear);
  }

  ElasticResponse elastic_;
  MohrCoulombReturn return_;
  std::optional<Softening> softening_;
  MohrCoulombReturn residual_;  // the return at the residual strength (the peak's without)
};

}  // namespace iksph
