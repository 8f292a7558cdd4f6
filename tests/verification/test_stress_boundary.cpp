// Stress boundaries (DESIGN.md 1.8): five layers of stress particles reset every step to a
// prescribed state, with fixed particles outside them. A block confined by 1 MPa comes to the
// uniform state sigma = -1 MPa I; a soil column started from and bounded by the geostatic
// state stays in it under gravity.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"
#include "tests/support/probes.hpp"

using namespace iksph;

namespace {

// A body of `inner` with five stress layers and one fixed layer around it (2D boxes).
// With `open_top` the top stays a free surface (the ground), as geostatic scenes need.
std::string framed_scene(const std::string& name, double size, double dx, const std::string& stress,
                         const std::string& extra, bool open_top = false) {
  auto box = [](double x0, double y0, double x1, double y1) {
    char text[160];
    std::snprintf(text, sizeof text, "{ lower = [%.6g, %.6g], upper = [%.6g, %.6g] }", x0, y0, x1,
                  y1);
    return std::string(text);
  };
  const double s = 5 * dx, f = 6 * dx;
  std::string t = "[scene]\nname = \"" + name + "\"\nspacing = " + std::to_string(dx) +
                  "\ndomain = " + box(-f, -f, size + f, size + f) + "\n" + extra +
                  "\n[[materials]]\nname = \"rock\"\ndensity = 2500.0\nyoungs_modulus = 1e9\n"
                  "poisson_ratio = 0.25\n"
                  "\n[[bodies]]\nname = \"block\"\nmaterial = \"rock\"\nbox = " +
                  box(0, 0, size, size) + "\n";
  const double rings[4][4] = {{-s, -s, size + s, 0},
                              {-s, size, size + s, size + s},
                              {-s, 0, 0, size},
                              {size, 0, size + s, size}};
  const double fixed[4][4] = {{-f, -f, size + f, -s},
                              {-f, size + s, size + f, size + f},
                              {-f, -s, -s, size + s},
                              {size + s, -s, size + f, size + s}};
  for (int k = 0; k < 4; ++k) {
    if (open_top && k == 1) continue;
    t += "\n[[bodies]]\nname = \"stress " + std::to_string(k) +
         "\"\nmaterial = \"rock\"\nrole = "
         "\"stress_boundary\"\nstress = " +
         stress + "\nbox = " + box(rings[k][0], rings[k][1], rings[k][2], rings[k][3]) +
         "\n\n[[bodies]]\nname = \"fixed " + std::to_string(k) +
         "\"\nmaterial = \"rock\"\nrole = \"fixed\"\nbox = " +
         box(fixed[k][0], fixed[k][1], fixed[k][2], fixed[k][3]) + "\n";
  }
  return t;
}

struct StressError {
  Real worst_xx = 0, worst_yy = 0, worst_xy = 0;
};

template <class Expected>
StressError interior_error(const Simulation<2>& sim, double size, Expected expected) {
  StressError e;
  const auto& s = sim.particles();
  const Real margin = 3 * sim.kernel().h();
  for (Index i = 0; i < s.size(); ++i) {
    if (s.integer(Field::role)[i] != static_cast<Index>(Role::solid)) continue;
    const Vec<2> x = s.position_of(i);
    if ((x.array() < margin).any() || (x.array() > size - margin).any()) continue;
    const Vec<3> want = expected(x);  // xx, yy, scale
    const Real xx = test::sigma_xx(sim, i);
    const Real yy = -sim.pressure(i) + s.real(Field::deviatoric_stress, 1)[i];
    const Real xy = s.real(Field::deviatoric_stress, 2)[i];
    e.worst_xx = std::max(e.worst_xx, std::abs(xx - want[0]) / want[2]);
    e.worst_yy = std::max(e.worst_yy, std::abs(yy - want[1]) / want[2]);
    e.worst_xy = std::max(e.worst_xy, std::abs(xy) / want[2]);
  }
  return e;
}

}  // namespace

TEST_CASE("a block confined by stress particles at 1 MPa reaches sigma = -1 MPa I",
          "[verification][boundaries]") {
  const double size = 0.5, dx = 0.02;
  const std::string text =
      framed_scene("confined", size, dx, "{ pressure = 1e6 }",
                   "effects = [\"stress_boundary\", \"viscosity\", \"damping\"]\n") +
      "\n[physics]\ndamping = 2000.0\n\n[[stages]]\nname = \"settle\"\nsteps = 1\ndamping = true\n";
  Simulation<2> sim = build_simulation<2>(parse_scene_text(text, "confined.toml"));
  // The stage's damping, applied here without the app.
  sim.parameters().modules.set(kDampingRate, 2000);
  sim.parameters().damped = true;
  // The fundamental mode of the 0.5 m block: omega = pi c / L ~ 4.4e3 rad/s; zeta ~ omega / 2.
  while (sim.time() < 5e-3)
    sim.step();
  const StressError e =
      interior_error(sim, size, [](const Vec<2>&) { return Vec<3>(-1e6, -1e6, 1e6); });
  INFO("errors relative to 1 MPa: xx " << e.worst_xx << ", yy " << e.worst_yy << ", xy "
                                       << e.worst_xy);
  // 2 %: the interior is at rest in a uniform state; what remains is the damped transient.
  CHECK(e.worst_xx < 0.02);
  CHECK(e.worst_yy < 0.02);
  CHECK(e.worst_xy < 0.02);
}

