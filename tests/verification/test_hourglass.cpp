// The `hourglass` module (engine/physics/hourglass): what it must not do — push any affine
// motion, move the body as a whole — and what it is for: the odd-even mode of the pit's soil
// column (issue #17), which grows without it and is held to a thousandth of a spacing with it.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>

#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"
#include "tests/support/bodies.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.01;
constexpr int kSide = 12;

// A free square with only the hourglass module: at rest, undeformed, its rates are zero.
Simulation<2> free_square(Material material = test::soft_solid()) {
  PhysicsParameters<2> p;
  p.dx = kDx;
  p.modules.set(kHourglassStiffness, 1.0);
  return Simulation<2>(test::square(kSide, kDx), {material}, {Effect::hourglass}, p);
}

// Moves every particle to `to(x0)` at rest and takes one step: with v = 0 the step's rates are
// evaluated at those positions, and the density (hence the stress) is the reference one, so
// the acceleration is the hourglass force alone.
template <class Map>
void rates_at(Simulation<2>& sim, Map to) {
  auto& s = sim.particles();
  for (Index i = 0; i < s.size(); ++i) {
    const Vec<2> x0(s.real(Field::initial_position, 0)[i], s.real(Field::initial_position, 1)[i]);
    const Vec<2> x = to(x0, i);
    s.real(Field::position, 0)[i] = x[0];
    s.real(Field::position, 1)[i] = x[1];
  }
  sim.step();
}

Vec<2> acceleration(const Simulation<2>& sim, Index i) {
  const auto& s = sim.particles();
  return {s.real(Field::acceleration, 0)[i], s.real(Field::acceleration, 1)[i]};
}

// alpha E / (rho dx): the acceleration an odd-even displacement of one spacing would get.
Real force_scale() {
  const Material m = test::soft_solid();
  return m.youngs_modulus / (m.density * kDx);
}

}  // namespace

TEST_CASE("hourglass: no force for any affine motion, edges and corners included",
          "[verification][hourglass]") {
  Simulation<2> sim = free_square();
  // Stretch, shear and a rotation of 0.4 rad about a point off the body.
  const Real c = std::cos(0.4), s = std::sin(0.4);
  Mat<2> map;
  map << 1.03, 0.02, -0.01, 0.96;
  map = (Mat<2>() << c, -s, s, c).finished() * map;
  rates_at(sim, [&](const Vec<2>& x0, Index) { return Vec<2>(map * x0 + Vec<2>(0.3, -0.2)); });
  Real largest = 0;
  for (Index i = 0; i < sim.particles().size(); ++i)
    largest = std::max(largest, acceleration(sim, i).norm());
  INFO("largest |a| / (E / rho dx) " << largest / force_scale());
  // Round-off of sums of ~20 terms of size E / (rho dx) each.
  CHECK(largest < 1e-12 * force_scale());
}

TEST_CASE("hourglass: stress layers slide on held fixed layers without a spring",
          "[verification][hourglass]") {
  // The upper half stress-boundary particles, the lower half held fixed: a surround's layers.
  // The stress layers slide along x by a tenth of a spacing, a jump at the face that a spring
  // across it would resist ever more stiffly as dx falls (issue #17: the plate with a hole
  // read 39-69 % low at alpha 1 so). Each half moves rigidly, so no spring may act.
  Simulation<2> sim = free_square();
  auto& s = sim.particles();
  const auto upper = [&](Index i) {
    return s.real(Field::initial_position, 1)[i] > kSide * kDx / 2;
  };
  for (Index i = 0; i < s.size(); ++i)
    s.integer(Field::role)[i] = static_cast<Index>(upper(i) ? Role::stress_boundary : Role::fixed);
  rates_at(sim, [&](const Vec<2>& x0, Index i) {
    return Vec<2>(x0 + Vec<2>(upper(i) ? 0.1 * kDx : 0.0, 0.0));
  });
  Real largest = 0;
  for (Index i = 0; i < s.size(); ++i)
    if (upper(i)) largest = std::max(largest, acceleration(sim, i).norm());
  INFO("largest |a| / (E / rho dx) on the stress layers " << largest / force_scale());
  // Round-off, as for an affine motion; a spring across the face gives some 1e-2.
  CHECK(largest < 1e-12 * force_scale());
}

