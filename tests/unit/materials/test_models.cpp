// The constitutive models through their seam (engine/materials/model_info.hpp), element by
// element, with no particles moving: each model's pressure law and elastic constants against
// its formula, and the stress update of the models that have one on hand-made states.
// A new model adds its TEST_CASE here.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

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
  Real density = 2000, eta = 1, shift = 0, plastic = 0;
  Index role = role_of(Role::solid), mode = 0, step = -1;
  StressUpdate<2> view() {
    StressUpdate<2> s;
    s.pressure_shift = &shift;
    s.model_state[0] = &plastic;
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
  for (const ModelInfo& info : MaterialModels::infos) {
    Material m = elastic(std::string(info.name));
    m.set("cohesion", 1e4);  // the plastic models need one
    CHECK(ConstitutiveModel(m).info().name == info.name);
    CHECK(model_names().find(info.name) != std::string::npos);
  }
  REQUIRE_THROWS_WITH(ConstitutiveModel(elastic("plastic")),
                      "material 'm': unknown model 'plastic'; valid: " + model_names());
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
    CHECK(static_cast<const void*>(by_material[1]) == models[1].as<FailureMark>());
  });
  CHECK(passes == 1);
  const std::vector<ConstitutiveModel> elastic_only{ConstitutiveModel(elastic("linear"))};
  for_each_stress_update(std::span<const ConstitutiveModel>(elastic_only),
                         [&](const auto&) { ++passes; });
  CHECK(passes == 1);
}

namespace {

Material drucker_prager(Real cohesion, Real phi, Real psi = 0) {
  Material m = elastic("drucker_prager");
  m.set("cohesion", cohesion).set("friction_angle", phi).set("dilatancy_angle", psi);
  return m;
}

Real j2_of(const OneParticle& p) {
  return 0.5 * (p.tau[0] * p.tau[0] + p.tau[1] * p.tau[1] + p.tau[3] * p.tau[3]) +
         p.tau[2] * p.tau[2];
}

// f = alpha I1 + sqrt(J2) - k_c of the particle's stress (tension positive).
Real yield(const DruckerPrager& dp, const ConstitutiveModel& m, OneParticle& p) {
  const StressUpdate<2> s = p.view();
  const Real i1 = -3 * s.pressure(0, m.elastic());
  const Real j2 =
      0.5 * (p.tau[0] * p.tau[0] + p.tau[1] * p.tau[1] + p.tau[3] * p.tau[3]) + p.tau[2] * p.tau[2];
  return dp.alpha() * i1 + std::sqrt(j2) - dp.k_c();
}

}  // namespace

TEST_CASE("drucker_prager: Bui et al.'s plane-strain constants", "[materials][plasticity]") {
  const ConstitutiveModel m(drucker_prager(10e3, 30));
  const auto* dp = m.as<DruckerPrager>();
  REQUIRE(dp);
  const Real t = std::tan(M_PI / 6), fit = std::sqrt(9 + 12 * t * t);
  CHECK(dp->alpha() == Approx(t / fit).epsilon(1e-15));
  CHECK(dp->k_c() == Approx(3 * 10e3 / fit).epsilon(1e-15));
  CHECK(m.info().writes_pressure);
  CHECK(m.state_size() == 1);
}

TEST_CASE("drucker_prager: the return lands on the surface, once, and leaves elastic states",
          "[materials][plasticity]") {
  for (const Real phi : {0.0, 20.0, 40.0})
    for (const Real psi : {0.0, phi}) {
      const ConstitutiveModel m(drucker_prager(10e3, phi, psi));
      const DruckerPrager& dp = *m.as<DruckerPrager>();
      const Real bulk = m.bulk_modulus();
      int outside = 0, apex = 0;
      // A grid of trial states: mean stress from 200 kPa compression to 100 kPa tension,
      // deviators of every direction and up to 200 kPa.
      for (const Real p : {200e3, 50e3, 5e3, -5e3, -100e3})
        for (const Real dev : {0.0, 2e3, 30e3, 200e3})
          for (const Real angle : {0.0, 0.7, 2.1}) {
            INFO("phi " << phi << ", psi " << psi << ", p " << p << ", dev " << dev << ", angle "
                        << angle);
            OneParticle q;
            q.density = m.elastic().density_for(p);
            q.tau[0] = dev * std::cos(angle), q.tau[1] = -0.5 * q.tau[0];
            q.tau[3] = -q.tau[0] - q.tau[1];
            q.tau[2] = dev * std::sin(angle);
            const Real before = yield(dp, m, q);
            const OneParticle trial = q;
            dp.update(q.view(), 0);
            const Real after = yield(dp, m, q);
            // On or inside the surface, to round-off of the stresses (1e-10 of 200 kPa).
            CHECK(after <= 1e-10 * 200e3);
            if (before <= 0) {
              // Elastic: nothing changes, to the bit.
              CHECK(std::equal(q.tau, q.tau + 4, trial.tau));
              CHECK(q.shift == 0);
              CHECK(q.plastic == 0);
              continue;
            }
            ++outside;
            CHECK(std::abs(after) <= 1e-10 * 200e3);
            CHECK((q.plastic > 0) == (dev > 0));  // the apex's volumetric return is not shear
            const bool beyond_apex = dp.k_c() + 3 * dp.alpha() * p < 0;
            apex += beyond_apex;
            if (beyond_apex) {
              // Tension cracking: the mean stress at the apex, no deviator left.
              CHECK(-3 * q.view().pressure(0, m.elastic()) == Approx(dp.k_c() / dp.alpha()));
              CHECK(q.tau[0] == 0);
            } else if (psi == 0) {
              CHECK(q.shift == 0);  // the scaling keeps the mean stress
            } else if (q.tau[0] != 0 || q.tau[2] != 0) {
              // The dilatant return moves along D dg/dsigma: the mean stress by 3 K alpha_psi
              // dlambda, sqrt(J2) by G dlambda (short of the apex).
              const Real radius_change = std::sqrt(j2_of(trial)) - std::sqrt(j2_of(q));
              CHECK(q.shift == Approx(3 * bulk * dp.alpha_psi() / m.shear_modulus() * radius_change)
                                   .epsilon(1e-9));
            }
            // Idempotent: a second return changes nothing.
            const OneParticle once = q;
            dp.update(q.view(), 0);
            CHECK(std::equal(q.tau, q.tau + 4, once.tau));
            CHECK(q.shift == once.shift);
            CHECK(q.plastic == once.plastic);
          }
      CHECK(outside > 10);  // the grid reaches beyond the surface
      if (phi > 0) CHECK(apex >= 3);
    }
}