TEST_CASE("a column started geostatic between geostatic stress particles stays geostatic",
          "[verification][boundaries][geostatic]") {
  const double size = 0.5, dx = 0.02;
  const std::string text =
      framed_scene("geo", size, dx, "{ geostatic = true }",
                   "effects = [\"stress_boundary\", \"viscosity\", \"gravity\"]\n", true) +
      "\n[geostatic]\nsurface = 0.5\ndensity = 2500.0\n\n[physics]\ngravity = [0.0, -9.81]\n"
      "\n[[stages]]\nname = \"hold\"\nsteps = 1\n";
  const Scene scene = parse_scene_text(text, "geo.toml");
  Simulation<2> sim = build_simulation<2>(scene);
  Real peak = 0;
  for (int k = 0; k < 400; ++k) {
    sim.step();
    peak = std::max(peak, sim.energies().kinetic);
  }
  const Real k0 = 0.25 / 0.75, base = 2500 * 9.81 * size;
  const StressError e = interior_error(sim, size, [&](const Vec<2>& x) {
    const Real v = -2500 * 9.81 * (size - x[1]);
    return Vec<3>(k0 * v, v, base);
  });
  INFO("errors relative to rho g H: xx " << e.worst_xx << ", yy " << e.worst_yy << ", xy "
                                         << e.worst_xy << "; peak kinetic energy " << peak);
  // Started in equilibrium, held by the boundary: it stays within 2 % of the base stress.
  CHECK(e.worst_xx < 0.02);
  CHECK(e.worst_yy < 0.02);
  CHECK(e.worst_xy < 0.02);
}

namespace {

// The crack plate (cases/crack_plate.toml, 1 MPa) after its stage: the smallest principal
// stress over the plate's four corner particles, over -P (1 where the corners are at -P).
Real corner_stress(const std::vector<std::string>& overrides) {
  Simulation<2> sim =
      build_simulation<2>(parse_scene_file(IKSPH_SOURCE_DIR "/cases/crack_plate.toml", overrides));
  sim.parameters().damped = true;
  while (sim.time() < 0.01)
    sim.step();
  const auto& s = sim.particles();
  Real worst = 0;
  for (const Vec<2> corner :
       {Vec<2>(0.005, 0.005), Vec<2>(0.995, 0.005), Vec<2>(0.005, 0.995), Vec<2>(0.995, 0.995)}) {
    Index nearest = -1;
    for (Index i = 0; i < s.size(); ++i)
      if (s.integer(Field::role)[i] == role_of(Role::solid) &&
          (nearest < 0 ||
           (s.position_of(i) - corner).norm() < (s.position_of(nearest) - corner).norm()))
        nearest = i;
    const Real p = sim.pressure(nearest);
    const Real sxx = -p + s.real(Field::deviatoric_stress, 0)[nearest];
    const Real syy = -p + s.real(Field::deviatoric_stress, 1)[nearest];
    const Real sxy = s.real(Field::deviatoric_stress, 2)[nearest];
    const Real smallest = (sxx + syy) / 2 - std::hypot((sxx - syy) / 2, sxy);
    worst = std::max(worst, std::abs(smallest / -1e6 - 1));
  }
  return worst;
}

}  // namespace

TEST_CASE("crack plate: a surround whose fixed layers cover the support and hold -P",
          "[verification][boundaries][crack_plate]") {
  // The source's surround: one fixed layer, free: the stress layers see past it and drift.
  const Real source = corner_stress({});
  // Three fixed layers (2h = 2.6 dx) held at the state: every stress particle's support is
  // in the prescribed state.
  const Real held = corner_stress({"bodies.plate.surround.fixed_layers=3",
                                   "bodies.plate.surround.hold_fixed=true",
                                   "scene.domain={lower=[-0.1,-0.1],upper=[1.1,1.1]}"});
  INFO("corners' sigma_2 off -P: " << source << " (source's surround), " << held
                                   << " (three held fixed layers)");
  CHECK(source > 0.015);  // measured 2.4 %: the test can fail
  CHECK(held < 0.01);     // the 1 % (measured 0.16 %)
}
