// The rings body (engine/sim/ring_fill.hpp): particles on rings about a centre that replace
// the box bodies' lattice within their edge, so that a curved free face is followed by the
// particles. What must hold: the rings' mass is the annulus', exactly; the layout is
// symmetric about both axes through the centre; no box site stays within the edge and none
// comes nearer a ring particle than half a spacing; the relaxed seam's kernel sums are a
// partition of unity to a few per cent; and the scene reader refuses what it cannot build.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/core/error.hpp"
#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;

namespace {

// A 0.5 m plate with rings about its centre; `rings` is the body's rings table.
std::string plate_with_rings(const std::string& rings, const std::string& extra = "") {
  return R"([scene]
name = "r"
spacing = 0.01
domain = { lower = [-0.1, -0.1], upper = [0.6, 0.6] }

[[materials]]
name = "rock"
density = 2500.0
youngs_modulus = 1e10
poisson_ratio = 0.25

[[bodies]]
name = "plate"
material = "rock"
box = { lower = [0, 0], upper = [0.5, 0.5] }

[[bodies]]
name = "edge"
material = "rock"
)" + rings +
         "\n" + extra +
         R"(
[[stages]]
name = "s"
steps = 1
)";
}

const std::string kHoleRings =
    "rings = { centre = [0.25, 0.25], inner_radius = 0.1, outer_radius = 0.15 }";

}  // namespace

TEST_CASE("rings hold the annulus' mass, four-fold symmetric", "[scene][rings]") {
  const Rings rings{Vec<2>(0.25, 0.25), 0.1, 0.15};
  const Real dx = 0.01;
  ParticleStore<2> store;
  const Index n = fill_rings(store, rings, dx, FillSpec<2>{0, Role::solid, 2500.0});
  REQUIRE(n == ring_particle_count(rings, dx));
  REQUIRE(ring_count(rings, dx) == 5);
  Real mass = 0;
  for (Index i = 0; i < n; ++i)
    mass += store.real(Field::mass)[i];
  // sum_k dx 2 pi r_k is the annulus' area exactly (r_k the rings' mid-radii): round-off only.
  const Real annulus = std::numbers::pi * (0.15 * 0.15 - 0.1 * 0.1);
  CHECK(mass == Approx(2500.0 * annulus).epsilon(1e-12));
  // Each particle's mirror images about both axes are particles (to round-off of cos, sin).
  for (Index i = 0; i < n; ++i) {
    const Vec<2> x = store.position_of(i) - rings.centre;
    for (const Vec<2> mirror : {Vec<2>(-x[0], x[1]), Vec<2>(x[0], -x[1])}) {
      Real nearest = 1;
      for (Index j = 0; j < n; ++j)
        nearest = std::min(nearest, (store.position_of(j) - rings.centre - mirror).norm());
      REQUIRE(nearest < 1e-12);
    }
  }
  // Neighbours along a ring are a spacing apart within the rounding to a multiple of four
  // (2 pi r / m against dx: at r = 0.105 m, m = 68, 0.97 dx).
  for (Index k = 0; k < ring_count(rings, dx); ++k) {
    const Real r = ring_radius(rings, k, dx);
    const Real arc = 2 * std::numbers::pi * r / Real(particles_on_ring(r, dx));
    CHECK(std::abs(arc / dx - 1) < 0.1);
  }
}

namespace {

// The seam's layout: the worst departure of the kernel sum of volumes, sum_j V_j W_ij, from 1
// over the particles within 2 dx + 2h of the rings' edge (the band that moves, and the held
// particles whose supports reach into it), and the nearest pair there.
struct SeamLayout {
  Real worst_unity = 0, nearest_pair = 1;
};

SeamLayout seam_layout(const ParticleStore<2>& store, Real dx, Real h, Real edge) {
  const CubicSpline<2> kernel(h);
  const Vec<2> centre(0.25, 0.25);
  SeamLayout out;
  for (Index i = 0; i < store.size(); ++i) {
    const Real r = (store.position_of(i) - centre).norm();
    if (std::abs(r - edge) >= 2 * dx + 2 * h || r - 0.1 < 2 * h) continue;  // not the hole's
    Real unity = 0;
    for (Index j = 0; j < store.size(); ++j) {
      const Real rij = (store.position_of(i) - store.position_of(j)).norm();
      unity += store.real(Field::mass)[j] / store.real(Field::density)[j] * kernel.value(rij);
      if (j != i) out.nearest_pair = std::min(out.nearest_pair, rij);
    }
    out.worst_unity = std::max(out.worst_unity, std::abs(unity - 1));
  }
  return out;
}

}  // namespace

