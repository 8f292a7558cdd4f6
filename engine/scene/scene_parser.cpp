#include "engine/scene/scene_parser.hpp"

#include <unistd.h>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/boundaries/boundary_layers.hpp"
#include "engine/cracks/crack_filter.hpp"
#include "engine/scene/scene_text.hpp"
#include "engine/scene/toml_reader.hpp"

namespace iksph {

namespace {

const std::vector<std::string> kRoles{"solid", "wall", "fixed", "stress_boundary"};
const std::vector<std::string> kAxes{"x", "y", "z"};

Role role_from(const std::string& name) {
  if (name == "wall") return Role::wall;
  if (name == "fixed") return Role::fixed;
  if (name == "stress_boundary") return Role::stress_boundary;
  return Role::solid;
}

Material read_material(const TomlReader& r) {
  Material m;
  m.name = r.string("name");
  m.density = r.number("density");
  r.require("density", m.density > 0, m.density, "> 0 (kg/m^3)");
  const std::string eos = r.choice("eos", "linear", {"linear", "mie_gruneisen"});
  m.eos = eos == "linear" ? EquationOfState::linear : EquationOfState::mie_gruneisen;
  m.youngs_modulus = r.number("youngs_modulus");
  r.require("youngs_modulus", m.youngs_modulus > 0, m.youngs_modulus, "> 0 (Pa)");
  m.poisson_ratio = r.number("poisson_ratio");
  r.require("poisson_ratio", m.poisson_ratio > -1 && m.poisson_ratio < 0.5, m.poisson_ratio,
            "in (-1, 0.5)");
  if (m.eos == EquationOfState::mie_gruneisen) {
    m.gruneisen_c0 = r.number("c0");
    r.require("c0", m.gruneisen_c0 > 0, m.gruneisen_c0, "> 0 (m/s)");
    m.gruneisen_s = r.number("s");
    r.require("s", m.gruneisen_s >= 1, m.gruneisen_s, ">= 1");
    m.gruneisen_gamma = r.number("gamma");
    r.require("gamma", m.gruneisen_gamma >= 0, m.gruneisen_gamma, ">= 0");
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (r.has("cohesion")) {
    m.cohesion = r.number("cohesion");
    r.require("cohesion", m.cohesion >= 0, m.cohesion, ">= 0 (Pa)");
  } else {
    m.cohesion = inf;
  }
  m.friction_angle_deg = r.number("friction_angle", 0);
  r.require("friction_angle", m.friction_angle_deg >= 0 && m.friction_angle_deg < 90,
            m.friction_angle_deg, "in [0, 90) degrees");
  if (r.has("tensile_strength")) {
    m.tensile_strength = r.number("tensile_strength");
    r.require("tensile_strength", m.tensile_strength >= 0, m.tensile_strength, ">= 0 (Pa)");
  } else {
    m.tensile_strength = inf;
  }
  r.reject_unknown_keys();
  return m;
}

SceneBox read_box(const TomlReader& r, int dim) {
  SceneBox b{r.vector("lower", dim), r.vector("upper", dim)};
  for (int d = 0; d < dim; ++d)
    if (!(b.upper[d] > b.lower[d])) r.fail("upper", "must exceed lower in every component");
  r.reject_unknown_keys();
  return b;
}

bool inside(const SceneBox& inner, const SceneBox& outer) {
  for (std::size_t d = 0; d < inner.lower.size(); ++d)
    if (inner.lower[d] < outer.lower[d] - 1e-12 || inner.upper[d] > outer.upper[d] + 1e-12)
      return false;
  return true;
}

bool overlap(const SceneBox& a, const SceneBox& b, double tolerance) {
  for (std::size_t d = 0; d < a.lower.size(); ++d)
    if (a.upper[d] <= b.lower[d] + tolerance || b.upper[d] <= a.lower[d] + tolerance) return false;
  return true;
}

// A body's `surround`: the stress-boundary layers, then the fixed ones, laid around its box.
struct SceneSurround {
  int stress_layers = 5, fixed_layers = 1;
  SceneStress stress;
};

SceneStress read_stress(const TomlReader& r, const TomlReader& st, const Scene& scene,
                        std::string_view key) {
  SceneStress stress;
  stress.geostatic = st.boolean("geostatic", false);
  stress.pressure = st.number("pressure", 0);
  if (stress.geostatic == st.has("pressure"))
    r.fail(key, "give either pressure = P (Pa, compression positive) or geostatic = true");
  if (stress.geostatic && !scene.geostatic)
    r.fail(key, "geostatic = true needs the scene's [geostatic] table");
  return stress;
}

std::optional<SceneSurround> read_surround(const TomlReader& r, const Scene& scene, Role role) {
  const TomlReader t = r.table("surround");
  if (!r.has("surround")) return std::nullopt;
  if (role != Role::solid && role != Role::wall)
    r.fail("surround", "lays boundary layers around a solid or wall body only");
  SceneSurround s;
  s.stress_layers = static_cast<int>(t.integer("stress_layers", 5));
  t.require("stress_layers", s.stress_layers >= 1, s.stress_layers, ">= 1 (the source uses 5)");
  s.fixed_layers = static_cast<int>(t.integer("fixed_layers", 1));
  t.require("fixed_layers", s.fixed_layers >= 1, s.fixed_layers, ">= 1");
  s.stress = read_stress(r, t, scene, "surround");
  t.reject_unknown_keys();
  return s;
}

constexpr const char* kSideNames[3][2] = {{"left", "right"}, {"front", "back"}, {"bottom", "top"}};

// The bodies a `surround` stands for, named after the body and the side they lie on.
template <int D>
std::vector<SceneBody> surrounding_bodies(const SceneBody& body, const SceneSurround& s,
                                          double dx) {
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
    if (stress) b.stress = s.stress;
    out.push_back(b);
  }
  return out;
}

SceneBody read_body(const TomlReader& r, const Scene& scene) {
  SceneBody b;
  const int dim = scene.dimension;
  b.name = r.string("name");
  b.material = r.string("material");
  b.material_index = -1;
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    if (scene.materials[k].name == b.material) b.material_index = static_cast<int>(k);
  if (b.material_index < 0) r.fail("material", "names no material of the scene");
  b.role = role_from(r.choice("role", "solid", kRoles));
  TomlReader box = r.table("box");
  if (!r.has("box")) r.fail_here("missing required key '" + r.path() + ".box'");
  b.box = read_box(box, dim);
  if (!inside(b.box, scene.domain)) r.fail("box", "lies (partly) outside the scene's domain");
  b.velocity = r.vector("velocity", dim, std::vector<double>(dim, 0.0));
  for (const auto& axis : r.strings("fixed_axes")) {
    const auto it = std::find(kAxes.begin(), kAxes.begin() + dim, axis);
    if (it == kAxes.begin() + dim)
      r.fail("fixed_axes", "axes are x, y" + std::string(dim == 3 ? ", z" : ""));
    b.fixed_axes.push_back(static_cast<int>(it - kAxes.begin()));
  }
  if (r.has("stress")) {
    if (b.role != Role::stress_boundary)
      r.fail("stress", "is for bodies of role 'stress_boundary'");
    const TomlReader st = r.table("stress");
    b.stress = read_stress(r, st, scene, "stress");
    st.reject_unknown_keys();
  } else {
    r.table("stress");
    if (b.role == Role::stress_boundary) r.fail_here("a stress_boundary body needs 'stress'");
  }
  if (r.has("cantilever_mode")) {
    const TomlReader mode = r.table("cantilever_mode");
    CantileverMode c;
    c.root = mode.number("root");
    c.length = mode.number("length");
    mode.require("length", c.length > 0, c.length, "> 0 (m)");
    c.tip_speed = mode.number("tip_speed");
    mode.reject_unknown_keys();
    b.cantilever_mode = c;
  } else {
    r.table("cantilever_mode");  // a known key, absent here
  }
  r.table("surround");  // a known key, read by read_surround
  r.reject_unknown_keys();
  return b;
}

SceneStage read_stage(const TomlReader& r) {
  SceneStage s;
  s.name = r.string("name");
  s.steps = r.integer("steps", 0);
  s.duration = r.number("time", 0);
  s.equilibrium = r.number("equilibrium", 0);
  s.max_steps = r.integer("max_steps", 1000000);
  s.damping = r.boolean("damping", false);
  const int ends =
      (r.has("steps") ? 1 : 0) + (r.has("time") ? 1 : 0) + (r.has("equilibrium") ? 1 : 0);
  if (ends != 1) r.fail_here("a stage ends by exactly one of 'steps', 'time' or 'equilibrium'");
  r.require("steps", s.steps >= 0, s.steps, ">= 0");
  r.require("time", s.duration >= 0, s.duration, ">= 0 (s)");
  r.require("equilibrium", s.equilibrium >= 0 && s.equilibrium < 1, s.equilibrium, "in [0, 1)");
  r.require("max_steps", s.max_steps > 0, s.max_steps, "> 0");
  s.excavate = r.strings("excavate");
  r.reject_unknown_keys();
  return s;
}

SceneExcavation read_excavation(const TomlReader& r, const Scene& scene) {
  SceneExcavation e;
  e.name = r.string("name");
  if (scene.dimension == 2) {
    e.polygon = r.points("polygon", 2);
    if (e.polygon.size() < 3) r.fail("polygon", "needs at least 3 vertices");
    SceneBox bounds{{e.polygon[0][0], e.polygon[0][1]}, {e.polygon[0][0], e.polygon[0][1]}};
    for (const auto& v : e.polygon)
      for (int d = 0; d < 2; ++d) {
        bounds.lower[d] = std::min(bounds.lower[d], v[d]);
        bounds.upper[d] = std::max(bounds.upper[d], v[d]);
      }
    if (!inside(bounds, scene.domain))
      r.fail("polygon", "lies (partly) outside the scene's domain");
  } else {
    e.box = read_box(r.table("box"), 3);
    if (!inside(e.box, scene.domain)) r.fail("box", "lies (partly) outside the scene's domain");
  }
  r.reject_unknown_keys();
  return e;
}

void read_physics(const TomlReader& r, Scene& scene) {
  scene.gravity = r.vector("gravity", scene.dimension, std::vector<double>(scene.dimension, 0.0));
  const TomlReader visc = r.table("viscosity");
  scene.viscosity_alpha = visc.number("alpha", 1.0);
  scene.viscosity_beta = visc.number("beta", 1.0);
  visc.require("alpha", scene.viscosity_alpha >= 0, scene.viscosity_alpha, ">= 0");
  visc.require("beta", scene.viscosity_beta >= 0, scene.viscosity_beta, ">= 0");
  visc.reject_unknown_keys();
  const TomlReader art = r.table("artificial_stress");
  scene.artificial_stress_epsilon = art.number("epsilon", 0.3);
  scene.artificial_stress_exponent = static_cast<int>(art.integer("exponent", 4));
  art.require("epsilon",
              scene.artificial_stress_epsilon >= 0 && scene.artificial_stress_epsilon < 1,
              scene.artificial_stress_epsilon, "in [0, 1)");
  art.require("exponent",
              scene.artificial_stress_exponent >= 1 && scene.artificial_stress_exponent <= 8,
              scene.artificial_stress_exponent, "in [1, 8]");
  art.reject_unknown_keys();
  scene.damping = r.number("damping", 0);
  r.require("damping", scene.damping >= 0, scene.damping, ">= 0 (1/s)");
  const std::string coupling = r.choice("coupling", "paper", {"paper", "pairwise"});
  scene.coupling = coupling == "paper" ? Coupling::paper : Coupling::pairwise;
  r.reject_unknown_keys();
}

void read_time_step(const TomlReader& r, Scene& scene) {
  auto& ts = scene.time_step;
  ts.cfl = r.number("cfl", 0.3);
  r.require("cfl", ts.cfl > 0 && ts.cfl <= 1, ts.cfl, "in (0, 1]");
  ts.force = r.number("force", 0.25);
  r.require("force", ts.force > 0 && ts.force <= 1, ts.force, "in (0, 1]");
  ts.fixed = r.number("fixed", 0);
  r.require("fixed", ts.fixed >= 0, ts.fixed, ">= 0 (s; 0: from the criteria)");
  ts.collapse_fraction = r.number("collapse_fraction", 1e-3);
  r.require("collapse_fraction", ts.collapse_fraction > 0 && ts.collapse_fraction < 1,
            ts.collapse_fraction, "in (0, 1)");
  r.reject_unknown_keys();
}

void read_checks(const TomlReader& r, Scene& scene) {
  auto& c = scene.checks;
  c.max_move = r.number("max_move", 1.0);
  r.require("max_move", c.max_move > 0, c.max_move, "> 0 (smoothing lengths per step)");
  c.overlap_fraction = r.number("overlap_fraction", 0.05);
  r.require("overlap_fraction", c.overlap_fraction >= 0 && c.overlap_fraction < 1,
            c.overlap_fraction, "in [0, 1) (smoothing lengths; 0: not checked)");
  c.overlap_every = static_cast<int>(r.integer("overlap_every", 10));
  r.require("overlap_every", c.overlap_every > 0, c.overlap_every, "> 0 (steps)");
  r.reject_unknown_keys();
}

// Memory the particle arrays will take, against what the machine has: refused before any
// allocation. About 60 arrays of 8 bytes each at most.
void check_size(const Scene& scene, const TomlReader& root) {
  const long count = estimated_particle_count(scene);
  const double bytes = static_cast<double>(count) * 60 * 8;
  const double available =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (bytes > 0.8 * available) {
    std::ostringstream msg;
    msg << "the bodies would hold " << count << " particles, about " << bytes / 1e9
        << " GB, more than this machine's " << available / 1e9 << " GB allow";
    root.fail("spacing", msg.str());
  }
}

Scene read_scene(const toml::table& doc, const std::string& source) {
  Scene scene;
  scene.source = source;
  const TomlReader root(doc, "", source);
  const TomlReader meta = root.table("scene");
  if (!root.has("scene")) root.fail_here("missing required table [scene]");
  scene.name = meta.string("name");
  scene.dimension = static_cast<int>(meta.integer("dimension", 2));
  meta.require("dimension", scene.dimension == 2 || scene.dimension == 3, scene.dimension,
               "2 or 3");
  scene.spacing = meta.number("spacing");
  meta.require("spacing", scene.spacing > 0, scene.spacing, "> 0 (m)");
  scene.smoothing_ratio = meta.number("smoothing_ratio", 1.3);
  meta.require("smoothing_ratio", scene.smoothing_ratio > 1 && scene.smoothing_ratio < 3,
               scene.smoothing_ratio, "in (1, 3)");
  scene.domain = read_box(meta.table("domain"), scene.dimension);
  for (const auto& name : meta.strings("effects")) {
    try {
      scene.effects.on(effect_from_name(name));
    } catch (const InputError& e) {
      meta.fail("effects", e.what());
    }
  }
  meta.reject_unknown_keys();

  for (const auto& m : root.tables("materials"))
    scene.materials.push_back(read_material(m));
  if (scene.materials.empty()) root.fail_here("the scene needs at least one [[materials]]");
  for (std::size_t a = 0; a < scene.materials.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (scene.materials[a].name == scene.materials[b].name)
        root.tables("materials")[a].fail("name", "is used by another material");
  if (scene.materials.size() > 1 && !scene.effects.has(Effect::multi_material))
    meta.fail("effects", "several materials need the effect 'multi_material'");

  if (root.has("walls")) {
    const TomlReader w = root.table("walls");
    SceneWalls walls;
    walls.material = w.string("material");
    walls.soil = w.string("soil");
    walls.stiffness_ratio = w.number("stiffness_ratio", 10);
    w.require("stiffness_ratio", walls.stiffness_ratio > 0, walls.stiffness_ratio, "> 0");
    auto find = [&](const std::string& key, const std::string& name) -> Material& {
      for (auto& m : scene.materials)
        if (m.name == name) return m;
      w.fail(key, "names no material of the scene");
    };
    const Real soil_modulus = find("soil", walls.soil).youngs_modulus;
    find("material", walls.material).youngs_modulus = walls.stiffness_ratio * soil_modulus;
    w.reject_unknown_keys();
    scene.walls = walls;
  } else {
    root.table("walls");
  }
  if (root.has("geostatic")) {
    const TomlReader g = root.table("geostatic");
    SceneGeostatic geo;
    geo.surface = g.number("surface");
    geo.density = g.number("density");
    g.require("density", geo.density > 0, geo.density, "> 0 (kg/m^3)");
    geo.k0 = g.number("k0", -1);
    if (g.has("k0")) g.require("k0", geo.k0 >= 0, geo.k0, ">= 0");
    geo.initial = g.boolean("initial", true);
    g.reject_unknown_keys();
    scene.geostatic = geo;
  } else {
    root.table("geostatic");
  }
  const auto bodies = root.tables("bodies");
  std::vector<std::size_t> table_of;  // the [[bodies]] table each body comes from
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    scene.bodies.push_back(read_body(bodies[k], scene));
    table_of.push_back(k);
    const auto surround = read_surround(bodies[k], scene, scene.bodies.back().role);
    if (!surround) continue;
    const SceneBody body = scene.bodies.back();
    for (auto& layer : scene.dimension == 2
                           ? surrounding_bodies<2>(body, *surround, scene.spacing)
                           : surrounding_bodies<3>(body, *surround, scene.spacing)) {
      if (!inside(layer.box, scene.domain))
        bodies[k].fail("surround",
                       "the layers ('" + layer.name + "') reach outside the scene's domain");
      scene.bodies.push_back(std::move(layer));
      table_of.push_back(k);
    }
  }
  if (scene.bodies.empty()) root.fail_here("the scene needs at least one [[bodies]]");
  for (std::size_t a = 0; a < scene.bodies.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (overlap(scene.bodies[a].box, scene.bodies[b].box, 1e-9 * scene.spacing))
        bodies[table_of[a]].fail(
            table_of[a] == table_of[b] ? "surround" : "box",
            "'" + scene.bodies[a].name + "' overlaps body '" + scene.bodies[b].name + "'");

  const auto parts = root.tables("excavation");
  for (const auto& e : parts)
    scene.excavation.push_back(read_excavation(e, scene));
  for (std::size_t a = 0; a < scene.excavation.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (scene.excavation[a].name == scene.excavation[b].name)
        parts[a].fail("name", "is used by another excavation part");
  if (!scene.excavation.empty() && !scene.effects.has(Effect::excavation))
    meta.fail("effects", "excavation parts need the effect 'excavation'");
  const TomlReader search = root.table("excavation_search");
  scene.search_spacing = search.number("spacing", 0.5);
  scene.search_radius = search.number("radius", 0.5);
  search.require("spacing", scene.search_spacing > 0 && scene.search_spacing <= 1,
                 scene.search_spacing, "in (0, 1] (a fraction of dx)");
  search.require("radius", scene.search_radius > 0 && scene.search_radius <= 1, scene.search_radius,
                 "in (0, 1] (a fraction of dx)");
  search.reject_unknown_keys();

  const bool stress_bodies = std::any_of(scene.bodies.begin(), scene.bodies.end(),
                                         [](const SceneBody& b) { return b.stress.has_value(); });
  if (stress_bodies && !scene.effects.has(Effect::stress_boundary))
    meta.fail("effects", "stress_boundary bodies need the effect 'stress_boundary'");
  for (const auto& c : root.tables("cracks")) {
    if (scene.dimension == 2) {
      std::vector<std::vector<double>> segment{c.vector("from", 2), c.vector("to", 2)};
      if (segment[0] == segment[1]) c.fail("to", "must differ from 'from'");
      for (const auto& end : segment)
        if (!inside(SceneBox{end, end}, scene.domain))
          c.fail("from", "the crack leaves the domain");
      scene.cracks.push_back(segment);
    } else {
      const auto polygon = c.points("polygon", 3);
      std::vector<Vec<3>> vertices;
      for (const auto& v : polygon) {
        if (!inside(SceneBox{v, v}, scene.domain)) c.fail("polygon", "the crack leaves the domain");
        vertices.emplace_back(v[0], v[1], v[2]);
      }
      try {
        (void)make_crack_polygon(vertices);
      } catch (const InputError& e) {
        c.fail("polygon", e.what());
      }
      scene.cracks.push_back(polygon);
    }
    c.reject_unknown_keys();
  }
  if (!scene.cracks.empty() && !scene.effects.has(Effect::cracks))
    meta.fail("effects", "cracks need the effect 'cracks'");
  read_physics(root.table("physics"), scene);
  read_time_step(root.table("time_step"), scene);
  read_checks(root.table("checks"), scene);
  const TomlReader out = root.table("output");
  scene.output.frame_every = out.integer("frame_every", 0);
  scene.output.history_every = out.integer("history_every", 10);
  out.require("frame_every", scene.output.frame_every >= 0, 0, ">= 0 (steps)");
  out.require("history_every", scene.output.history_every > 0, 0, "> 0 (steps)");
  out.reject_unknown_keys();

  const auto stages = root.tables("stages");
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
  if (scene.stages.empty()) root.fail_here("the scene needs at least one [[stages]]");
  root.reject_unknown_keys();
  check_size(scene, meta);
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
      const std::string key = o.substr(0, o.find('='));
      const std::string message = e.what();
      for (std::size_t cut = key.size(); cut != std::string::npos && cut > 0;
           cut = key.rfind('.', cut - 1)) {
        const std::string prefix = key.substr(0, cut);
        const bool unknown = message.find("unknown key '" + prefix + "'") != std::string::npos;
        const bool incomplete =
            message.find(": " + prefix + ": missing required key") != std::string::npos;
        if (unknown || incomplete)
          throw InputError("--set " + o + ": the scene has no key '" + key + "'" +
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

long estimated_particle_count(const Scene& scene) {
  double total = 0;
  for (const auto& b : scene.bodies) {
    double n = 1;
    for (int d = 0; d < scene.dimension; ++d)
      n *= std::round((b.box.upper[d] - b.box.lower[d]) / scene.spacing);
    total += n;
  }
  return total > 9e18 ? std::numeric_limits<long>::max() : static_cast<long>(total);
}

}  // namespace iksph
