// Reads a scene against the declarations of its keys (the skeleton's in scene_keys.hpp, the
// modules' beside their code, the material models' in theirs) and checks what the keys say
// together: names that refer to each other, geometry inside the domain, bodies that do not
// overlap, effects that data needs. Every mistake is collected; the scene is refused with all
// of them at once. A check that needs a value read with a mistake is skipped, so one mistake
// is reported once and not again through what depends on it.
#include "engine/scene/scene_parser.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/cracks/crack_filter.hpp"
#include "engine/materials/model_registry.hpp"
#include "engine/scene/key_table.hpp"
#include "engine/scene/scene_bodies.hpp"
#include "engine/scene/scene_text.hpp"
#include "engine/scene/scene_warnings.hpp"
#include "engine/scene/scene_writer.hpp"
#include "engine/scene/toml_reader.hpp"

namespace iksph {

namespace {

// The key of a table by name; the declarations are the only place a key's details live.
const KeySpec& key(KeySpecs group, std::string_view name) {
  if (const KeySpec* k = find_key(group, name)) return *k;
  throw InternalError("no declaration of key '" + std::string(name) + "'");
}

bool inside(const SceneBox& inner, const SceneBox& outer) {
  for (std::size_t d = 0; d < inner.lower.size(); ++d)
    if (inner.lower[d] < outer.lower[d] - 1e-12 || inner.upper[d] > outer.upper[d] + 1e-12)
      return false;
  return true;
}

bool holds_shared_site(const SceneBox& box, double dx) {
  for (std::size_t d = 0; d < box.lower.size(); ++d)
    if (first_shared_site(box.upper[d], dx) <= first_shared_site(box.lower[d], dx)) return false;
  return true;
}

bool overlap(const SceneBox& a, const SceneBox& b, double tolerance) {
  for (std::size_t d = 0; d < a.lower.size(); ++d)
    if (a.upper[d] <= b.lower[d] + tolerance || b.upper[d] <= a.lower[d] + tolerance) return false;
  return true;
}

// Counts the mistakes made since it was made: a check that needs what was read skips when any.
class Clean {
 public:
  explicit Clean(const SceneErrors& errors) : errors_(errors), before_(errors.size()) {}
  bool operator()() const { return errors_.size() == before_; }

