// Numerical parameters of a run, with the defaults a scene gets when it names none.
#pragma once

#include "engine/core/types.hpp"
#include "engine/failure/failure.hpp"
#include "engine/particles/role.hpp"
#include "engine/physics/formulation.hpp"
#include "engine/scene/module_values.hpp"

namespace iksph {

struct TimeStepParameters {
  Real cfl = 0.3;     // C_cfl in dt <= C_cfl h / (c + |v|)
  Real force = 0.25;  // C_f in dt <= C_f sqrt(h / |a|)
  Real fixed = 0;     // > 0: use this step instead of the criteria
  // The run stops when dt falls below this fraction of the first step's dt.
  Real collapse_fraction = 1e-3;
};

// Faults a step is checked for, beyond non-finite values and a collapsing time step: motion
// that no stable step produces. Defaults a scene may override in its [checks] table.
struct FaultChecks {
  // A particle moving farther than this many h in one step: the step is far too large (the
  // CFL criterion keeps a step's move below C_cfl h).
  Real max_move = 1;
  // Two particles closer than this many h overlap (0: not checked), every overlap_every steps.
  Real overlap_fraction = 0.05;
  int overlap_every = 10;
};

template <int D>
struct PhysicsParameters {
  Real dx = 0;         // initial particle spacing, m
  Real h_ratio = 1.3;  // h / dx
  Vec<D> gravity = Vec<D>::Zero();
  Coupling coupling = Coupling::paper;
  Formulation formulation = Formulation::paper;
  // The modules' coefficients (viscosity's alpha and beta, the damping rate, ...) by their
  // declarations (module_values.hpp): the scene's value, else the declared default.
  ModuleValues modules;
  bool damped = false;  // whether the stage damps (the rate is the module's `physics.damping`)
  TimeStepParameters time_step;
  FaultChecks checks;

  Real h() const { return h_ratio * dx; }
};

}  // namespace iksph