TEST_CASE("hourglass in 3D: no force for an affine motion, a push back for the mode",
          "[verification][hourglass]") {
  constexpr int side = 7;
  ParticleStore<3> store;
  fill_box(store, Box<3>{Vec<3>::Zero(), Vec<3>::Constant(side * kDx)}, kDx,
           FillSpec<3>{0, Role::solid, 1000});
  PhysicsParameters<3> p;
  p.dx = kDx;
  Simulation<3> sim(std::move(store), {test::soft_solid()}, {Effect::hourglass}, p);
  auto& s = sim.particles();
  const Mat<3> map = Eigen::AngleAxisd(0.5, Vec<3>(1, 2, 3).normalized()).toRotationMatrix() *
                     (Mat<3>() << 1.02, 0.01, 0, 0, 0.98, 0.02, 0.01, 0, 1.01).finished();
  auto move_to = [&](auto to) {
    for (Index i = 0; i < s.size(); ++i) {
      Vec<3> x0;
      for (int d = 0; d < 3; ++d)
        x0[d] = s.real(Field::initial_position, d)[i];
      const Vec<3> x = to(x0);
      for (int d = 0; d < 3; ++d)
        s.real(Field::position, d)[i] = x[d];
    }
    sim.step();
  };
  auto a = [&](Index i) {
    return Vec<3>(s.real(Field::acceleration, 0)[i], s.real(Field::acceleration, 1)[i],
                  s.real(Field::acceleration, 2)[i]);
  };
  move_to([&](const Vec<3>& x0) { return Vec<3>(map * x0 + Vec<3>(0.1, 0.2, -0.1)); });
  Real largest = 0;
  for (Index i = 0; i < s.size(); ++i)
    largest = std::max(largest, a(i).norm());
  INFO("affine: largest |a| / (E / rho dx) " << largest / force_scale());
  CHECK(largest < 1e-12 * force_scale());
  // The odd-even mode, from this deformed start: every particle pushed back.
  auto parity = [&](const Vec<3>& x0) {
    const long k = std::lround(x0[0] / kDx - 0.5) + std::lround(x0[1] / kDx - 0.5) +
                   std::lround(x0[2] / kDx - 0.5);
    return k % 2 == 0 ? Real(1) : Real(-1);
  };
  move_to([&](const Vec<3>& x0) { return Vec<3>(x0 + 1e-4 * kDx * parity(x0) * Vec<3>(1, 0, 0)); });
  Real weakest = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < s.size(); ++i) {
    Vec<3> x0;
    for (int d = 0; d < 3; ++d)
      x0[d] = s.real(Field::initial_position, d)[i];
    weakest = std::min(weakest, -parity(x0) * a(i)[0]);
  }
  CHECK(weakest > 0);
}

TEST_CASE("hourglass: an odd-even displacement is pushed back, momentum kept",
          "[verification][hourglass]") {
  Simulation<2> sim = free_square();
  const Real amplitude = 0.01 * kDx;
  auto parity = [&](const Vec<2>& x0) {
    const long k = std::lround(x0[0] / kDx - 0.5) + std::lround(x0[1] / kDx - 0.5);
    return k % 2 == 0 ? Real(1) : Real(-1);
  };
  rates_at(sim, [&](const Vec<2>& x0, Index) {
    return Vec<2>(x0 + amplitude * parity(x0) * Vec<2>(1, 0.5));
  });
  const auto& s = sim.particles();
  Vec<2> force = Vec<2>::Zero();
  Real torque = 0, weakest = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < s.size(); ++i) {
    const Vec<2> x0(s.real(Field::initial_position, 0)[i], s.real(Field::initial_position, 1)[i]);
    const Vec<2> a = acceleration(sim, i), x = s.position_of(i);
    const Real m = s.real(Field::mass)[i];
    force += m * a;
    torque += m * (x[0] * a[1] - x[1] * a[0]);
    // Every particle, the edges' too, is pulled back against its own displacement.
    weakest = std::min(weakest, -a.dot(parity(x0) * Vec<2>(1, 0.5)) / force_scale());
  }
  const Real scale = s.real(Field::mass)[0] * force_scale() * amplitude / kDx;
  INFO("weakest restoring share " << weakest << ", net force " << force.norm() / scale
                                  << ", torque " << torque / (scale * kSide * kDx));
  CHECK(weakest > 0);
  // Equal and opposite central pair forces: zero net force and torque to round-off.
  CHECK(force.norm() < 1e-12 * scale * s.size());
  CHECK(std::abs(torque) < 1e-12 * scale * kSide * kDx * s.size());
}

TEST_CASE("hourglass: a particle that has yielded neither feels nor exerts the spring",
          "[verification][hourglass]") {
  Material plastic = test::soft_solid();
  plastic.model = "drucker_prager";
  plastic.set("cohesion", 1e3).set("friction_angle", 30).set("dilatancy_angle", 0);
  Simulation<2> sim = free_square(plastic);
  auto& s = sim.particles();
  // The left half has yielded (its accumulated plastic shear strain is above zero).
  auto yielded = [&](const Vec<2>& x0) { return x0[0] < kSide * kDx / 2; };
  for (Index i = 0; i < s.size(); ++i)
    if (yielded(s.position_of(i))) s.real(Field::model_state, 0)[i] = 1e-6;
  rates_at(sim, [&](const Vec<2>& x0, Index) {
    const long k = std::lround(x0[0] / kDx - 0.5) + std::lround(x0[1] / kDx - 0.5);
    return Vec<2>(x0 + (k % 2 == 0 ? 1e-4 : -1e-4) * kDx * Vec<2>(1, 0));
  });
  Real on_yielded = 0, on_elastic = 0;
  for (Index i = 0; i < s.size(); ++i) {
    const Vec<2> x0(s.real(Field::initial_position, 0)[i], s.real(Field::initial_position, 1)[i]);
    (yielded(x0) ? on_yielded : on_elastic) += acceleration(sim, i).norm();
  }
  INFO("sum of |a| on the yielded half " << on_yielded << ", on the elastic half " << on_elastic);
  CHECK(on_elastic > 0);   // the control acts where the soil is elastic
  CHECK(on_yielded == 0);  // and exerts nothing on the band, nor the band on its neighbours
}