TEST_CASE("drucker_prager: a plane-strain biaxial test reaches the closed-form limit",
          "[materials][plasticity]") {
  // Isochoric plane-strain shearing (d eps_xx = -d eps_yy = e, d eps_zz = 0) at a confining
  // pressure of 100 kPa, from a deviator with s_zz = 20 kPa (as an at-rest state has), in
  // small elastic increments each followed by the return. With no dilatancy the mean stress
  // stays, each plastic return scales s_zz by r < 1 (about 0.991 a step at phi = 30) so that
  // it vanishes, and the limit is (s1 - s3)/2 = k_c - 3 alpha (s1 + s3)/2, (s1 + s3)/2 = -p.
  for (const Real phi : {0.0, 30.0})
    for (const Real psi : {0.0, phi}) {
      const ConstitutiveModel m(drucker_prager(10e3, phi, psi));
      const DruckerPrager& dp = *m.as<DruckerPrager>();
      const Real p = 100e3, shear = m.shear_modulus();
      OneParticle q;
      q.density = m.elastic().density_for(p);
      q.tau[0] = q.tau[1] = -10e3, q.tau[3] = 20e3;
      for (int step = 0; step < 4000; ++step) {
        const Real e = 2e-5;  // 2 G e = 0.5 kPa of deviator a step
        q.tau[0] += 2 * shear * e;
        q.tau[1] -= 2 * shear * e;
        dp.update(q.view(), 0);
      }
      const Real radius = 0.5 * (q.tau[0] - q.tau[1]);  // (s1 - s3)/2 in the plane
      // The mean stress with the shift the dilatant returns wrote: (s1 + s3)/2 = -p_now once
      // s_zz = 0; with psi = 0 it stays at -p.
      const Real p_now = q.view().pressure(0, m.elastic());
      const Real limit = dp.k_c() + 3 * dp.alpha() * p_now;
      INFO("phi " << phi << ", psi " << psi);
      // Every state after a return is on the surface, to round-off of the stresses.
      CHECK(std::abs(yield(dp, m, q)) <= 1e-10 * limit);
      if (psi > 0) {
        // Dilatancy against the constraint confines: the limit climbs with the mean stress,
        // so the per-step return shrinks s_zz more slowly (here to 0.25 % of its start).
        CHECK(p_now > 1.05 * p);
        CHECK(std::abs(q.tau[3]) < 0.01 * 20e3);
        continue;
      }
      CHECK(p_now == Approx(p).epsilon(1e-12));
      // After some 3900 plastic returns s_zz is below 1e-14 of its start, and the return puts
      // sqrt(J2) on the surface to round-off: 1e-10 leaves room for the round-off only.
      CHECK(radius == Approx(limit).epsilon(1e-10));
      CHECK(std::abs(q.tau[3]) < 1e-10 * limit);
      if (phi == 0) CHECK(radius == Approx(10e3).epsilon(1e-10));  // Tresca: (s1 - s3)/2 = c
    }
}