TEST_CASE("a rings body takes the place of the plate's lattice within its edge", "[scene][rings]") {
  const Scene scene = parse_scene_text(plate_with_rings(kHoleRings), "r.toml");
  const std::vector<SceneBody> bodies = expanded_bodies(scene);
  const std::vector<Rings> rings = scene_rings<2>(bodies);
  ParticleStore<2> laid;  // as laid, before the seam is relaxed
  for (const auto& b : bodies)
    fill_body(laid, b, scene, rings);
  const Index plate_end = laid.size() - ring_particle_count(rings.front(), 0.01);
  const Vec<2> centre(0.25, 0.25);
  Real nearest_across = 1, mass = 0;
  for (Index i = 0; i < plate_end; ++i) {
    REQUIRE((laid.position_of(i) - centre).norm() >= 0.15);
    for (Index j = plate_end; j < laid.size(); ++j)
      nearest_across = std::min(nearest_across, (laid.position_of(i) - laid.position_of(j)).norm());
  }
  for (Index i = 0; i < laid.size(); ++i)
    mass += laid.real(Field::mass)[i];
  // A ring particle lies at most 0.15 - dx / 2, a site at least at 0.15.
  CHECK(nearest_across >= 0.5 * 0.01 - 1e-12);
  // The plate less the hole: the lattice's sites outside a circle of 15 dx stand for its
  // outside to the circle's lattice-count error (Gauss's circle problem): 716 sites lie
  // within it against its 706.9 cells of area, so the mass is 0.42 % light (0.006 % at
  // dx / 2); the bound leaves room for that, not for a ring of sites lost or doubled (6 %).
  const Real area = 0.25 - std::numbers::pi * 0.01;
  CHECK(mass / 2500.0 == Approx(area).epsilon(0.005));

  // The scene's fill relaxes the seam: its kernel sums nearer a partition of unity, with no
  // pair brought nearer. Measured: the worst |sum_j V_j W_ij - 1| 0.114 as laid, 0.012
  // relaxed; the nearest pair 0.664 dx and 0.743 dx. A quarter leaves room for round-off of
  // the passes, not for a relaxation that does nothing (the masses reset alone: 0.050).
  const FilledBodies<2> filled = fill_bodies<2>(scene);
  REQUIRE(filled.body_end == std::vector<Index>{plate_end, laid.size()});
  const SeamLayout before = seam_layout(laid, 0.01, 0.013, 0.15);
  const SeamLayout after = seam_layout(filled.store, 0.01, 0.013, 0.15);
  INFO("as laid " << before.worst_unity << ", " << before.nearest_pair << "; relaxed "
                  << after.worst_unity << ", " << after.nearest_pair);
  CHECK(after.worst_unity < 0.25 * before.worst_unity);
  CHECK(after.nearest_pair >= before.nearest_pair - 1e-12);
  Real relaxed_mass = 0;
  for (Index i = 0; i < filled.store.size(); ++i)
    relaxed_mass += filled.store.real(Field::mass)[i];
  // The seam's volumes follow its layout: measured, the plate less the hole is 0.42 % light
  // as laid (the lattice's count of the circle), 0.15 % light relaxed (the gaps filled).
  INFO("mass laid " << mass << " kg/m, relaxed " << relaxed_mass << ", the area's "
                    << 2500.0 * area);
  CHECK(std::abs(relaxed_mass / (2500.0 * area) - 1) < 0.0025);
  CHECK(filled.store.size() == estimated_particle_count(scene) - (2500 - plate_end));
}

TEST_CASE("the scene reader refuses rings it cannot build", "[scene][rings]") {
  const auto refused = [](const std::string& text, const std::string& fragment) {
    try {
      (void)parse_scene_text(text, "r.toml");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
      return;
    }
    FAIL("accepted: " + fragment);
  };
  refused(plate_with_rings(
              "rings = { centre = [0.25, 0.25], inner_radius = 0.1, outer_radius = 0.105 }"),
          "lays no ring");
  refused(
      plate_with_rings("rings = { centre = [0.25, 0.25], inner_radius = 0.1, outer_radius = 0.4 }"),
      "reach outside the scene's domain");
  refused(plate_with_rings(kHoleRings + "\nbox = { lower = [0, 0], upper = [0.1, 0.1] }"),
          "two shapes");
  refused(plate_with_rings(kHoleRings + "\nsurround = { stress_layers = 5 }"),
          "this body is rings");
  refused(plate_with_rings(kHoleRings,
                           "[[bodies]]\nname = \"second\"\nmaterial = \"rock\"\nrings = { centre "
                           "= [0.3, 0.25], inner_radius = 0.0, outer_radius = 0.05 }\n"),
          "overlaps body 'edge'");
  refused(
      plate_with_rings("rings = { centre = [0.25, 0.25], inner_radius = 0.1, outer_radius = 0.3 }"),
      "reaches past body 'plate'");
  refused(plate_with_rings(kHoleRings + "\nrole = \"wall\""), "a rings body is solid");
  refused(plate_with_rings("velocity = [0, 0]"), "missing required key 'bodies[1].box'");
}
