// The resolved scene: every default filled in, overrides applied, as TOML that parses back
// to the same scene. Written next to a run's results.
#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/scene/scene_parser.hpp"

namespace iksph {

namespace {

const char* const kAxisNames[] = {"x", "y", "z"};

// Our own TOML printer for the resolved scene: toml++ 3.3's formatter casts log10 of a
// number below 0.1 to size_t when it sizes an inline array (undefined behaviour the fuzzer
// found). Top-level tables get headers; everything below them is written inline.
void print_string(std::ostream& out, const std::string& s) {
  out << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out << '\\' << c;
    } else if (c < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out << escaped;
    } else {
      out << c;
    }
  }
  out << '"';
}

void print_number(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  if (std::isinf(v)) {
    out << (v < 0 ? "-inf" : "inf");
    return;
  }
  // The shortest text that reads back to the same double.
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  const std::string_view written(text, end - text);
  out << written;
  // A TOML float needs a fraction or an exponent, or it would read back as an integer.
  if (written.find_first_of(".e") == std::string_view::npos) out << ".0";
}

void print_inline(std::ostream& out, const toml::node& n) {
  if (const auto* t = n.as_table()) {
    out << '{';
    const char* sep = " ";
    for (const auto& [key, value] : *t) {
      out << sep << key.str() << " = ";
      print_inline(out, value);
      sep = ", ";
    }
    out << (t->empty() ? "}" : " }");
  } else if (const auto* a = n.as_array()) {
    out << '[';
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out << ", ";
      print_inline(out, *a->get(k));
    }
    out << ']';
  } else if (const auto* str = n.as_string()) {
    print_string(out, str->get());
  } else if (const auto* f = n.as_floating_point()) {
    print_number(out, f->get());
  } else if (const auto* i = n.as_integer()) {
    out << i->get();
  } else if (const auto* b = n.as_boolean()) {
    out << (b->get() ? "true" : "false");
  }
}

bool is_table_array(const toml::node& n) {
  const auto* a = n.as_array();
  return a && !a->empty() && a->is_array_of_tables();
}

void print_entries(std::ostream& out, const toml::table& t) {
  for (const auto& [key, value] : t) {
    out << key.str() << " = ";
    print_inline(out, value);
    out << '\n';
  }
}

// Top-level tables in the order a reader of a scene expects, not toml++'s alphabetical one.
void print_document(std::ostream& out, const toml::table& doc) {
  static constexpr std::string_view kOrder[] = {
      "scene",  "materials", "walls",      "geostatic",         "bodies", "physics", "time_step",
      "checks", "output",    "excavation", "excavation_search", "cracks", "stages"};
  for (std::string_view key : kOrder) {
    const toml::node* value = doc.get(key);
    if (!value) continue;
    if (const auto* t = value->as_table()) {
      out << "\n[" << key << "]\n";
      print_entries(out, *t);
    } else if (is_table_array(*value)) {
      for (const auto& element : *value->as_array()) {
        out << "\n[[" << key << "]]\n";
        print_entries(out, *element.as_table());
      }
    } else {
      throw InternalError("resolved scene: top-level key " + std::string(key) + " is not a table");
    }
  }
  for (const auto& [key, value] : doc)
    if (std::find(std::begin(kOrder), std::end(kOrder), key.str()) == std::end(kOrder))
      throw InternalError("resolved scene: no place for top-level key " + std::string(key.str()));
}

}  // namespace