namespace {

Material mohr_coulomb(Real cohesion, Real phi, Real psi) {
  Material m = elastic("mohr_coulomb");
  m.set("cohesion", cohesion).set("friction_angle", phi).set("dilatancy_angle", psi);
  return m;
}

using Vec3 = MohrCoulombReturn::Vec3;

// The particle's principal stresses, sorted (largest first), by the model's own decomposition.
Vec3 sorted_principal(const ConstitutiveModel& m, OneParticle& q) {
  const StressUpdate<2> s = q.view();
  Mat3 frame;
  Vec3 v = MohrCoulomb::principal_stresses<2>(
      s.deviator(0) - s.pressure(0, m.elastic()) * Mat3::Identity(), frame);
  std::sort(v.data(), v.data() + 3, std::greater<>());
  return v;
}

// A particle at the total stress with in-plane principal values (major, minor) at `angle` and
// sigma_zz, tension positive.
OneParticle at_stress(const ConstitutiveModel& m, Real major, Real minor, Real angle, Real zz) {
  const Real centre = 0.5 * (major + minor), radius = 0.5 * (major - minor);
  const Real xx = centre + radius * std::cos(2 * angle), yy = centre - radius * std::cos(2 * angle);
  const Real p = -(xx + yy + zz) / 3;
  OneParticle q;
  q.density = m.elastic().density_for(p);
  q.tau[0] = xx + p, q.tau[1] = yy + p, q.tau[2] = radius * std::sin(2 * angle), q.tau[3] = zz + p;
  return q;
}

}  // namespace

TEST_CASE("mohr_coulomb: the principal return lands on the surface, by the flow rule",
          "[materials][plasticity]") {
  constexpr Real c = 10e3, K = 2e7, G = 1.2e7;
  const Real none = MohrCoulombReturn::kNoCutOff;
  for (const Real phi : {0.0, 20.0, 40.0})
    for (const Real psi : {0.0, phi})
      for (const Real cutoff : {none, 0.5 * c}) {
        const MohrCoulombReturn surface(c, phi, psi, cutoff, K, G);
        const Real sin_psi = std::sin(psi * M_PI / 180);
        int plastic = 0, planes = 0, corners = 0, apex = 0;
        std::vector<std::pair<Vec3, Vec3>> returns;  // (trial, returned)
        std::vector<Vec3> admissible;
        // Trials on a grid of principal space, sorted: mean stress from 300 kPa compression to
        // 60 kPa tension, deviators up to 400 kPa in six Lode directions.
        for (const Real mean : {-300e3, -40e3, -2e3, 8e3, 60e3})
          for (const Real size : {0.0, 5e3, 60e3, 400e3})
            for (const Real lode : {0.0, 0.4, 1.0, 1.6, 2.5, 3.1}) {
              Vec3 trial =
                  Vec3::Constant(mean) + size * Vec3(std::cos(lode), std::cos(lode - 2 * M_PI / 3),
                                                     std::cos(lode + 2 * M_PI / 3));
              std::sort(trial.data(), trial.data() + 3, std::greater<>());
              INFO("phi " << phi << ", psi " << psi << ", cut-off " << cutoff << ", trial "
                          << trial.transpose());
              Vec3 sigma = trial;
              const auto o = surface.apply(sigma);
              // Every plane satisfied to round-off: 1e-10 of the larger of the stresses and the
              // strength (the solves round at some 1e-16 of it).
              CHECK(surface.worst_violation(sigma) <= 1e-10);
              admissible.push_back(sigma);
              if (!o.plastic) {
                CHECK(surface.worst_violation(trial) <= 1e-12);
                CHECK(sigma == trial);
                continue;
              }
              ++plastic;
              returns.emplace_back(trial, sigma);
              // On the surface: some plane is active, to round-off.
              CHECK(surface.worst_violation(sigma) >= -1e-10);
              // Idempotent: the returned state is not returned again.
              Vec3 again = sigma;
              CHECK_FALSE(surface.apply(again).plastic);
              // The order of the principal stresses stays.
              CHECK(sigma[0] >= sigma[1] - 1e-10 * 400e3);
              CHECK(sigma[1] >= sigma[2] - 1e-10 * 400e3);
              if (o.active == 1) {
                // The Mohr-Coulomb plane alone: sigma moves along D b, b = (m, 0, -1), so the
                // mean stress changes by K (m - 1) dlambda and sigma_1 - sigma_3 by 2 G (m +
                // 1) dlambda: their ratio is K sin psi / G / 2, sigma_2 moves with the mean.
                ++planes;
                const Vec3 change = trial - sigma;
                const Real mean_change = change.sum() / 3, radial = change[0] - change[2];
                CHECK(radial > 0);
                CHECK(mean_change == Approx(K * sin_psi / (2 * G) * radial).margin(1e-9 * radial));
              }
              corners += std::popcount(static_cast<unsigned>(o.active)) >= 2;
              apex += o.to_apex;
            }
        CHECK(plastic > 40);  // the grid reaches far beyond the surface
        CHECK(planes >= 2);
        CHECK(corners > 5);
        // Beyond the apex no set of the sextant's planes is admissible: the apex return.
        if (phi > 0 && cutoff == none) CHECK(apex > 0);
        // Associated flow (psi = phi) is the closest point in the energy norm, over a convex
        // set: (trial - sigma)^T D^-1 (sigma* - sigma) <= 0 for every admissible sigma*. Checked
        // against every state the grid found admissible; the apex return included. The
        // returned states round at 1e-16 of the grid's 400 kPa: 1e-10 |trial - sigma| 400 kPa
        // / G leaves room for that, and a return off by 1 mPa shows.
        if (psi == phi) {
          const Real lame = K - 2 * G / 3;
          const Mat3 compliance = (lame * Mat3::Ones() + 2 * G * Mat3::Identity()).inverse();
          for (const auto& [trial, sigma] : returns)
            for (const Vec3& other : admissible) {
              const Real product = (trial - sigma).dot(compliance * (other - sigma));
              CHECK(product <= 1e-10 * (trial - sigma).norm() * 400e3 / G);
            }
        }
      }
}

