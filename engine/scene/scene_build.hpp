// Turns a validated scene into particles and a Simulation of its dimension: the bodies with
// their surrounds' layers (scene_bodies.hpp), the materials with the walls' ratio applied.
#pragma once

#include "engine/boundaries/stress_state.hpp"
#include "engine/excavation/killing.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/scene_bodies.hpp"
#include "engine/scene/scene_parser.hpp"
#include "engine/sim/initial_conditions.hpp"
#include "engine/sim/lattice_fill.hpp"
#include "engine/sim/simulation.hpp"

namespace iksph {

template <int D>
Vec<D> to_vec(const std::vector<double>& v) {
  Vec<D> out;
  for (int d = 0; d < D; ++d)
    out[d] = v[d];
  return out;
}

template <int D>
Box<D> to_box(const SceneBox& b) {
  return Box<D>{to_vec<D>(b.lower), to_vec<D>(b.upper)};
}

template <int D>
std::vector<Rings> scene_rings(const std::vector<SceneBody>& bodies) {
  std::vector<Rings> out;
  if constexpr (D == 2)
    for (const auto& b : bodies)
      if (b.rings) out.push_back(to_rings(*b.rings));
  return out;
}

// A body's particles appended to the store: a box's lattice sites outside every rings body,
// or the rings.
template <int D>
void fill_body(ParticleStore<D>& store, const SceneBody& b, const Scene& scene,
               const std::vector<Rings>& rings) {
  const FillSpec<D> spec{b.material_index, b.role, scene.materials[b.material_index].density};
  if constexpr (D == 2) {
    if (b.rings) {
      fill_rings(store, to_rings(*b.rings), scene.spacing, spec);
      return;
    }
  }
  const auto outside_all = [&](const Vec<D>& x) {
    if constexpr (D == 2)
      for (const auto& r : rings)
        if (!outside_rings(r, x, scene.spacing)) return false;
    return true;
  };
  fill_box_if(store, to_box<D>(b.box), scene.spacing, spec, outside_all, scene.lattice);
}

// The particles of the bodies as they fill (scene_bodies.hpp), and where each body's end.
template <int D>
struct FilledBodies {
  ParticleStore<D> store;
  std::vector<Index> body_end;  // one past each expanded body's last particle
};

template <int D>
FilledBodies<D> fill_bodies(const Scene& scene) {
  FilledBodies<D> out;
  ParticleStore<D>& store = out.store;
  store.reserve(static_cast<Index>(estimated_particle_count(scene)));
  const std::vector<SceneBody> bodies = expanded_bodies(scene);
  const std::vector<Rings> rings = scene_rings<D>(bodies);
  bool rollers = false;
  for (const auto& b : bodies)
    rollers = rollers || !b.fixed_axes.empty();
  if (rollers) store.enable(Field::fixed_axes);
  const bool reactions = scene.effects.has(Effect::reactions);
  if (reactions) store.enable(Field::reaction_group);
  Index reporting = 0;
  for (const auto& b : bodies) {
    const Index first = store.size();
    fill_body(store, b, scene, rings);
    out.body_end.push_back(store.size());
    Index axes = 0;
    for (int a : b.fixed_axes)
      axes |= Index{1} << a;
    for (Index i = first; i < store.size(); ++i) {
      for (int d = 0; d < D; ++d)
        store.real(Field::velocity, d)[i] = b.velocity[d];
      if (b.cantilever_mode) {
        const auto& mode = *b.cantilever_mode;
        const Real s = store.position_of(i)[0] - mode.root;
        if (s > 0 && s <= mode.length)
          store.real(Field::velocity, 1)[i] += mode.tip_speed * cantilever_mode(s, mode.length);
      }
      if (rollers) store.integer(Field::fixed_axes)[i] = axes;
      if (reactions) store.integer(Field::reaction_group)[i] = b.report_force ? reporting : -1;
    }
    if (b.report_force) ++reporting;
  }
  if constexpr (D == 2)
    if (!rings.empty()) relax_ring_seams(store, rings, scene.spacing, scene.smoothing_ratio);
  return out;
}

template <int D>
ParticleStore<D> build_particles(const Scene& scene) {
  return fill_bodies<D>(scene).store;
}

// Groups the particles into the scene's excavation parts; a part that takes no particle is
// an error, since its stage would silently excavate nothing.
template <int D>
void assign_parts(ParticleStore<D>& store, const Scene& scene) {
  if (scene.excavation.empty()) return;
  std::vector<Region<D>> regions;
  for (const auto& e : scene.excavation) {
    Region<D> r;
    if constexpr (D == 2) {
      for (const auto& v : e.polygon)
        r.vertices.push_back(Vec<2>(v[0], v[1]));
    } else {
      r.box = to_box<3>(e.box);
    }
    regions.push_back(r);
  }
  const auto taken =
      assign_excavation_parts<D>(store, regions, scene.spacing,
                                 KillingParameters{static_cast<Real>(scene.search_spacing),
                                                   static_cast<Real>(scene.search_radius)});
  for (std::size_t k = 0; k < taken.size(); ++k)
    if (taken[k] == 0)
      throw InputError(
          scene.source + ": excavation part '" + scene.excavation[k].name +
          "' takes no particle (it lies outside every soil body, or under earlier parts)");
}

// A part's release schedule; its vertical extent is its region's (the last axis).
inline ReleaseSchedule release_schedule(const SceneExcavation& e, int dimension) {
  ReleaseSchedule r{e.release, e.release_time, e.slices,
                    e.box.upper.empty() ? 0 : e.box.upper.back(),
                    e.box.lower.empty() ? 0 : e.box.lower.back()};
  if (dimension == 2 && !e.polygon.empty()) {
    r.top = r.bottom = e.polygon.front()[1];
    for (const auto& v : e.polygon) {
      r.top = std::max(r.top, v[1]);
      r.bottom = std::min(r.bottom, v[1]);
    }
  }
  return r;
}

// The vertical axis is the last: y in 2D, z in 3D.
template <int D>
Mat3 scene_geostatic_stress(const Scene& scene, const Material& m, Real height) {
  const SceneGeostatic& g = *scene.geostatic;
  const Real k0 = g.k0 >= 0 ? g.k0 : m.poisson_ratio / (1 - m.poisson_ratio);
  return geostatic_stress<D>(g.surface - height, g.density, std::abs(scene.gravity[D - 1]), k0,
                             m.poisson_ratio);
}

// The geostatic initial state of every particle, and the prescribed stress of stress bodies.
template <int D>
void apply_initial_stress(ParticleStore<D>& store, const Scene& scene,
                          const std::vector<Index>& body_end) {
  constexpr int ND = component_count(FieldShape::deviatoric, D);
  const bool boundaries = scene.effects.has(Effect::stress_boundary);
  if (!scene.geostatic && !boundaries) return;
  store.enable(Field::deviatoric_stress);
  if (boundaries) store.enable(Field::prescribed_stress);
  const std::vector<Material> materials = built_materials(scene);
  std::vector<ConstitutiveModel> models(materials.begin(), materials.end());
  const std::vector<SceneBody> bodies = expanded_bodies(scene);
  for (std::size_t body = 0; body < bodies.size(); ++body) {
    const SceneBody& b = bodies[body];
    const Material& m = materials[b.material_index];
    for (Index i = body == 0 ? 0 : body_end[body - 1]; i < body_end[body]; ++i) {
      const Real height = store.position_of(i)[D - 1];
      Real tau[ND];
      if (scene.geostatic && scene.geostatic->initial) {
        Real rho = 0;
        write_total_stress<D>(scene_geostatic_stress<D>(scene, m, height), models[b.material_index],
                              rho, tau);
        store.real(Field::density)[i] = rho;
        for (int k = 0; k < ND; ++k)
          store.real(Field::deviatoric_stress, k)[i] = tau[k];
      }
      if (b.stress && b.role == Role::fixed) {
        if (!store.has(Field::holds_stress)) store.enable(Field::holds_stress);
        store.integer(Field::holds_stress)[i] = 1;
      }
      if (b.stress) {
        const Mat3 sigma = b.stress->geostatic ? scene_geostatic_stress<D>(scene, m, height)
                           : !b.stress->sigma.empty()
                               ? stress_from_components<D>(b.stress->sigma, m.poisson_ratio)
                               : confining_stress(b.stress->pressure);
        store_deviatoric<D>(sigma, tau);
        for (int k = 0; k < ND; ++k)
          store.real(Field::prescribed_stress, k)[i] = tau[k];
      }
    }
  }
}

template <int D>
PhysicsParameters<D> build_parameters(const Scene& scene) {
  PhysicsParameters<D> p;
  p.dx = scene.spacing;
  p.h_ratio = scene.smoothing_ratio;
  p.gravity = to_vec<D>(scene.gravity);
  p.coupling = scene.coupling;
  p.formulation = scene.formulation;
  p.modules = scene.module_values;
  p.time_step = scene.time_step;
  p.checks = scene.checks;
  return p;
}

template <int D>
Simulation<D> build_simulation(const Scene& scene) {
  auto [store, body_end] = fill_bodies<D>(scene);
  apply_initial_stress(store, scene, body_end);
  assign_parts(store, scene);
  Simulation<D> sim(std::move(store), built_materials(scene), scene.effects,
                    build_parameters<D>(scene), to_box<D>(scene.domain));
  std::vector<CrackOf<D>> cracks;
  for (const auto& c : scene.cracks) {
    if constexpr (D == 2) {
      cracks.push_back({Vec<2>(c[0][0], c[0][1]), Vec<2>(c[1][0], c[1][1])});
    } else {
      std::vector<Vec<3>> vertices;
      for (const auto& v : c)
        vertices.emplace_back(v[0], v[1], v[2]);
      cracks.push_back(make_crack_polygon(std::move(vertices)));
    }
  }
  if (!cracks.empty()) sim.set_cracks(std::move(cracks));
  return sim;
}

}  // namespace iksph