namespace {

// The pit's soil column of issue #17, cases/soil_column.toml (elastic, between rollers on a
// fixed base, from the geostatic state, damped), with or without the control.
Scene column_scene(bool hourglass, Real seconds, const std::string& formulation) {
  const std::string effects = hourglass ? R"(["gravity","damping","viscosity","hourglass"])"
                                        : R"(["gravity","damping","viscosity"])";
  return parse_scene_file(
      IKSPH_SOURCE_DIR "/cases/soil_column.toml",
      {"scene.effects=" + effects, "stages.settle.time=" + std::to_string(seconds),
       "physics.formulation=" + formulation});
}

struct ColumnEnd {
  Real odd_even = 0;      // largest |u_i - linear fit of u over i's support| / dx
  Real kinetic = 0;       // J per metre at the end
  Real gravity_work = 0;  // J per metre: the fall of the potential energy
};

// Displacement minus its kernel-weighted linear least-squares fit around each particle: zero
// for any smooth field to second order, the odd-even pattern itself where there is one. Over
// the particles that move (the fixed base's own fit straddles the kink at the base).
Real odd_even_amplitude(const Simulation<2>& sim) {
  const auto& s = sim.particles();
  const Real h = sim.kernel().h(), reach2 = 4 * h * h;
  const auto role = s.integer(Field::role);
  auto u = [&](Index i) {
    return Vec<2>(s.real(Field::position, 0)[i] - s.real(Field::initial_position, 0)[i],
                  s.real(Field::position, 1)[i] - s.real(Field::initial_position, 1)[i]);
  };
  Real largest = 0;
  for (Index i = 0; i < s.size(); ++i) {
    if (role[i] == role_of(Role::fixed)) continue;
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 2> right = Eigen::Matrix<double, 3, 2>::Zero();
    for (Index j = 0; j < s.size(); ++j) {
      const Vec<2> d = s.position_of(j) - s.position_of(i);
      if (d.squaredNorm() >= reach2) continue;
      const Real w = sim.kernel().value(d.norm());
      const Eigen::Vector3d basis(1, d[0], d[1]);
      normal += w * basis * basis.transpose();
      right += w * basis * u(j).transpose();
    }
    const Eigen::Matrix<double, 3, 2> fit = normal.ldlt().solve(right);
    largest = std::max(largest, (u(i) - fit.row(0).transpose()).norm());
  }
  return largest / sim.parameters().dx;
}

ColumnEnd settle_column(bool hourglass, Real seconds, const std::string& formulation) {
  Simulation<2> sim = build_simulation<2>(column_scene(hourglass, seconds, formulation));
  sim.parameters().damped = true;
  const Real start = sim.energies().potential;
  while (sim.time() < seconds)
    sim.step();
  return {odd_even_amplitude(sim), sim.energies().kinetic, start - sim.energies().potential};
}

// What the column must show after `seconds` in `formulation`, with and without the control.
void check_column(const std::string& formulation, Real seconds) {
  INFO("physics.formulation = " << formulation << ", " << seconds << " s");
  const ColumnEnd off = settle_column(false, seconds, formulation),
                  on = settle_column(true, seconds, formulation);
  INFO("without: odd-even " << off.odd_even << " dx, kinetic " << off.kinetic
                            << " J/m; with: " << on.odd_even << " dx, kinetic " << on.kinetic
                            << " J/m; gravity's work " << on.gravity_work << " J/m");
  // Without the control the mode is there (measured at 20 s: 0.195 dx and 68 J/m in the paper
  // formulation, 0.189 dx and 64 J/m in the corrected one; 0.16 dx at 8 s) and keeps the
  // column moving.
  CHECK(off.odd_even > 0.05);
  CHECK(off.kinetic > 1e-6 * off.gravity_work);
  // The issue's bounds: below a thousandth of dx (measured 5.0e-4 dx paper, 1.3e-4 dx
  // corrected, at the base's corners), and at rest to a millionth of the work gravity did.
  CHECK(on.odd_even < 1e-3);
  CHECK(on.kinetic < 1e-6 * on.gravity_work);
}

}  // namespace

// The paper formulation for 20 s as the issue asks (10 s under IKSPH_TEST_QUICK, the sanitizer
// build: still twice the time the mode takes to show, from about 5 s); the corrected one for
// 10 s here and the issue's 20 s in the long checks, to keep CI's time.
TEST_CASE("hourglass: the pit's soil column comes to rest without the odd-even mode",
          "[verification][hourglass]") {
  const bool quick = std::getenv("IKSPH_TEST_QUICK") != nullptr;
  check_column("paper", quick ? 10 : 20);
  check_column("corrected", 10);
}

TEST_CASE("hourglass: the corrected formulation's soil column over 20 s", "[.][long]") {
  check_column("corrected", 20);
}