TEST_CASE("mohr_coulomb in float: the return lands where double's does",
          "[materials][plasticity]") {
  // The release-float build computes the return in float (perf/accuracy_cost's float pit).
  // Its round-off is some 1e-7 of the trial stress, and a return refused for it fell through
  // to another set or to the apex. Each float return must take the double's branch (plastic or
  // not, the apex or not) and land within 1e-5 of the stresses' size of the double's (80 ulp
  // of float; the return rounds at a few), on its surface and idempotent.
  constexpr double c = 10e3, K = 2e7, G = 1.2e7;
  const double none = BasicMohrCoulombReturn<double>::kNoCutOff;
  for (const double phi : {0.0, 20.0, 40.0})
    for (const double psi : {0.0, phi})
      for (const double cutoff : {none, 0.5 * c}) {
        const BasicMohrCoulombReturn<double> exact(c, phi, psi, cutoff, K, G);
        const auto f = [](double v) { return static_cast<float>(v); };
        const BasicMohrCoulombReturn<float> single(f(c), f(phi), f(psi), f(cutoff), f(K), f(G));
        int plastic = 0;
        for (const double mean : {-300e3, -40e3, -2e3, 8e3, 60e3})
          for (const double size : {0.0, 5e3, 60e3, 400e3})
            for (const double lode : {0.0, 0.4, 1.0, 1.6, 2.5, 3.1}) {
              Eigen::Vector3d trial =
                  Eigen::Vector3d::Constant(mean) +
                  size * Eigen::Vector3d(std::cos(lode), std::cos(lode - 2 * M_PI / 3),
                                         std::cos(lode + 2 * M_PI / 3));
              std::sort(trial.data(), trial.data() + 3, std::greater<>());
              Eigen::Vector3f rounded = trial.cast<float>();
              trial = rounded.cast<double>();  // both start from the same stress
              INFO("phi " << phi << ", psi " << psi << ", cut-off " << cutoff << ", trial "
                          << trial.transpose());
              Eigen::Vector3d in_double = trial;
              const auto od = exact.apply(in_double);
              const auto of = single.apply(rounded);
              const double scale = std::max(trial.cwiseAbs().maxCoeff(), exact.sigma_c());
              CHECK(of.plastic == od.plastic);
              CHECK(of.to_apex == od.to_apex);
              CHECK((rounded.cast<double>() - in_double).norm() <= 1e-5 * scale);
              CHECK(single.worst_violation(rounded) <= 1e-4f);
              Eigen::Vector3f again = rounded;
              CHECK_FALSE(single.apply(again).plastic);
              plastic += od.plastic;
            }
        CHECK(plastic > 40);
      }
}

TEST_CASE("mohr_coulomb: the apex and the tension cut-off", "[materials][plasticity]") {
  constexpr Real c = 10e3, K = 2e7, G = 1.2e7;
  const Real cot = 1 / std::tan(30 * M_PI / 180);
  for (const Real psi : {0.0, 30.0}) {
    INFO("psi " << psi);
    // Hydrostatic tension beyond the apex c cot phi: to the apex.
    const MohrCoulombReturn surface(c, 30, psi, MohrCoulombReturn::kNoCutOff, K, G);
    CHECK(surface.apex() == Approx(c * cot).epsilon(1e-14));
    Vec3 sigma = Vec3::Constant(2 * c * cot);
    surface.apply(sigma);
    for (int a = 0; a < 3; ++a)
      CHECK(sigma[a] == Approx(c * cot).epsilon(1e-12));
    // A cut-off below the apex: uniaxial tension returns to sigma_1 = sigma_t along the
    // cut-off's own (associated) flow, D e_1: sigma_2 and sigma_3 move by lambda/(lambda + 2G).
    const Real t = 2e3;
    const MohrCoulombReturn cut(c, 30, psi, t, K, G);
    CHECK(cut.apex() == t);
    Vec3 uniaxial(3 * t, 0, 0);
    const auto o = cut.apply(uniaxial);
    CHECK(o.active == 1 << 3);
    CHECK(uniaxial[0] == Approx(t).epsilon(1e-14));
    const Real lame = K - 2 * G / 3;
    CHECK(uniaxial[1] == Approx(-lame / (lame + 2 * G) * 2 * t).epsilon(1e-12));
    CHECK(uniaxial[2] == uniaxial[1]);
    // Hydrostatic tension beyond the cut-off: to (sigma_t, sigma_t, sigma_t).
    Vec3 pulled = Vec3::Constant(5 * t);
    cut.apply(pulled);
    for (int a = 0; a < 3; ++a)
      CHECK(pulled[a] == Approx(t).epsilon(1e-12));
  }
}

