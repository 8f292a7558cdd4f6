// The `artificial_stress` module. Artificial stress against the tensile instability (Monaghan 2000;
// Gray, Monaghan & Swift 2001; DESIGN.md 1.5): in the principal frame of sigma, R'_aa = -eps
// sigma'_aa / rho^2 where sigma'_aa > 0 (tension), else 0; rotated back. The pair term is (R_i +
// R_j) f_ij^n.
#pragma once

#include <Eigen/Eigenvalues>

#include "engine/core/tensor.hpp"
#include "engine/modules/module_info.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

template <int D>
Mat<D> artificial_stress_tensor(const Mat<D>& sigma, Real rho, Real epsilon) {
  Eigen::SelfAdjointEigenSolver<Mat<D>> eigen;
  eigen.computeDirect(sigma);
  Vec<D> principal = eigen.eigenvalues();
  const Real scale = -epsilon / (rho * rho);
  for (int a = 0; a < D; ++a)
    principal[a] = principal[a] > 0 ? scale * principal[a] : 0;
  const Mat<D>& q = eigen.eigenvectors();
  return q * principal.asDiagonal() * q.transpose();
}

// Per particle, at mid-step, R_i from the mid-step stress; the pair term is in pair_terms.hpp.
struct ArtificialStressHooks {
  static constexpr Effect effect = Effect::artificial_stress;
  template <int D>
  static void stress(const StepView<D>& s, Index i, const Mat<D>& sigma, Real rho) {
    const Mat<D> r = artificial_stress_tensor<D>(sigma, rho, s.artificial_stress_epsilon);
    for (int p = 0; p < D; ++p)
      for (int q = p; q < D; ++q)
        s.artificial_stress[sym_index<D>(p, q)][i] = r(p, q);
  }
};

inline constexpr Field kArtificialStressFields[] = {Field::artificial_stress};

inline constexpr KeySpec kArtificialStressKeys[] = {
    {.table = "physics",
     .name = "artificial_stress",
     .kind = KeyKind::table,
     .fallback = "{}",
     .help = "Monaghan-Gray artificial stress (with the `artificial_stress` effect)"},
    {.table = "physics.artificial_stress",
     .name = "epsilon",
     .kind = KeyKind::number,
     .fallback = "0.3",
     .help = "eps, the fraction of the tensile stress opposed",
     .lower = at_least(0),
     .upper = below(1)},
    {.table = "physics.artificial_stress",
     .name = "exponent",
     .kind = KeyKind::integer,
     .fallback = "4",
     .help = "n in f_ij^n, f_ij = W(r_ij) / W(dx)",
     .lower = at_least(1),
     .upper = at_most(8)},
};

inline constexpr const KeySpec& kArtificialStressEpsilon = kArtificialStressKeys[1];
inline constexpr const KeySpec& kArtificialStressExponent = kArtificialStressKeys[2];

inline constexpr ModuleInfo kArtificialStressModule{
    .effect = Effect::artificial_stress,
    .name = "artificial_stress",
    .help = "Monaghan-Gray artificial stress against the tensile instability (epsilon, n)",
    .fields = kArtificialStressFields,
    .keys = kArtificialStressKeys,
    .phase = std::nullopt,
};

}  // namespace iksph
