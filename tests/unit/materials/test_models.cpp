// The constitutive models through their seam (engine/materials/model_info.hpp), element by
// element, with no particles moving: each model's pressure law and elastic constants against
// its formula, and the stress update of the models that have one on hand-made states.
// A new model adds its TEST_CASE here.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "engine/materials/model_registry.hpp"

using namespace iksph;

namespace {

Material elastic(std::string model) {
  Material m;
  m.name = "m";
  m.model = std::move(model);
  m.density = 2000;
  m.youngs_modulus = 3e7;
  m.poisson_ratio = 0.25;
  return m;
}

// One particle's worth of the arrays a stress update writes.
struct OneParticle {
  Real tau[4] = {};  // xx, yy, xy, zz
  Real density = 2000, eta = 1;
  Index role = role_of(Role::solid), mode = 0, step = -1;
  StressUpdate<2> view() {
    StressUpdate<2> s;
    for (int k = 0; k < 4; ++k)
      s.deviatoric_stress[k] = &tau[k];
    s.density = &density;
    s.role = &role;
    s.failure_mark = &eta;
    s.failure_mode = &mode;
    s.failure_step = &step;
    s.step = 7;
    return s;
  }
};

}  // namespace

TEST_CASE("the registry finds each model by name and names them all otherwise", "[materials]") {
  CHECK(model_names() == "linear, mie_gruneisen, mark");
  for (const ModelInfo& info : MaterialModels::infos)
    CHECK(ConstitutiveModel(elastic(std::string(info.name))).info().name == info.name);
  REQUIRE_THROWS_WITH(ConstitutiveModel(elastic("plastic")),
                      "material 'm': unknown model 'plastic'; valid: linear, mie_gruneisen, mark");
}

TEST_CASE("linear: p = K mu with K = E / (3 (1 - 2 nu)), the P-wave speed", "[materials]") {
  const ConstitutiveModel m(elastic("linear"));
  const Real bulk = 3e7 / (3 * (1 - 0.5)), shear = 3e7 / 2.5;
  CHECK(m.bulk_modulus() == Approx(bulk).epsilon(1e-15));
  CHECK(m.shear_modulus() == Approx(shear).epsilon(1e-15));
  CHECK(m.wave_speed() == Approx(std::sqrt((bulk + 4 * shear / 3) / 2000)).epsilon(1e-15));
  CHECK(m.pressure(2000, 0) == 0);  // exactly: a body at rest density has no pressure
  CHECK(m.pressure(2002, 123) == Approx(bulk * 0.001).epsilon(1e-12));  // energy plays no part
  CHECK_FALSE(m.needs_energy());
  CHECK_FALSE(m.updates_stress());
}

TEST_CASE("mie_gruneisen: the source's eq. 2 in compression and tension", "[materials]") {
  Material g = elastic("mie_gruneisen");
  g.set("c0", 100).set("s", 1.5).set("gamma", 2);
  const ConstitutiveModel m(g);
  const Real k = 2000 * 100.0 * 100.0;
  CHECK(m.bulk_modulus() == k);
  CHECK(m.needs_energy());
  for (const Real mu : {0.01, -0.01}) {
    const Real rho = 2000 * (1 + mu), e = 50;
    const Real hugoniot = mu > 0 ? k * mu * (1 + mu) / std::pow(1 - 0.5 * mu, 2) : k * mu;
    CHECK(m.pressure(rho, e) == Approx((1 - mu) * hugoniot + 2 * rho * e).epsilon(1e-12));
  }
}

TEST_CASE("mark: the stress update fails a particle once, tension first, then shear",
          "[materials][failure]") {
  Material soil = elastic("mark");
  soil.set("tensile_strength", 5e3).set("cohesion", 10e3).set("friction_angle", 30);
  const ConstitutiveModel m(soil);
  REQUIRE(m.updates_stress());
  const auto* mark = m.as<FailureMark>();
  REQUIRE(mark);
  const Real bulk = m.bulk_modulus();
  SECTION("a hydrostatic compression stays intact") {
    OneParticle p;
    p.density = 2000 * (1 + 1e5 / bulk);  // p = 100 kPa
    mark->update(p.view(), 0);
    CHECK(p.eta == 1);
    CHECK(p.mode == 0);
  }
  SECTION("tension beyond sigma_t: failed in tension at this step") {
    OneParticle p;
    p.density = 2000 * (1 - 6e3 / bulk);  // p = -6 kPa: sigma = +6 kPa I
    mark->update(p.view(), 0);
    CHECK(p.eta == 0);
    CHECK(p.mode == static_cast<Index>(FailureMode::tension));
    CHECK(p.step == 7);
    // Irreversible: a failed particle is not looked at again.
    p.density = 2000;
    p.step = -1;
    mark->update(p.view(), 0);
    CHECK(p.step == -1);
  }
  SECTION("a deviator beyond the envelope: failed in shear") {
    // p = 100 kPa and a deviator of 80 kPa: s1 = -20 kPa (below sigma_t), and the radius
    // 80 kPa exceeds c cos(phi) + 100 kPa sin(phi) = 58.7 kPa.
    OneParticle p;
    p.density = 2000 * (1 + 1e5 / bulk);
    p.tau[0] = 80e3, p.tau[1] = -80e3;
    mark->update(p.view(), 0);
    CHECK(p.mode == static_cast<Index>(FailureMode::shear));
    // Just inside the envelope (radius 55 kPa) it stays intact.
    OneParticle q;
    q.density = p.density;
    q.tau[0] = 55e3, q.tau[1] = -55e3;
    mark->update(q.view(), 0);
    CHECK(q.eta == 1);
  }
  SECTION("fixed and stress-boundary particles never fail") {
    for (Role r : {Role::fixed, Role::stress_boundary}) {
      OneParticle p;
      p.role = role_of(r);
      p.tau[0] = 60e3, p.tau[1] = -60e3;
      mark->update(p.view(), 0);
      CHECK(p.eta == 1);
    }
  }
}

TEST_CASE("a pass per model type that updates stress, over the materials that use it",
          "[materials]") {
  const std::vector<ConstitutiveModel> models{ConstitutiveModel(elastic("linear")),
                                              ConstitutiveModel(elastic("mark"))};
  int passes = 0;
  for_each_stress_update(std::span<const ConstitutiveModel>(models), [&](const auto& by_material) {
    ++passes;
    CHECK(by_material[0] == nullptr);
    CHECK(by_material[1] == models[1].as<FailureMark>());
  });
  CHECK(passes == 1);
  const std::vector<ConstitutiveModel> elastic_only{ConstitutiveModel(elastic("linear"))};
  for_each_stress_update(std::span<const ConstitutiveModel>(elastic_only),
                         [&](const auto&) { ++passes; });
  CHECK(passes == 1);
}