std::string resolved_scene_toml(const Scene& scene) {
  auto vec = [](const std::vector<double>& v) {
    toml::array a;
    for (double x : v)
      a.push_back(x);
    return a;
  };
  auto box = [&](const SceneBox& b) {
    return toml::table{{"lower", vec(b.lower)}, {"upper", vec(b.upper)}};
  };
  toml::array effects;
  for (auto name : scene.effects.names())
    effects.push_back(std::string(name));
  toml::table doc{{"scene", toml::table{{"name", scene.name},
                                        {"dimension", scene.dimension},
                                        {"spacing", scene.spacing},
                                        {"smoothing_ratio", scene.smoothing_ratio},
                                        {"domain", box(scene.domain)},
                                        {"effects", effects}}}};
  toml::array materials;
  for (const auto& m : scene.materials) {
    toml::table t{{"name", m.name},
                  {"density", m.density},
                  {"youngs_modulus", m.youngs_modulus},
                  {"poisson_ratio", m.poisson_ratio},
                  {"eos", m.eos == EquationOfState::linear ? "linear" : "mie_gruneisen"},
                  {"friction_angle", m.friction_angle_deg}};
    if (m.eos == EquationOfState::mie_gruneisen) {
      t.insert("c0", m.gruneisen_c0);
      t.insert("s", m.gruneisen_s);
      t.insert("gamma", m.gruneisen_gamma);
    }
    if (std::isfinite(m.cohesion)) t.insert("cohesion", m.cohesion);
    if (std::isfinite(m.tensile_strength)) t.insert("tensile_strength", m.tensile_strength);
    materials.push_back(t);
  }
  doc.insert("materials", materials);
  if (scene.walls)
    doc.insert("walls", toml::table{{"material", scene.walls->material},
                                    {"soil", scene.walls->soil},
                                    {"stiffness_ratio", scene.walls->stiffness_ratio}});
  if (scene.geostatic) {
    toml::table g{{"surface", scene.geostatic->surface},
                  {"density", scene.geostatic->density},
                  {"initial", scene.geostatic->initial}};
    if (scene.geostatic->k0 >= 0) g.insert("k0", scene.geostatic->k0);
    doc.insert("geostatic", g);
  }
  toml::array bodies;
  for (const auto& b : scene.bodies) {
    toml::array axes;
    for (int a : b.fixed_axes)
      axes.push_back(kAxisNames[a]);
    toml::table body{
        {"name", b.name},    {"material", b.material},      {"role", role_name(b.role)},
        {"box", box(b.box)}, {"velocity", vec(b.velocity)}, {"fixed_axes", axes}};
    if (b.stress)
      body.insert("stress", b.stress->geostatic ? toml::table{{"geostatic", true}}
                                                : toml::table{{"pressure", b.stress->pressure}});
    if (b.cantilever_mode)
      body.insert("cantilever_mode", toml::table{{"root", b.cantilever_mode->root},
                                                 {"length", b.cantilever_mode->length},
                                                 {"tip_speed", b.cantilever_mode->tip_speed}});
    bodies.push_back(body);
  }
  doc.insert("bodies", bodies);
  doc.insert("physics",
             toml::table{
                 {"gravity", vec(scene.gravity)},
                 {"viscosity",
                  toml::table{{"alpha", scene.viscosity_alpha}, {"beta", scene.viscosity_beta}}},
                 {"artificial_stress", toml::table{{"epsilon", scene.artificial_stress_epsilon},
                                                   {"exponent", scene.artificial_stress_exponent}}},
                 {"damping", scene.damping},
                 {"coupling", scene.coupling == Coupling::pairwise ? "pairwise" : "paper"}});
  doc.insert("time_step", toml::table{{"cfl", scene.time_step.cfl},
                                      {"force", scene.time_step.force},
                                      {"fixed", scene.time_step.fixed},
                                      {"collapse_fraction", scene.time_step.collapse_fraction}});
  doc.insert("checks", toml::table{{"max_move", scene.checks.max_move},
                                   {"overlap_fraction", scene.checks.overlap_fraction},
                                   {"overlap_every", scene.checks.overlap_every}});
  doc.insert("output", toml::table{{"frame_every", scene.output.frame_every},
                                   {"history_every", scene.output.history_every}});
  toml::array parts;
  for (const auto& e : scene.excavation) {
    toml::table t{{"name", e.name}};
    if (scene.dimension == 2) {
      toml::array polygon;
      for (const auto& v : e.polygon)
        polygon.push_back(vec(v));
      t.insert("polygon", polygon);
    } else {
      t.insert("box", box(e.box));
    }
    parts.push_back(t);
  }
  if (!parts.empty()) doc.insert("excavation", parts);
  doc.insert("excavation_search",
             toml::table{{"spacing", scene.search_spacing}, {"radius", scene.search_radius}});
  toml::array cracks;
  for (const auto& c : scene.cracks) {
    if (scene.dimension == 2) {
      cracks.push_back(toml::table{{"from", vec(c[0])}, {"to", vec(c[1])}});
    } else {
      toml::array polygon;
      for (const auto& v : c)
        polygon.push_back(vec(v));
      cracks.push_back(toml::table{{"polygon", polygon}});
    }
  }
  if (!cracks.empty()) doc.insert("cracks", cracks);
  toml::array stages;
  for (const auto& s : scene.stages) {
    toml::table t{{"name", s.name}, {"damping", s.damping}};
    if (!s.excavate.empty()) {
      toml::array names;
      for (const auto& n : s.excavate)
        names.push_back(n);
      t.insert("excavate", names);
    }
    if (s.equilibrium > 0) {
      t.insert("equilibrium", s.equilibrium);
      t.insert("max_steps", s.max_steps);
    } else if (s.duration > 0) {
      t.insert("time", s.duration);
    } else {
      t.insert("steps", s.steps);
    }
    stages.push_back(t);
  }
  doc.insert("stages", stages);
  std::ostringstream out;
  out << "# Resolved scene: every default filled in, overrides applied.\n";
  print_document(out, doc);
  return out.str();
}

}  // namespace iksph
