// What the scene's declarations become when it is built: every body with the layers its
// `surround` lays (as bodies of their own, named after the body and the side), and the
// materials with the walls' stiffness ratio applied. The parser uses the same expansion to
// check the layers against the domain and the other bodies, so the two cannot disagree.
#pragma once

#include <vector>

#include "engine/boundaries/boundary_layers.hpp"
#include "engine/scene/scene.hpp"
#include "engine/sim/ring_fill.hpp"

namespace iksph {

namespace detail {

constexpr const char* kSideNames[3][2] = {{"left", "right"}, {"front", "back"}, {"bottom", "top"}};

template <int D>
std::vector<SceneBody> surrounding_bodies(const SceneBody& body, double dx) {
  const SceneSurround& s = *body.surround;
  Box<D> box;
  for (int d = 0; d < D; ++d)
    box.lower[d] = body.box.lower[d], box.upper[d] = body.box.upper[d];
  std::vector<SceneBody> out;
  for (const auto& layer : layers_around_box<D>(box, dx, s.stress_layers, s.fixed_layers)) {
    SceneBody b;
    const bool stress = layer.role == Role::stress_boundary;
    const int axis_name = D == 2 && layer.axis == 1 ? 2 : layer.axis;
    b.name = body.name + ": " + (stress ? "stress " : "fixed ") + kSideNames[axis_name][layer.side];
    b.material = body.material;
    b.material_index = body.material_index;
    b.role = layer.role;
    for (int d = 0; d < D; ++d) {
      b.box.lower.push_back(layer.box.lower[d]);
      b.box.upper.push_back(layer.box.upper[d]);
    }
    b.velocity.assign(D, 0.0);
    if (stress || s.hold_fixed) b.stress = s.stress;  // fixed with a stress: it holds it
    out.push_back(b);
  }
  return out;
}

}  // namespace detail

// A body as it fills: itself, then the layers of its `surround`.
inline std::vector<SceneBody> with_surround(const SceneBody& body, int dimension, double spacing) {
  std::vector<SceneBody> out{body};
  out.back().surround.reset();
  if (!body.surround) return out;
  for (auto& layer : dimension == 2 ? detail::surrounding_bodies<2>(body, spacing)
                                    : detail::surrounding_bodies<3>(body, spacing))
    out.push_back(std::move(layer));
  return out;
}

// A rings body's rings as the fill lays them.
inline Rings to_rings(const SceneRings& r) {
  return Rings{Vec<2>(r.centre[0], r.centre[1]), r.inner_radius, r.outer_radius};
}

// The bodies as they fill: each body, then the layers of its `surround`.
inline std::vector<SceneBody> expanded_bodies(const Scene& scene) {
  std::vector<SceneBody> out;
  for (const auto& body : scene.bodies)
    for (auto& b : with_surround(body, scene.dimension, scene.spacing))
      out.push_back(std::move(b));
  return out;
}

// The materials as the simulation gets them: the walls' Young's modulus set to the stiffness
// ratio times the soil's (E_R / E_F of the source's stiffness study).
inline std::vector<Material> built_materials(const Scene& scene) {
  std::vector<Material> materials = scene.materials;
  if (!scene.walls) return materials;
  Real soil_modulus = 0;
  for (const auto& m : materials)
    if (m.name == scene.walls->soil) soil_modulus = m.youngs_modulus;
  for (auto& m : materials)
    if (m.name == scene.walls->material)
      m.youngs_modulus = scene.walls->stiffness_ratio * soil_modulus;
  return materials;
}

}  // namespace iksph