TEST_CASE("mohr_coulomb: particles return the same, in any frame, and keep their state",
          "[materials][plasticity]") {
  for (const Real psi : {0.0, 25.0}) {
    const ConstitutiveModel m(mohr_coulomb(10e3, 25, psi));
    const MohrCoulomb& mc = *m.as<MohrCoulomb>();
    CHECK(m.info().writes_pressure);
    CHECK(m.state_size() == 1);
    // The in-plane pair at several angles, sigma_zz major, intermediate and minor.
    for (const Real angle : {0.0, 0.3, 1.2, -0.7})
      for (const Real zz : {20e3, -60e3, -300e3}) {
        INFO("psi " << psi << ", angle " << angle << ", zz " << zz);
        OneParticle q = at_stress(m, 40e3, -250e3, angle, zz);
        Vec3 expected = sorted_principal(m, q);
        const auto o = mc.surface().apply(expected);
        REQUIRE(o.plastic);
        mc.update(q.view(), 0);
        const Vec3 got = sorted_principal(m, q);
        // The rotation to and from the principal frame rounds at 1e-16 of the stresses.
        for (int a = 0; a < 3; ++a)
          CHECK(got[a] == Approx(expected[a]).margin(1e-10 * 300e3));
        CHECK(q.plastic > 0);
        if (psi == 0 && o.active == 1) CHECK(q.shift == Approx(0).margin(1e-10 * 300e3));
        // Idempotent through the particle's arrays too.
        const OneParticle once = q;
        mc.update(q.view(), 0);
        CHECK(std::equal(q.tau, q.tau + 4, once.tau));
        CHECK(q.shift == once.shift);
        CHECK(q.plastic == once.plastic);
      }
  }
  // psi above phi is refused, by name.
  REQUIRE_THROWS_WITH(
      ConstitutiveModel(mohr_coulomb(10e3, 20, 30)),
      Catch::Contains("material 'm': dilatancy_angle 30") && Catch::Contains("friction_angle 20"));
}

TEST_CASE("mohr_coulomb: a plane-strain biaxial test reaches the closed-form limit",
          "[materials][plasticity]") {
  // Isochoric plane-strain shearing (d eps_xx = -d eps_yy = e, d eps_zz = 0) from 110 kPa of
  // in-plane confinement and sigma_zz = -105 kPa (inside Tresca's 2c = 20 kPa too). At the
  // limit sigma_zz is the intermediate stress (plane strain with b_2 = 0 keeps it so) and the
  // in-plane pair
  // lies on the Mohr-Coulomb line: (s1 - s3)/2 = c cos phi - (s1 + s3)/2 sin phi. With psi = 0
  // the flow is deviatoric in the plane and (s1 + s3)/2 stays at -110 kPa; with psi = phi the
  // soil dilates against the isochoric constraint and the confinement grows.
  constexpr Real c = 10e3;
  for (const Real phi : {0.0, 30.0})
    for (const Real psi : {0.0, phi}) {
      const ConstitutiveModel m(mohr_coulomb(c, phi, psi));
      const MohrCoulomb& mc = *m.as<MohrCoulomb>();
      const Real shear = m.shear_modulus();
      OneParticle q = at_stress(m, -110e3, -110e3, 0, -105e3);
      for (int step = 0; step < 3000; ++step) {
        const Real e = 2e-5;  // 2 G e = 0.5 kPa of deviator a step
        q.tau[0] += 2 * shear * e;
        q.tau[1] -= 2 * shear * e;
        mc.update(q.view(), 0);
      }
      INFO("phi " << phi << ", psi " << psi);
      const StressUpdate<2> s = q.view();
      const Real p = s.pressure(0, m.elastic());
      const Real s1 = q.tau[0] - p, s3 = q.tau[1] - p, zz = q.tau[3] - p;
      REQUIRE(q.tau[2] == 0);  // no in-plane shear: xx and yy are principal
      const Real radius = 0.5 * (s1 - s3), centre = 0.5 * (s1 + s3);
      const Real sin_phi = std::sin(phi * M_PI / 180), cos_phi = std::cos(phi * M_PI / 180);
      // The return puts the pair on the plane to round-off: 1e-10 of the stresses.
      CHECK(radius == Approx(c * cos_phi - centre * sin_phi).margin(1e-10 * 300e3));
      CHECK(zz < s1);
      CHECK(zz > s3);
      if (psi == 0) {
        CHECK(centre == Approx(-110e3).epsilon(1e-10));
      } else if (phi > 0) {
        CHECK(centre < -120e3);  // dilatancy against the constraint: more confinement
      }
      if (phi == 0) CHECK(radius == Approx(c).epsilon(1e-10));  // Tresca: (s1 - s3)/2 = c
    }
}