 private:
  const SceneErrors& errors_;
  std::size_t before_;
};

SceneBox read_box(const TomlReader& r, const KeySpec& k, int dim) {
  auto [lower, upper] = r.box(k, dim);
  return SceneBox{std::move(lower), std::move(upper)};
}

// The plastic models' checks that span keys (psi against phi, the residual strength against
// the peak), made here so that the message names the key's line.
void check_across_keys(const TomlReader& r, const Material& m, const ModelInfo& model) {
  if (declares(model.keys, "dilatancy_angle") && r.has("dilatancy_angle") &&
      m.parameter("dilatancy_angle", 0) > m.parameter("friction_angle", 0))
    r.fail("dilatancy_angle", "exceeds friction_angle (a soil dilates at most as much as it rubs)");
  if (!declares(model.keys, "softening_strain")) return;
  if (const auto p = Softening::problem(m); p && r.has(p->key)) r.fail(p->key, p->message);
}

Material read_material(const TomlReader& r) {
  Material m;
  m.name = r.string(key(kMaterialKeys, "name"));
  m.model = r.string(key(kMaterialKeys, "model"));
  m.density = r.number(key(kMaterialKeys, "density"));
  const ModelInfo* model = find_model(m.model);
  if (!model) {
    if (r.has("model")) r.fail("model", "must be one of: " + model_names());
    return m;
  }
  for (const KeySpec& k : model->keys) {
    if (k.optional() && !r.has(k)) continue;
    const double v = r.number(k);
    if (k.name == "youngs_modulus") {
      m.youngs_modulus = v;
    } else if (k.name == "poisson_ratio") {
      m.poisson_ratio = v;
    } else {
      m.set(std::string(k.name), v);
    }
  }
  // A key of another model is named as such; anything else is unknown.
  for (const std::string& name : r.keys()) {
    if (declares(kMaterialKeys, name) || declares(model->keys, name)) continue;
    std::string owner;
    for (const ModelInfo& other : MaterialModels::infos)
      if (owner.empty() && declares(other.keys, name)) owner = other.name;
    if (!owner.empty())
      r.fail(name, "is a key of model '" + owner + "', not of '" + m.model +
                       "' (its keys: " + key_names(model->keys) + ")");
    else
      r.fail(name, "unknown key; known here: " + key_names(kMaterialKeys) + ", " +
                       key_names(model->keys));
  }
  check_across_keys(r, m, *model);
  return m;
}

SceneStress read_stress(const TomlReader& owner, const TomlReader& st, KeySpecs keys,
                        const Scene& scene, std::string_view name) {
  SceneStress stress;
  stress.geostatic = st.boolean(key(keys, "geostatic"));
  if (st.has("pressure")) stress.pressure = st.number(key(keys, "pressure"));
  if (st.has("sigma")) stress.sigma = st.vector(key(keys, "sigma"), scene.dimension == 2 ? 3 : 6);
  if (int(stress.geostatic) + int(st.has("pressure")) + int(st.has("sigma")) != 1)
    owner.fail(name,
               "give one of pressure = P (Pa, compression positive), geostatic = true or sigma = "
               "[xx, yy, xy] (Pa, tension positive; [xx, yy, zz, xy, yz, zx] in 3D)");
  if (stress.geostatic && !scene.geostatic)
    owner.fail(name, "geostatic = true needs the scene's [geostatic] table");
  return stress;
}

std::optional<SceneSurround> read_surround(const TomlReader& r, const Scene& scene, Role role) {
  const KeySpecs keys = keys_of("bodies.surround");
  if (!r.has("surround")) return std::nullopt;
  const TomlReader t = r.table(key(kStressBoundaryKeys, "surround"));
  if (role != Role::solid && role != Role::wall)
    r.fail("surround", "lays boundary layers around a solid or wall body only");
  SceneSurround s;
  s.stress_layers = static_cast<int>(t.integer(key(keys, "stress_layers")));
  s.fixed_layers = static_cast<int>(t.integer(key(keys, "fixed_layers")));
  s.stress = read_stress(r, t, keys, scene, "surround");
  s.hold_fixed = t.boolean(key(keys, "hold_fixed"));
  t.reject_unknown_keys({keys});
  return s;
}

std::optional<CantileverMode> read_cantilever_mode(const TomlReader& r) {
  if (!r.has("cantilever_mode")) return std::nullopt;
  const KeySpecs keys = keys_of("bodies.cantilever_mode");
  const TomlReader t = r.table(key(kBodyKeys, "cantilever_mode"));
  CantileverMode c;
  c.root = t.number(key(keys, "root"));
  c.length = t.number(key(keys, "length"));
  c.tip_speed = t.number(key(keys, "tip_speed"));
  t.reject_unknown_keys({keys});
  return c;
}

// A rings body's rings, and its bounding box for the domain's check.
std::optional<SceneRings> read_rings(const TomlReader& r, const Scene& scene, SceneBox& bounds) {
  const KeySpecs keys = keys_of("bodies.rings");
  if (!r.has("rings")) return std::nullopt;
  const TomlReader t = r.table(key(kBodyKeys, "rings"));
  const Clean clean(r.errors());
  if (scene.dimension != 2) r.fail("rings", "are 2D bodies (a 3D body is a box)");
  if (r.has("box")) r.fail("box", "and 'rings' are two shapes: give one");
  SceneRings rings;
  rings.centre = t.vector(key(keys, "centre"), 2);
  rings.inner_radius = t.number(key(keys, "inner_radius"));
  rings.outer_radius = t.number(key(keys, "outer_radius"));
  t.reject_unknown_keys({keys});
  if (!clean()) return rings;
  if (!(rings.outer_radius - rings.inner_radius >= (1 - 1e-9) * scene.spacing))
    t.fail("outer_radius",
           "lays no ring: it must lie at least one spacing (scene.spacing) "
           "beyond inner_radius");
  for (int d = 0; d < 2; ++d) {
    bounds.lower.push_back(rings.centre[d] - rings.outer_radius);
    bounds.upper.push_back(rings.centre[d] + rings.outer_radius);
  }
  return rings;
}

Role role_from(const std::string& name) {
  for (Role r : {Role::wall, Role::fixed, Role::stress_boundary})
    if (name == role_name(r)) return r;
  return Role::solid;
}

SceneBody read_body(const TomlReader& r, const Scene& scene) {
  const KeySpecs body_keys = keys_of("bodies");
  const KeySpecs stress_keys = keys_of("bodies.stress");
  SceneBody b;
  const int dim = scene.dimension;
  b.name = r.string(key(body_keys, "name"));
  b.material = r.string(key(body_keys, "material"));
  b.material_index = -1;
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    if (scene.materials[k].name == b.material) b.material_index = static_cast<int>(k);
  if (b.material_index < 0 && r.has("material") && !b.material.empty())
    r.fail("material", "names no material of the scene");
  b.role = role_from(r.string(key(body_keys, "role")));
  const Clean box_clean(r.errors());
  if (r.has("rings")) {
    b.rings = read_rings(r, scene, b.box);
    if (box_clean() && !inside(b.box, scene.domain))
      r.fail("rings", "reach outside the scene's domain");
    if (r.has("surround")) r.fail("surround", "lays layers around a box; this body is rings");
  } else {
    if (!r.has("box")) r.fail_here("missing required key '" + r.path() + ".box'");
    b.box = read_box(r, key(body_keys, "box"), dim);
    if (box_clean() && !inside(b.box, scene.domain))
      r.fail("box", "lies (partly) outside the scene's domain");
  }
  b.velocity = r.vector(key(body_keys, "velocity"), dim);
  static const char* const axes[] = {"x", "y", "z"};
  for (const auto& axis : r.strings(key(body_keys, "fixed_axes"))) {
    const auto it = std::find(axes, axes + dim, axis);
    if (it == axes + dim) {
      r.fail("fixed_axes", "axes are x, y" + std::string(dim == 3 ? ", z" : ""));
      break;
    }
    b.fixed_axes.push_back(static_cast<int>(it - axes));
  }
  if (r.has("stress")) {
    if (b.role != Role::stress_boundary)
      r.fail("stress", "is for bodies of role 'stress_boundary'");
    const TomlReader st = r.table(key(body_keys, "stress"));
    b.stress = read_stress(r, st, stress_keys, scene, "stress");
    st.reject_unknown_keys({stress_keys});
  } else if (b.role == Role::stress_boundary) {
    r.fail_here("a stress_boundary body needs 'stress'");
  }
  b.report_force = r.boolean(key(kReactionKeys, "report_force"));
  if (b.report_force && b.name.find_first_of(",\"\n") != std::string::npos)
    r.fail("report_force",
           "names history.csv columns after the body: its name may not "
           "hold a comma, a quote or a line break");
  b.cantilever_mode = read_cantilever_mode(r);
  if (!b.rings) b.surround = read_surround(r, scene, b.role);
  r.reject_unknown_keys({body_keys});
  return b;
}

SceneStage read_stage(const TomlReader& r) {
  SceneStage s;
  s.name = r.string(key(kStageKeys, "name"));
  if (r.has("steps")) s.steps = r.integer(key(kStageKeys, "steps"));
  if (r.has("time")) s.duration = r.number(key(kStageKeys, "time"));
  if (r.has("equilibrium")) s.equilibrium = r.number(key(kStageKeys, "equilibrium"));
  s.max_steps = r.integer(key(kStageKeys, "max_steps"));
  s.damping = r.boolean(key(kStageKeys, "damping"));
  const int ends =
      (r.has("steps") ? 1 : 0) + (r.has("time") ? 1 : 0) + (r.has("equilibrium") ? 1 : 0);
  if (ends != 1) r.fail_here("a stage ends by exactly one of 'steps', 'time' or 'equilibrium'");
  s.excavate = r.strings(key(kStageKeys, "excavate"));
  r.reject_unknown_keys({kStageKeys});
  return s;
}

SceneExcavation read_excavation(const TomlReader& r, const Scene& scene) {
  const KeySpecs keys = keys_of("excavation");
  SceneExcavation e;
  e.name = r.string(key(keys, "name"));
  const Clean clean(r.errors());
  if (scene.dimension == 2) {
    if (!r.has("polygon")) r.fail_here("missing required key '" + r.path() + ".polygon'");
    e.polygon = r.points(key(keys, "polygon"), 2);
    if (clean() && e.polygon.size() < 3) r.fail("polygon", "needs at least 3 vertices");
    if (clean()) {
      SceneBox bounds{e.polygon[0], e.polygon[0]};
      for (const auto& v : e.polygon)
        for (int d = 0; d < 2; ++d) {
          bounds.lower[d] = std::min(bounds.lower[d], v[d]);
          bounds.upper[d] = std::max(bounds.upper[d], v[d]);
        }
      if (!inside(bounds, scene.domain))
        r.fail("polygon", "lies (partly) outside the scene's domain");
    }
    if (r.has("box")) r.fail("box", "is for 3D parts; a 2D part is a polygon");
  } else {
    if (!r.has("box")) r.fail_here("missing required key '" + r.path() + ".box'");
    e.box = read_box(r, key(keys, "box"), 3);
    if (clean() && !inside(e.box, scene.domain))
      r.fail("box", "lies (partly) outside the scene's domain");
    if (r.has("polygon")) r.fail("polygon", "is for 2D parts; a 3D part is a box");
  }
  const Clean release_read(r.errors());
  e.release = release_from(r.string(key(keys, "release")));
  if (!release_read()) return e;
  e.slices = r.integer(key(keys, "slices"));
  if (r.has("release_time")) e.release_time = r.number(key(keys, "release_time"));
  if (e.release != Release::sudden && !r.has("release_time"))
    r.fail_here("a `" + r.string(key(keys, "release")) + "` release needs 'release_time' (s)");
  r.reject_unknown_keys({keys});
  return e;
}

std::vector<std::vector<double>> read_crack(const TomlReader& c, const Scene& scene) {
  const KeySpecs keys = keys_of("cracks");
  const Clean clean(c.errors());
  std::vector<std::vector<double>> crack;
  if (scene.dimension == 2) {
    for (const char* end : {"from", "to"})
      if (!c.has(end)) c.fail_here("missing required key '" + c.path() + "." + end + "'");
    crack = {c.vector(key(keys, "from"), 2), c.vector(key(keys, "to"), 2)};
    if (clean() && crack[0] == crack[1]) c.fail("to", "must differ from 'from'");
    if (clean())
      for (const auto& end : crack)
        if (!inside(SceneBox{end, end}, scene.domain)) {
          c.fail("from", "the crack leaves the domain");
          break;
        }
  } else {
    if (!c.has("polygon")) c.fail_here("missing required key '" + c.path() + ".polygon'");
    crack = c.points(key(keys, "polygon"), 3);
    std::vector<Vec<3>> vertices;
    for (const auto& v : crack) {
      if (!inside(SceneBox{v, v}, scene.domain)) {
        c.fail("polygon", "the crack leaves the domain");
        break;
      }
      vertices.emplace_back(v[0], v[1], v[2]);
    }
    if (clean()) {
      try {
        (void)make_crack_polygon(vertices);
      } catch (const InputError& e) {
        c.fail("polygon", e.what());
      }
    }
  }
  c.reject_unknown_keys({keys});
  return crack;
}

// Every numeric key the modules declare in a [physics] table, into scene.module_values; the
// nested tables (physics.viscosity, ...) the same way.
void read_module_numbers(const TomlReader& r, const std::string& table, Scene& scene) {
  const KeySpecs keys = keys_of(table);
  for (const KeySpec& k : keys) {
    if (k.kind == KeyKind::number) {
      scene.module_values.set(k, static_cast<Real>(r.number(k)));
    } else if (k.kind == KeyKind::integer) {
      scene.module_values.set(k, static_cast<Real>(r.integer(k)));
    } else if (k.kind == KeyKind::table) {
      const TomlReader nested = r.table(k);
      read_module_numbers(nested, table + "." + std::string(k.name), scene);
      nested.reject_unknown_keys({keys_of(table + "." + std::string(k.name))});
    }
  }
}

void read_physics(const TomlReader& r, Scene& scene) {
  const KeySpecs keys = keys_of("physics");
  scene.gravity = r.vector(key(keys, "gravity"), scene.dimension);
  scene.coupling =
      r.string(key(keys, "coupling")) == "pairwise" ? Coupling::pairwise : Coupling::paper;
  scene.formulation = r.string(key(keys, "formulation")) == "corrected" ? Formulation::corrected
                                                                        : Formulation::paper;
  read_module_numbers(r, "physics", scene);
  r.reject_unknown_keys({keys});
}

void read_time_step(const TomlReader& r, Scene& scene) {
  auto& ts = scene.time_step;
  ts.cfl = r.number(key(kTimeStepKeys, "cfl"));
  ts.force = r.number(key(kTimeStepKeys, "force"));
  ts.fixed = r.number(key(kTimeStepKeys, "fixed"));
  ts.collapse_fraction = r.number(key(kTimeStepKeys, "collapse_fraction"));
  r.reject_unknown_keys({kTimeStepKeys});
}

void read_checks(const TomlReader& r, Scene& scene) {
  auto& c = scene.checks;
  c.max_move = r.number(key(kCheckKeys, "max_move"));
  c.overlap_fraction = r.number(key(kCheckKeys, "overlap_fraction"));
  c.overlap_every = static_cast<int>(r.integer(key(kCheckKeys, "overlap_every")));
  r.reject_unknown_keys({kCheckKeys});
}

void read_output(const TomlReader& r, Scene& scene) {
  scene.output.frame_every = r.integer(key(kOutputKeys, "frame_every"));
  scene.output.history_every = r.integer(key(kOutputKeys, "history_every"));
  r.reject_unknown_keys({kOutputKeys});
}

// Memory the particle arrays will take, against what the machine has: refused before any
// allocation. About 60 arrays of 8 bytes each at most.
void check_size(const Scene& scene, const TomlReader& meta) {
  const long count = estimated_particle_count(scene);
  const double bytes = static_cast<double>(count) * 60 * 8;
  const double available =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (bytes > 0.8 * available) {
    std::ostringstream msg;
    msg << "the bodies would hold " << count << " particles, about " << bytes / 1e9
        << " GB, more than this machine's " << available / 1e9 << " GB allow";
    meta.fail("spacing", msg.str());
  }
}

void read_meta(const TomlReader& meta, Scene& scene) {
  scene.name = meta.string(key(kSceneKeys, "name"));
  scene.dimension = static_cast<int>(meta.integer(key(kSceneKeys, "dimension")));
  scene.spacing = meta.number(key(kSceneKeys, "spacing"));
  scene.smoothing_ratio = meta.number(key(kSceneKeys, "smoothing_ratio"));
  scene.lattice =
      meta.string(key(kSceneKeys, "lattice")) == "shared" ? Lattice::shared : Lattice::bodies;
  if (scene.dimension != 2 && scene.dimension != 3) return;  // the rest depends on it
  scene.domain = read_box(meta, key(kSceneKeys, "domain"), scene.dimension);
  for (const auto& name : meta.strings(key(kSceneKeys, "effects"))) {
    // Several materials and excavation parts once needed an effect each; they need none now.
    if (name == "multi_material") continue;
    try {
      scene.effects.on(effect_from_name(name));
    } catch (const InputError& e) {
      meta.fail("effects", e.what());
    }
  }
  meta.reject_unknown_keys({kSceneKeys});
}

void read_materials(const TomlReader& root, Scene& scene) {
  const auto tables = root.tables(key(kRootKeys, "materials"));
  for (const auto& m : tables)
    scene.materials.push_back(read_material(m));
  for (std::size_t a = 0; a < scene.materials.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (scene.materials[a].name == scene.materials[b].name)
        tables[a].fail("name", "is used by another material");
}

void read_walls(const TomlReader& root, Scene& scene) {
  if (!root.has("walls")) return;
  const TomlReader w = root.table(key(kRootKeys, "walls"));
  SceneWalls walls;
  walls.material = w.string(key(kWallKeys, "material"));
  walls.soil = w.string(key(kWallKeys, "soil"));
  walls.stiffness_ratio = w.number(key(kWallKeys, "stiffness_ratio"));
  for (const auto& named : {std::pair{walls.soil, "soil"}, {walls.material, "material"}}) {
    const std::string& name = named.first;
    if (w.has(named.second) && std::none_of(scene.materials.begin(), scene.materials.end(),
                                            [&](const Material& m) { return m.name == name; }))
      w.fail(named.second, "names no material of the scene");
  }
  w.reject_unknown_keys({kWallKeys});
  scene.walls = walls;
}

void read_geostatic(const TomlReader& root, Scene& scene) {
  if (!root.has("geostatic")) return;
  const TomlReader g = root.table(key(kRootKeys, "geostatic"));
  SceneGeostatic geo;
  geo.surface = g.number(key(kGeostaticKeys, "surface"));
  geo.density = g.number(key(kGeostaticKeys, "density"));
  if (g.has("k0")) geo.k0 = g.number(key(kGeostaticKeys, "k0"));
  geo.initial = g.boolean(key(kGeostaticKeys, "initial"));
  geo.balance = g.boolean(key(kGeostaticKeys, "balance"));
  geo.balance_tolerance = g.number(key(kGeostaticKeys, "balance_tolerance"));
  if (geo.balance && !scene.effects.has(Effect::damping))
    g.fail("balance", "the balanced start is a damped relaxation: it needs the effect 'damping'");
  g.reject_unknown_keys({kGeostaticKeys});
  scene.geostatic = geo;
}

void read_safety(const TomlReader& root, Scene& scene) {
  if (!root.has("safety")) return;
  const TomlReader t = root.table(key(kRootKeys, "safety"));
  SceneSafety safety;
  safety.materials = t.strings(key(kSafetyKeys, "materials"));
  for (const auto& name : safety.materials)
    if (std::none_of(scene.materials.begin(), scene.materials.end(),
                     [&](const Material& m) { return m.name == name; }))
      t.fail("materials", "names material '" + name + "', which the scene does not define");
  if (t.has("control")) safety.control = t.vector(key(kSafetyKeys, "control"), scene.dimension);
  if (t.has("displacement_limit"))
    safety.displacement_limit = t.number(key(kSafetyKeys, "displacement_limit"));
  safety.equilibrium = t.number(key(kSafetyKeys, "equilibrium"));
  if (t.has("time_limit")) safety.time_limit = t.number(key(kSafetyKeys, "time_limit"));
  t.reject_unknown_keys({kSafetyKeys});
  scene.safety = safety;
}

// A rings body takes the place of its host's sites within its edge: the disc to the edge lies
// within one solid box body of the rings' material and meets no other body, so that no
// layer, wall or other soil is silently replaced and no ring is laid in empty space.
void check_rings_host(const TomlReader& t, const std::vector<SceneBody>& filled, std::size_t a,
                      double dx) {
  const SceneBody& body = filled[a];
  const SceneRings& r = *body.rings;
  const double edge = rings_edge(to_rings(r), dx);
  const SceneBox disc{{r.centre[0] - edge, r.centre[1] - edge},
                      {r.centre[0] + edge, r.centre[1] + edge}};
  if (body.role != Role::solid) t.fail("role", "a rings body is solid");
  std::vector<std::string> hosts, reached, others;
  for (std::size_t b = 0; b < filled.size(); ++b) {
    if (b == a) continue;
    if (const auto& q = filled[b].rings) {
      if (std::hypot(r.centre[0] - q->centre[0], r.centre[1] - q->centre[1]) <
          edge + rings_edge(to_rings(*q), dx))
        others.push_back(filled[b].name);
      continue;
    }
    if (!overlap(disc, filled[b].box, 1e-9 * dx)) continue;
    const bool same_soil =
        filled[b].role == Role::solid && filled[b].material_index == body.material_index;
    if (!same_soil)
      others.push_back(filled[b].name);
    else if (inside(disc, filled[b].box))
      hosts.push_back(filled[b].name);
    else
      reached.push_back(filled[b].name);
  }
  const std::string rule = "': rings lie within one solid box body of their material";
  const std::string what =
      "'" + body.name + "' (to its edge at r = " + detail::format_number(edge) + " m) ";
  if (!others.empty())
    t.fail("rings", what + "overlaps body '" + others.front() + rule);
  else if (!reached.empty())
    t.fail("rings", what + "reaches past body '" + reached.front() + rule);
  else if (hosts.size() != 1)
    t.fail("rings", what +
                        "lies within no solid box body of its material: rings take the "
                        "place of a box body's sites");
}

void read_bodies(const TomlReader& root, Scene& scene) {
  const auto tables = root.tables(key(kRootKeys, "bodies"));
  std::vector<bool> clean;
  for (const auto& t : tables) {
    const Clean body_clean(root.errors());
    scene.bodies.push_back(read_body(t, scene));
    clean.push_back(body_clean());
  }
  // The bodies as they fill (with their surrounds' layers), against the domain and each other.
  std::vector<SceneBody> filled;
  std::vector<std::size_t> table_of;
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    if (!clean[k]) continue;
    for (auto& b : with_surround(scene.bodies[k], scene.dimension, scene.spacing)) {
      if (b.name != scene.bodies[k].name && !inside(b.box, scene.domain))
        tables[k].fail("surround",
                       "the layers ('" + b.name + "') reach outside the scene's domain");
      filled.push_back(std::move(b));
      table_of.push_back(k);
    }
  }
  if (scene.lattice == Lattice::shared)
    for (std::size_t a = 0; a < filled.size(); ++a)
      if (!filled[a].rings && !holds_shared_site(filled[a].box, scene.spacing))
        tables[table_of[a]].fail(
            "box", "'" + filled[a].name + "' holds no site of the shared lattice (scene.lattice)");
  for (std::size_t a = 0; a < filled.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (!filled[a].rings && !filled[b].rings &&
          overlap(filled[a].box, filled[b].box, 1e-9 * scene.spacing))
        tables[table_of[a]].fail(table_of[a] == table_of[b] ? "surround" : "box",
                                 "'" + filled[a].name + "' overlaps body '" + filled[b].name + "'");
  for (std::size_t a = 0; a < filled.size(); ++a)
    if (filled[a].rings) check_rings_host(tables[table_of[a]], filled, a, scene.spacing);
}

void read_excavation_parts(const TomlReader& root, Scene& scene, const TomlReader& meta) {
  const KeySpecs search_keys = keys_of("excavation_search");
  const auto parts = root.tables(key(kExcavationKeys, "excavation"));
  for (const auto& e : parts)
    scene.excavation.push_back(read_excavation(e, scene));
  for (std::size_t a = 0; a < scene.excavation.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (scene.excavation[a].name == scene.excavation[b].name)
        parts[a].fail("name", "is used by another excavation part");
  if (!scene.excavation.empty() && !scene.effects.has(Effect::excavation))
    meta.fail("effects", "excavation parts need the effect 'excavation'");
  const TomlReader search = root.table(key(kExcavationKeys, "excavation_search"));
  scene.search_spacing = search.number(key(search_keys, "spacing"));
  scene.search_radius = search.number(key(search_keys, "radius"));
  search.reject_unknown_keys({search_keys});
}

void read_stages(const TomlReader& root, Scene& scene) {
  const auto stages = root.tables(key(kRootKeys, "stages"));
  for (const auto& st : stages) {
    scene.stages.push_back(read_stage(st));
    for (const auto& name : scene.stages.back().excavate)
      if (std::none_of(scene.excavation.begin(), scene.excavation.end(),
                       [&](const SceneExcavation& e) { return e.name == name; }))
        st.fail("excavate",
                "names excavation part '" + name + "', which the scene does not define");
    if (scene.stages.back().damping && !scene.effects.has(Effect::damping))
      st.fail("damping", "a damped stage needs the effect 'damping'");
  }
}

// What the effects and the materials' models say together.
void check_effects(const Scene& scene, const TomlReader& meta) {
  const bool stress_bodies = std::any_of(
      scene.bodies.begin(), scene.bodies.end(),
      [](const SceneBody& b) { return b.stress.has_value() || b.surround.has_value(); });
  if (stress_bodies && !scene.effects.has(Effect::stress_boundary))
    meta.fail("effects", "stress_boundary bodies need the effect 'stress_boundary'");
  const bool reporting = std::any_of(scene.bodies.begin(), scene.bodies.end(),
                                     [](const SceneBody& b) { return b.report_force; });
  if (reporting && !scene.effects.has(Effect::reactions))
    meta.fail("effects", "a body with report_force = true needs the effect 'reactions'");
  if (!reporting && scene.effects.has(Effect::reactions))
    meta.fail("effects",
              "the effect 'reactions' reports the bodies with report_force = true, "
              "and no body has it");
  if (!scene.cracks.empty() && !scene.effects.has(Effect::cracks))
    meta.fail("effects", "cracks need the effect 'cracks'");
  for (const auto& m : scene.materials) {
    const ModelInfo* model = find_model(m.model);
    if (model && model->needs_effect && !scene.effects.has(*model->needs_effect))
      meta.fail("effects", "material '" + m.name + "' has model '" + m.model +
                               "', which needs the effect '" +
                               std::string(name_of(*model->needs_effect)) + "'");
  }
}

Scene read_scene(const toml::table& doc, const std::string& source) {
  Scene scene;
  scene.source = source;
  SceneErrors errors;
  toml::table resolved;
  const TomlReader root(doc, "", source, errors, resolved);
  if (!root.has("scene")) {
    root.fail_here("missing required table [scene]");
    errors.raise_if_any();
  }
  const TomlReader meta = root.table(key(kRootKeys, "scene"));
  read_meta(meta, scene);
  if (!errors.empty()) errors.raise_if_any();  // every later table depends on the dimension
  read_materials(root, scene);
  read_walls(root, scene);
  read_geostatic(root, scene);
  read_bodies(root, scene);
  read_excavation_parts(root, scene, meta);
  for (const auto& c : root.tables(key(kCrackKeys, "cracks")))
    scene.cracks.push_back(read_crack(c, scene));
  read_physics(root.table(key(kRootKeys, "physics")), scene);
  read_time_step(root.table(key(kRootKeys, "time_step")), scene);
  read_checks(root.table(key(kRootKeys, "checks")), scene);
  read_output(root.table(key(kRootKeys, "output")), scene);
  read_stages(root, scene);
  read_safety(root, scene);
  check_effects(scene, meta);
  root.reject_unknown_keys({keys_of("")});
  if (errors.empty()) check_size(scene, meta);
  errors.raise_if_any();
  scene.resolved = print_resolved_scene(resolved);
  return scene;
}

}  // namespace

Scene parse_scene_text(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
  if (text.find('\0') != std::string::npos)
    throw InputError(source_name + ": not a scene file (binary data)");
  const std::string ascii_text = ascii_scene_text(text, source_name);
  toml::table doc;
  try {
    doc = toml::parse(ascii_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_name << ":" << e.source().begin.line << ": not valid TOML: " << e.description();
    throw InputError(msg.str());
  }
  for (const auto& o : overrides)
    apply_override(doc, o);
  try {
    return read_scene(doc, source_name);
  } catch (const InputError& e) {
    // An override the schema does not know is the command line's error, not the file's.
    for (const auto& o : overrides) {
      const std::string key_name = o.substr(0, o.find('='));
      const std::string message = e.what();
      for (std::size_t cut = key_name.size(); cut != std::string::npos && cut > 0;
           cut = key_name.rfind('.', cut - 1)) {
        const std::string prefix = key_name.substr(0, cut);
        const bool unknown = message.find("unknown key '" + prefix + "'") != std::string::npos;
        const bool incomplete =
            message.find(": " + prefix + ": missing required key") != std::string::npos;
        if (unknown || incomplete)
          throw InputError("--set " + o + ": the scene has no key '" + key_name + "'" +
                           (incomplete ? " (it has no [" + prefix + "] table to set it in)" : ""));
        if (cut == 0) break;
      }
    }
    throw;
  }
}

Scene parse_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scene_text(text.str(), path, overrides);
}

std::string resolved_scene_toml(const Scene& scene) {
  return scene.resolved;
}

long estimated_particle_count(const Scene& scene) {
  double total = 0;
  for (const auto& b : expanded_bodies(scene)) {
    if (b.rings) {
      total += static_cast<double>(ring_particle_count(to_rings(*b.rings), scene.spacing));
      continue;
    }
    double n = 1;
    for (int d = 0; d < scene.dimension; ++d)
      n *= std::round((b.box.upper[d] - b.box.lower[d]) / scene.spacing);
    total += n;
  }
  return total > 9e18 ? std::numeric_limits<long>::max() : static_cast<long>(total);
}

}  // namespace iksph
