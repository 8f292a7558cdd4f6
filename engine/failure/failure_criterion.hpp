// The IKSPH failure criterion (the source's eq. 9-10; DESIGN.md 1.6), on the total stress
// sigma (tension positive) with principal values s1 >= s2 >= s3 (in 2D plane strain the two
// in-plane ones and sigma_zz):
//   1. tension first: the particle fails if s1 >= sigma_t;
//   2. else shear, Mohr-Coulomb with compression positive (s'1 = -s3 >= s'3 = -s1): it fails
//      if (s'1 - s'3) / 2 >= c cos(phi) + (s'1 + s'3) / 2 sin(phi).
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "engine/core/tensor.hpp"

namespace iksph {

enum class FailureMode : Index { intact = 0, tension = 1, shear = 2 };

// Principal stresses, largest first.
inline Vec<3> principal_stresses(const Mat3& sigma) {
  Eigen::SelfAdjointEigenSolver<Mat3> eigen;
  eigen.computeDirect(sigma, Eigen::EigenvaluesOnly);
  const Vec<3> ascending = eigen.eigenvalues();
  return {ascending[2], ascending[1], ascending[0]};
}

// Plane strain: sigma has no out-of-plane shear, so the principal values are the in-plane
// pair in closed form and sigma_zz; an order of magnitude cheaper than the 3 x 3 solver.
inline Vec<3> principal_stresses_plane(const Mat3& sigma) {
  const Real mean = Real(0.5) * (sigma(0, 0) + sigma(1, 1));
  const Real half = Real(0.5) * (sigma(0, 0) - sigma(1, 1));
  const Real radius = std::sqrt(half * half + sigma(0, 1) * sigma(0, 1));
  Vec<3> s(mean + radius, mean - radius, sigma(2, 2));
  if (s[2] > s[0]) std::swap(s[2], s[0]);
  if (s[2] > s[1]) std::swap(s[2], s[1]);
  return s;
}

// A material's strength as the criterion uses it, worked out once (not a sine and a cosine
// per particle per step).
struct Strength {
  Real tensile, cohesion_cos_phi, sin_phi;
  // sigma_t and c in Pa (infinite: never), phi in degrees.
  Strength(Real tensile_strength, Real cohesion, Real friction_angle_deg)
      : tensile(tensile_strength),
        cohesion_cos_phi(cohesion * std::cos(friction_angle_deg * std::numbers::pi / 180)),
        sin_phi(std::sin(friction_angle_deg * std::numbers::pi / 180)) {}
};

// Inlined: it runs once per particle per step, and a call passes sigma through memory.
[[gnu::always_inline]] inline FailureMode failure_mode(const Mat3& sigma, const Strength& strength,
                                                       bool plane = false) {
  const Vec<3> s = plane ? principal_stresses_plane(sigma) : principal_stresses(sigma);
  if (s[0] >= strength.tensile) return FailureMode::tension;
  const Real major = -s[2], minor = -s[0];  // compression positive
  const Real radius = (major - minor) / 2;
  const Real centre = (major + minor) / 2;
  if (radius >= strength.cohesion_cos_phi + centre * strength.sin_phi) return FailureMode::shear;
  return FailureMode::intact;
}

}  // namespace iksph