TEST_CASE("the plastic models' pressure law has the bulk modulus K at any density",
          "[materials][plasticity]") {
  // rho dp/drho = K at half, at and above rest density: a return that changes the volume by
  // d eps_v moves p by K d eps_v, and a dilated soil is as stiff in the step as in its return.
  // The linear law (mark, linear) keeps rho dp/drho = K rho / rho0 (the source's).
  for (const Material& material : {mohr_coulomb(10e3, 30, 30), drucker_prager(10e3, 30, 30)}) {
    const ConstitutiveModel m(material);
    const Real K = m.bulk_modulus(), rho0 = m.elastic().rest_density;
    CHECK(m.elastic().pressure(rho0, 0) == 0);
    for (const Real ratio : {0.3, 0.5, 1.0, 1.2}) {
      const Real rho = ratio * rho0, step = 1e-6 * rho;
      const Real slope =
          (m.elastic().pressure(rho + step, 0) - m.elastic().pressure(rho - step, 0)) / (2 * step);
      CHECK(rho * slope == Approx(K).epsilon(1e-8));  // central difference: 1e-12 relative
    }
  }
  const ConstitutiveModel mark(elastic("mark"));
  const Real rho0 = mark.elastic().rest_density;
  CHECK(mark.elastic().pressure(0.5 * rho0, 0) == Approx(-0.5 * mark.bulk_modulus()));
}

TEST_CASE("each pressure law's inverse gives its pressure back", "[materials]") {
  // density_for is what a prescribed or geostatic stress sets: the law must read the same p at
  // it, to 1e-12 relative (a few roundings of exp and log). The linear inverse under the
  // logarithmic law would read K ln(1 + p / K), 2.3 % low at the pit's deepest p / K = 0.046.
  for (const Material& material : {elastic("linear"), elastic("mark"), mohr_coulomb(10e3, 30, 0),
                                   drucker_prager(10e3, 30, 0)}) {
    const ConstitutiveModel m(material);
    INFO("model " << material.model);
    for (const Real ratio : {-0.2, -1e-3, 0.0, 1e-3, 0.046, 0.3}) {
      const Real p = ratio * m.bulk_modulus();
      CHECK(m.elastic().pressure(m.elastic().density_for(p), 0) ==
            Approx(p).epsilon(1e-12).margin(1e-12 * m.bulk_modulus()));
    }
  }
}

TEST_CASE("log1p_small: one step's ln(1 + x) to two ulps", "[materials]") {
  // The corrector and the predictor advance ln(rho / rho0) by log1p_small(dt rho' / rho),
  // |x| <= 0.1 (a step that changes the density by 10 % has already diverged). Two ulps of
  // std::log1p over that range, tiny arguments included; the series' first dropped term is
  // 1e-17 at 0.1, so a shorter series (one term fewer) fails by 25 ulps there.
  for (int k = -1000; k <= 1000; ++k)
    for (const Real scale : {0.1, 1e-4, 1e-9}) {
      const Real x = scale * k / 1000;
      const Real exact = std::log1p(x);
      INFO("x = " << x);
      CHECK(std::abs(log1p_small(x) - exact) <=
            2 * std::numeric_limits<Real>::epsilon() * std::abs(exact));
    }
}

TEST_CASE("plastic work along a loading path is never negative", "[materials][plasticity]") {
  // Strain increments of a path that shears, rotates its principal axes and changes volume,
  // applied as the step does (deviator by 2 G de, density by the volume change), then the
  // model's update. The work done on the particle minus the elastic energy it stores is the
  // energy the model dissipated: never negative, for both models, with and without dilatancy.
  const auto stored = [](const ConstitutiveModel& m, OneParticle& q) {
    const StressUpdate<2> s = q.view();
    const Real p = s.pressure(0, m.elastic());
    const Mat3 t = s.deviator(0);
    return p * p / (2 * m.bulk_modulus()) + t.squaredNorm() / (4 * m.shear_modulus());
  };
  const auto total = [](const ConstitutiveModel& m, OneParticle& q) {
    const StressUpdate<2> s = q.view();
    return Mat3(s.deviator(0) - s.pressure(0, m.elastic()) * Mat3::Identity());
  };
  for (const bool mc : {true, false})
    for (const Real psi : {0.0, 30.0}) {
      const ConstitutiveModel m(mc ? mohr_coulomb(10e3, 30, psi) : drucker_prager(10e3, 30, psi));
      OneParticle q = at_stress(m, -60e3, -60e3, 0, -60e3);
      const Real G = m.shear_modulus();
      const Real start = stored(m, q);
      Real work = 0;
      for (int step = 0; step < 4000; ++step) {
        const Real a = 1e-3 * step;  // the principal axes of the increment turn
        Mat3 de = Mat3::Zero();
        de(0, 0) = 2e-5 * std::cos(a), de(1, 1) = -2e-5 * std::cos(a);
        de(0, 1) = de(1, 0) = 2e-5 * std::sin(a);
        const Real volume = (step / 500) % 2 ? 1e-6 : -1e-6;  // compress, expand, ...
        de(0, 0) += volume / 2, de(1, 1) += volume / 2;
        const Mat3 before = total(m, q);
        const Mat3 dev = de - de.trace() / 3 * Mat3::Identity();
        q.tau[0] += 2 * G * dev(0, 0), q.tau[1] += 2 * G * dev(1, 1);
        q.tau[2] += 2 * G * dev(0, 1), q.tau[3] += 2 * G * dev(2, 2);
        q.density *= 1 - de.trace();
        if (mc)
          m.as<MohrCoulomb>()->update(q.view(), 0);
        else
          m.as<DruckerPrager>()->update(q.view(), 0);
        work += 0.5 * ((before + total(m, q)).cwiseProduct(de)).sum();
      }
      INFO((mc ? "mohr_coulomb" : "drucker_prager")
           << ", psi " << psi << ": work " << work << ", stored " << stored(m, q) - start);
      CHECK(q.plastic > 0.05);  // it flowed
      // Measured: 6516 of 6578 J/m^3 dissipated at psi = 0, 740 of 37826 at psi = 30 (the
      // rest stored as the confinement the dilatancy builds); drucker_prager 6192 and 808.
      // The trapezoidal work rounds at about 1e-6 of itself: 1e-3 leaves room, a return that
      // made energy would show as a sign.
      CHECK(work - (stored(m, q) - start) >= -1e-3 * work);
    }
}

