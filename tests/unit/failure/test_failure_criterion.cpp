// The failure criterion on hand-made stress states, each checked against the formula.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/failure/failure_criterion.hpp"

using namespace iksph;

namespace {

// sigma_t = 5 kPa, c = 10 kPa, phi = 30 degrees.
Strength soil() {
  return Strength(5e3, 10e3, 30);
}

Mat3 diagonal(Real xx, Real yy, Real zz) {
  return Vec<3>(xx, yy, zz).asDiagonal();
}

}  // namespace

TEST_CASE("principal stresses come largest first", "[failure]") {
  Mat3 s = diagonal(-3, 5, 1);
  s(0, 1) = s(1, 0) = 0;
  const Vec<3> p = principal_stresses(s);
  CHECK(p[0] == Approx(5));
  CHECK(p[1] == Approx(1));
  CHECK(p[2] == Approx(-3));
  // A pure in-plane shear tau rotates to +tau and -tau.
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = shear(1, 0) = 7;
  const Vec<3> q = principal_stresses(shear);
  CHECK(q[0] == Approx(7));
  CHECK(q[2] == Approx(-7));
}

TEST_CASE("the plane-strain closed form equals the general solver", "[failure]") {
  for (const Mat3& s : {Mat3(Vec<3>(-3, 5, 1).asDiagonal()), Mat3(Vec<3>(2, -7, 9).asDiagonal())}) {
    for (Real shear : {0.0, 1.5, -4.0}) {
      Mat3 t = s;
      t(0, 1) = t(1, 0) = shear;
      const Vec<3> general = principal_stresses(t), plane = principal_stresses_plane(t);
      for (int k = 0; k < 3; ++k)
        CHECK(plane[k] == Approx(general[k]).margin(1e-12));
    }
  }
}

TEST_CASE("tension cut-off comes first", "[failure]") {
  const Strength m = soil();
  CHECK(failure_mode(diagonal(5e3, -1e3, 0), m) == FailureMode::tension);  // s1 = sigma_t
  CHECK(failure_mode(diagonal(4.9e3, 0, 0), m) != FailureMode::tension);
  // Tension above the cut-off and a shear that would also fail: tension is reported.
  CHECK(failure_mode(diagonal(6e3, -200e3, -50e3), m) == FailureMode::tension);
}

TEST_CASE("Mohr-Coulomb shear on both sides of the envelope", "[failure]") {
  const Strength m = soil();
  const Real c = 10e3, phi = M_PI / 6;
  // Compression s'3 = 50 kPa (sigma_xx = -50 kPa); the envelope's radius at the failure point:
  // (s'1 - s'3)/2 = c cos phi + (s'1 + s'3)/2 sin phi  =>  s'1 = (2 c cos phi + s'3 (1 + sin phi))
  // / (1 - sin phi)
  const Real minor = 50e3;
  const Real major = (2 * c * std::cos(phi) + minor * (1 + std::sin(phi))) / (1 - std::sin(phi));
  // sigma_zz between the two so that it is the intermediate principal stress.
  const Real zz = -(major + minor) / 2;
  CHECK(failure_mode(diagonal(-minor, -major * 1.001, zz), m) == FailureMode::shear);
  CHECK(failure_mode(diagonal(-minor, -major * 0.999, zz), m) == FailureMode::intact);
  // Frictionless (phi = 0): Tresca with the cohesion as the limit of (s1 - s3) / 2.
  const Strength tresca(5e3, c, 0);
  CHECK(failure_mode(diagonal(-100e3, -100e3 - 2.001 * c, -100e3), tresca) == FailureMode::shear);
  CHECK(failure_mode(diagonal(-100e3, -100e3 - 1.999 * c, -100e3), tresca) == FailureMode::intact);
  // The out-of-plane stress counts: in-plane safe, but sigma_zz far below makes s3 decisive.
  CHECK(failure_mode(diagonal(-minor, -minor, -major * 1.01), m) == FailureMode::shear);
}

TEST_CASE("a material without strength never fails", "[failure]") {
  constexpr Real never = std::numeric_limits<Real>::infinity();
  const Strength m(never, never, 30);
  CHECK(failure_mode(diagonal(1e9, -1e9, 0), m) == FailureMode::intact);
}
