// A scene as a plain struct: what a scene file says, with every default filled in, and
// nothing more: the walls' stiffness ratio and a body's `surround` are applied when the scene
// is built (scene_bodies.hpp, scene_build.hpp), not when it is read. Parsing (scene_parser.hpp)
// fills and validates it; build_simulation turns it into particles and a Simulation. Vectors
// have `dimension` components.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/excavation/release.hpp"
#include "engine/materials/model_registry.hpp"
#include "engine/modules/registry.hpp"
#include "engine/scene/module_values.hpp"
#include "engine/sim/lattice.hpp"
#include "engine/sim/parameters.hpp"

namespace iksph {

struct SceneBox {
  std::vector<double> lower, upper;
};

// v_y = tip_speed * f(x - root) for root < x <= root + length, f the first clamped-free
// bending mode with f(length) = 1 (the oscillating plate of Gray, Monaghan & Swift 2001).
struct CantileverMode {
  double root = 0, length = 0, tip_speed = 0;
};

// The stress a stress-boundary body is held at: a confining pressure (compression positive)
// or the scene's geostatic profile.
struct SceneStress {
  bool geostatic = false;
  double pressure = 0;        // Pa
  std::vector<double> sigma;  // Pa, tension positive, components (stress_state.hpp); or empty
};

// The geostatic profile (DESIGN.md 1.10): sigma_v = -density g (surface - y), sigma_h = K0
// sigma_v; K0 = nu / (1 - nu) of each particle's material unless given.
struct SceneGeostatic {
  double surface = 0;               // m, the ground surface's height
  double density = 0;               // kg/m^3, of the overburden
  double k0 = -1;                   // < 0: nu / (1 - nu)
  bool initial = true;              // start every body from this state
  bool balance = false;             // relax to the discrete equilibrium in place before the stages
  double balance_tolerance = 1e-4;  // of g: the largest acceleration left
};

// Retaining walls of chosen stiffness: the wall material's Young's modulus is
// stiffness_ratio times the soil material's (E_R / E_F of the source's stiffness study).
struct SceneWalls {
  std::string material;  // the walls' material
  std::string soil;      // the material the ratio refers to
  double stiffness_ratio = 10;
};

// How a trial of `iksph safety` (strength reduction) is judged; the table is optional and its
// absence means the defaults. Each trial runs damped from the chosen stage's end state: it
// fails once the control displacement passes `displacement_limit` or when `time_limit` passes
// without rest, and stands once the kinetic energy has fallen below `equilibrium` of its peak.
struct SceneSafety {
  std::vector<std::string> materials;  // whose strength is reduced; empty: every plastic one
  std::vector<double> control;         // a point; empty: the largest displacement of that soil
  double displacement_limit = 0;       // m; 0: 2 % of the free surface's relief at the stage's end
  double equilibrium = 1e-3;
  double time_limit = 0;  // s; 0: 40 / physics.damping
};

// A body's `surround`: the stress-boundary layers, then the fixed ones, laid around its box.
struct SceneSurround {
  int stress_layers = 5, fixed_layers = 1;
  SceneStress stress;
  bool hold_fixed = false;  // the fixed layers' stress is reset to the state too
};

// A body of rings about a centre (2D): rings r = inner_radius + (k + 1/2) dx out to
// outer_radius, replacing the box bodies' lattice there (engine/sim/ring_fill.hpp).
struct SceneRings {
  std::vector<double> centre;
  double inner_radius = 0, outer_radius = 0;
};

struct SceneBody {
  std::string name;
  std::string material;  // a material's name
  int material_index = 0;
  Role role = Role::solid;
  SceneBox box;                     // a rings body: the rings' bounding box
  std::optional<SceneRings> rings;  // a body of rings instead of a box
  std::vector<double> velocity;     // initial, m/s; kept on held axes (a driven body)
  std::vector<int> fixed_axes;      // rollers: velocity components held at `velocity`'s
  bool report_force = false;        // reactions: the force on it in history.csv
  std::optional<CantileverMode> cantilever_mode;
  std::optional<SceneStress> stress;  // stress-boundary bodies only
  std::optional<SceneSurround> surround;
};

// How a stage ends: after a number of steps, at a physical time, or once the kinetic energy
// has fallen below a fraction of its peak within the stage.
struct SceneStage {
  std::string name;
  long steps = 0;
  double duration = 0;                // s
  double equilibrium = 0;             // fraction of the stage's peak kinetic energy, > 0
  long max_steps = 0;                 // bound on an equilibrium stage
  bool damping = false;               // velocity damping during this stage
  std::vector<std::string> excavate;  // parts removed at the stage's start
};

// An excavation part: a polygon (2D, vertices in order) or a box (3D).
struct SceneExcavation {
  std::string name;
  std::vector<std::vector<double>> polygon;
  SceneBox box;
  Release release = Release::sudden;
  double release_time = 0;  // s
  long slices = 1;
};

struct SceneOutput {
  long frame_every = 0;     // steps between frames; 0: stage ends only
  long history_every = 10;  // steps between history rows
};

struct Scene {
  std::string name;
  std::string source;    // the file it came from
  std::string resolved;  // the scene as TOML with every default filled in (scene.resolved.toml)
  int dimension = 2;
  double spacing = 0;  // dx, m
  double smoothing_ratio = 1.3;
  Lattice lattice = Lattice::bodies;
  SceneBox domain;
  EffectSet effects;
  std::vector<Material> materials;
  std::vector<SceneBody> bodies;
  std::vector<double> gravity;
  Coupling coupling = Coupling::paper;
  Formulation formulation = Formulation::paper;
  ModuleValues module_values;  // every numeric key of the [physics] tables
  TimeStepParameters time_step;
  FaultChecks checks;
  SceneOutput output;
  std::optional<SceneGeostatic> geostatic;
  std::optional<SceneWalls> walls;
  std::optional<SceneSafety> safety;  // as given; absent: the defaults
  std::vector<SceneExcavation> excavation;
  // 2D: segments (from, to); 3D: planar convex polygons (their vertices in order).
  std::vector<std::vector<std::vector<double>>> cracks;
  double search_spacing = 0.5;  // killing particle method, as fractions of dx
  double search_radius = 0.5;
  std::vector<SceneStage> stages;
};

}  // namespace iksph