namespace {

// c, phi falling from a peak to a residual strength over a plastic shear strain of 0.01.
Material softening(Material m, Real residual_c, Real residual_phi) {
  return m.set("residual_cohesion", residual_c)
      .set("residual_friction_angle", residual_phi)
      .set("softening_strain", 0.01);
}

// (s1 - s3)/2 at the Mohr-Coulomb limit of strength `s` for an in-plane centre (s1 + s3)/2.
Real mohr_coulomb_radius(const PlasticStrength& s, Real centre) {
  const Real phi = s.friction * M_PI / 180;
  return s.cohesion * std::cos(phi) - centre * std::sin(phi);
}

}  // namespace

TEST_CASE("mohr_coulomb with softening: a biaxial test peaks on the peak, ends on the residual",
          "[materials][plasticity]") {
  // The biaxial test above on a softening soil: the deviator climbs to the peak's closed-form
  // limit, falls as the plastic shear strain kappa grows, and stays on the residual's limit
  // once kappa passes the softening strain. Each plastic return lands on the surface of the
  // kappa its step started from (explicit softening), to 1e-10 of the stresses as above. The
  // residual at phi = 0 (Tresca) leaves the three Mohr-Coulomb planes' set singular: the
  // return must skip it. psi = 10 is held at the softened phi once phi falls below it.
  struct Case {
    Real residual_c, residual_phi, psi;
  };
  for (const Case k : {Case{2e3, 20, 0}, Case{5e3, 0, 0}, Case{2e3, 20, 10}, Case{0, 5, 10}}) {
    INFO("residual c " << k.residual_c << ", phi " << k.residual_phi << ", psi " << k.psi);
    const ConstitutiveModel m(
        softening(mohr_coulomb(10e3, 30, k.psi), k.residual_c, k.residual_phi));
    const MohrCoulomb& mc = *m.as<MohrCoulomb>();
    REQUIRE(mc.softening());
    const Softening& soft = *mc.softening();
    const Real shear = m.shear_modulus();
    OneParticle q = at_stress(m, -110e3, -110e3, 0, -105e3);
    Real peak = 0, worst = 0;
    bool monotone = true;
    for (int step = 0; step < 6000; ++step) {
      q.tau[0] += 2 * shear * 2e-5;  // 0.5 kPa of deviator a step
      q.tau[1] -= 2 * shear * 2e-5;
      const Real kappa = q.plastic;
      const PlasticStrength now = soft.at(kappa);
      mc.update(q.view(), 0);
      monotone = monotone && q.plastic >= kappa;
      if (q.plastic > kappa) {
        const auto surface = mc.surface().surface_at(now.cohesion, now.friction, now.dilatancy);
        worst = std::max(worst,
                         std::abs(mc.surface().worst_violation(sorted_principal(m, q), surface)));
      }
      peak = std::max(peak, 0.5 * (q.tau[0] - q.tau[1]));
    }
    CHECK(monotone);
    CHECK(worst < 1e-10);
    REQUIRE(q.plastic > soft.strain());
    const StressUpdate<2> s = q.view();
    const Real p = s.pressure(0, m.elastic());
    const Real radius = 0.5 * (q.tau[0] - q.tau[1]), centre = 0.5 * (q.tau[0] + q.tau[1]) - p;
    // The first return is at kappa = 0, onto the peak; with psi = 0 the centre stays at -110 kPa.
    if (k.psi == 0) {
      CHECK(peak == Approx(mohr_coulomb_radius(soft.peak(), -110e3)).margin(1e-10 * 300e3));
      CHECK(centre == Approx(-110e3).epsilon(1e-10));
    }
    CHECK(radius == Approx(mohr_coulomb_radius(soft.residual(), centre)).margin(1e-10 * 300e3));
    // It softened: at the same centre the residual's limit is well below the peak's. (With
    // psi > 0 the soil dilates against the constraint and the confinement climbs instead.)
    if (k.psi == 0) CHECK(radius < 0.8 * peak);
  }
}

TEST_CASE("softening: the strength falls linearly to the residual and stays there",
          "[materials][plasticity]") {
  const ConstitutiveModel m(softening(mohr_coulomb(10e3, 30, 10), 2e3, 6));
  const Softening& soft = *m.as<MohrCoulomb>()->softening();
  CHECK(soft.at(0).cohesion == 10e3);
  CHECK(soft.at(0.005).cohesion == Approx(6e3).epsilon(1e-14));
  CHECK(soft.at(0.005).friction == Approx(18).epsilon(1e-14));
  CHECK(soft.at(0.005).dilatancy == 10);  // below the softened phi: kept
  CHECK(soft.at(0.009).dilatancy == Approx(30 - 24 * 0.9).epsilon(1e-14));  // held at phi
  CHECK(soft.at(0.5).cohesion == 2e3);
  CHECK(soft.at(0.5).friction == 6);
  // Without residual keys there is none, and the model stays perfectly plastic.
  CHECK_FALSE(ConstitutiveModel(mohr_coulomb(10e3, 30, 0)).as<MohrCoulomb>()->softening());
  // Keys that do not make a softening are refused, naming the material and the key.
  REQUIRE_THROWS_WITH(ConstitutiveModel(softening(mohr_coulomb(10e3, 30, 0), 20e3, 20)),
                      "material 'm': residual_cohesion exceeds cohesion 10000 (softening only "
                      "lowers the strength)");
  REQUIRE_THROWS_WITH(ConstitutiveModel(softening(drucker_prager(10e3, 30), 2e3, 35)),
                      Catch::Contains("residual_friction_angle exceeds friction_angle 30"));
  REQUIRE_THROWS_WITH(ConstitutiveModel(mohr_coulomb(10e3, 30, 0).set("residual_cohesion", 1e3)),
                      Catch::Contains("need softening_strain"));
  REQUIRE_THROWS_WITH(ConstitutiveModel(mohr_coulomb(10e3, 30, 0).set("softening_strain", 0.1)),
                      Catch::Contains("nothing to soften"));
}

TEST_CASE("mohr_coulomb: a softened surface at the peak strength returns the same bits",
          "[materials][plasticity]") {
  // The surface a softening particle's return is made at is the material's own at kappa = 0:
  // the sets inverted on demand must give the return of the precomputed ones exactly.
  const ConstitutiveModel m(mohr_coulomb(10e3, 30, 10).set("tensile_strength", 2e3));
  const MohrCoulombReturn& r = m.as<MohrCoulomb>()->surface();
  const auto same = r.surface_at(10e3, 30, 10);
  int plastic = 0;
  for (Real a = -300e3; a <= 20e3; a += 7.3e3)
    for (Real b = a; b <= 20e3; b += 11.9e3)
      for (Real c = -300e3; c <= a; c += 13.1e3) {
        Vec3 one(b, a, c), other(b, a, c);  // sorted: b >= a >= c
        const auto o1 = r.apply(one);
        const auto o2 = r.apply(other, same);
        plastic += o1.plastic;
        CHECK(o1.plastic == o2.plastic);
        CHECK(o1.active == o2.active);
        CHECK((one.array() == other.array()).all());
      }
  CHECK(plastic > 100);
}

TEST_CASE("drucker_prager with softening: a biaxial test ends on the residual cone",
          "[materials][plasticity]") {
  // The Drucker-Prager biaxial test above, softening: the state after each plastic return is
  // on the cone of the kappa its step started from, and once kappa passes the softening
  // strain on the residual's, to 1e-10 of the limit (round-off).
  const ConstitutiveModel m(softening(drucker_prager(10e3, 30), 2e3, 20));
  const DruckerPrager& dp = *m.as<DruckerPrager>();
  const Softening& soft = *dp.softening();
  const Real p = 100e3, shear = m.shear_modulus();
  OneParticle q;
  q.density = m.elastic().density_for(p);
  q.tau[0] = q.tau[1] = -10e3, q.tau[3] = 20e3;
  Real peak = 0, worst = 0;
  const auto yield_at = [&](const DruckerPrager::Cone& cone) {
    const Real i1 = -3 * q.view().pressure(0, m.elastic());
    return (cone.alpha * i1 + std::sqrt(j2_of(q)) - cone.k_c) / cone.k_c;
  };
  for (int step = 0; step < 6000; ++step) {
    q.tau[0] += 2 * shear * 2e-5;
    q.tau[1] -= 2 * shear * 2e-5;
    const Real kappa = q.plastic;
    const auto cone = DruckerPrager::cone_of(soft.at(kappa));
    dp.update(q.view(), 0);
    if (q.plastic > kappa) worst = std::max(worst, std::abs(yield_at(cone)));
    peak = std::max(peak, std::sqrt(j2_of(q)));
  }
  CHECK(worst < 1e-10);
  REQUIRE(q.plastic > soft.strain());
  const auto residual = DruckerPrager::cone_of(soft.residual());
  CHECK(std::abs(yield_at(residual)) < 1e-10);
  // The peak's limit with s_zz not yet gone: at least k_c - 3 alpha p of the residual's.
  const Real residual_limit = residual.k_c + 3 * residual.alpha * p;
  CHECK(std::sqrt(j2_of(q)) == Approx(residual_limit).epsilon(1e-10));
  CHECK(peak > 1.3 * residual_limit);
}
