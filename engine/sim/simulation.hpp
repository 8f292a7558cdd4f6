// One body of particles advanced in time by the IKSPH rates: the engine's top-level object.
// It resolves the effects once (fields, pair terms), then each step() is
//   time step -> predictor -> cell sort -> mid-step state -> pair loop -> rates and
//   corrector (one pass, which also reports non-finite values and too large motion) ->
//   stress boundaries -> the materials' stress updates (the failure mark, a return map) ->
//   the checks' diagnosis, and the overlap check.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "engine/core/box.hpp"
#include "engine/core/phase_timer.hpp"
#include "engine/cracks/crack_filter.hpp"
#include "engine/kernels/cubic_spline.hpp"
#include "engine/materials/model_registry.hpp"
#include "engine/modules/registry.hpp"
#include "engine/neighbours/cell_grid.hpp"
#include "engine/sim/parameters.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

struct Energies {
  Real kinetic = 0;
  Real internal = 0;   // sum m e, only with the energy equation
  Real potential = 0;  // -sum m g . x, only with gravity
  Real total() const { return kinetic + internal + potential; }
};

template <int D>
class Simulation {
  static_assert(SupportedDimension<D>, "iksph runs in 2D and 3D");

 public:
  // The particles must carry positions, masses, densities, materials and roles; the fields the
  // effects need are added here. Throws InputError when effects and materials disagree.
  Simulation(ParticleStore<D> particles, std::vector<Material> materials, EffectSet effects,
             PhysicsParameters<D> parameters, std::optional<Box<D>> domain = std::nullopt);

  // One leap-frog step; throws NumericalFault naming step, particle, field and value.
  void step();

  Real time() const { return time_; }
  long steps() const { return steps_; }
  Real last_time_step() const { return last_dt_; }
  const EffectSet& effects() const { return effects_; }
  const PhysicsParameters<D>& parameters() const { return parameters_; }
  PhysicsParameters<D>& parameters() { return parameters_; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<ConstitutiveModel>& models() const { return models_; }
  const ParticleStore<D>& particles() const { return store_; }
  ParticleStore<D>& particles() { return store_; }
  const CellGrid<D>& grid() const { return grid_; }
  const CubicSpline<D>& kernel() const { return kernel_; }
  PhaseTimer& timer() { return timer_; }
  std::size_t pair_evaluations() const { return pair_evaluations_; }

  // Everything a run continues from: the particles with every field, and the integrator's
  // scalars. Restoring a snapshot and stepping gives the same bits as never having stopped.
  struct Snapshot {
    ParticleStore<D> particles;
    Real time = 0, last_dt = 0, first_dt = 0;
    long steps = 0;
    std::size_t pair_evaluations = 0;
  };
  Snapshot snapshot() const;
  // Throws InputError when the snapshot's fields are not this simulation's.
  void restore(Snapshot s);

  // Removes the particles of excavation part `part` (the killing particle method) whose
  // initial vertical coordinate lies above `level` (all of them by default); the ids of the
  // others do not change. Returns how many went.
  Index excavate(Index part, Real level = -std::numeric_limits<Real>::infinity());

  // Cracks (effect `cracks`): no pair interacts across these segments (2D) or planar convex
  // polygons (3D).
  void set_cracks(std::vector<CrackOf<D>> cracks);
  const std::vector<CrackOf<D>>& cracks() const { return cracks_; }

  // The balanced start ([geostatic] balance): damped steps after each of which the particles
  // are put back where they were, so that the stress and density take up what the motion
  // would have done while the positions stay. It ends once no particle's acceleration exceeds
  // tolerance |g| and none moves faster than tolerance |g| / zeta, or at time_limit of
  // relaxation; then the velocities are zeroed and the clock starts again at zero. The state
  // then balances the SPH sums at these positions. Throws InputError without damping or
  // gravity.
  struct Balance {
    long steps = 0;
    Real time = 0;                                     // of relaxation
    Real largest_acceleration = 0, largest_speed = 0;  // at the end, over the moving particles
    Index fastest = -1;                                // its id, and where it is
    Vec<D> fastest_at = Vec<D>::Zero();
    bool converged = false;
  };
  Balance balance_in_place(Real tolerance, Real time_limit);

  Energies energies() const;
  Vec<D> linear_momentum() const;
  // z component (2D) or vector (3D) of sum m x (x) v.
  Eigen::Matrix<Real, D == 2 ? 1 : 3, 1> angular_momentum() const;
  // The time step the criteria allow now.
  Real allowed_time_step() const;
  // Pressure of particle i from its current density and energy.
  Real pressure(Index i) const;

 private:
  StepView<D> view() const;
  void enable_fields();
  void enable_log_density();
  // The rates of the state dt / 2 ahead: sum_pair_rates' pair sums, then finish_rates.
  void evaluate_rates(Real dt);
  void sum_pair_rates(Real dt);
  void sort_by_predicted_positions(Real dt);
  void predict_mid_step(Real dt);
  void accumulate_pair_terms();
  void compute_inverse_moments();
  void compute_corrected_stress();
  PairGradient pair_gradient() const;
  // The hourglass module's two pair passes (engine/physics/hourglass).
  void add_hourglass_forces();
  // A pair pass in its AVX-512 lanes where the build and the scene allow (2D, no cracks),
  // else pair by pair.
  template <class Lanes, class Pairs>
  void in_lanes_or_pairs(const Pairs& pairs);
  void mark_near_cracks();
  CrackCut<D> crack_cut() const { return {&cracks_, near_crack_.data()}; }
  // Runs the pair loop with fn, through the crack filter when there are cracks.
  template <class PairFn>
  std::size_t pairs_with(PairFn&& fn);
  PositionView<D> mid_step_positions() const;
  void finish_rates(Real dt);
  // Per-particle functions of the step (deduced types: for simulation.cpp only).
  auto rate_finisher(Real dt);
  auto corrector(Real dt);
  // The scans that name the faulty particle: check_finite over every persistent field (at
  // the start, on restore, and when the corrector's report shows a non-finite value),
  // check_motion when it shows a move beyond max_move_distance().
  void check_finite() const;
  void check_motion(Real dt) const;
  Real max_move_distance() const { return parameters_.checks.max_move * kernel_.h(); }
  void check_overlap();
  // The stress update of every material whose model has one (model_info.hpp).
  void update_stresses();
  void after_step_hooks();

  ParticleStore<D> store_;
  std::vector<Material> materials_;
  std::vector<ConstitutiveModel> models_;  // one per material, constants worked out once
  bool stress_updates_ = false;            // some material's model updates its stress
  bool after_step_hooks_ = false;          // some module that is on has an after-step hook
  std::vector<Real> volume_;           // m / rho at mid-step, for the pair loop (after the sort)
  std::vector<Real> inverse_density_;  // 1 / rho at mid-step (corrected formulation)
  std::array<std::vector<Real>, symmetric_components<D>> hourglass_moment_;  // M_i
  std::vector<Real> hourglass_stiffness_;  // alpha E_i, 0 where i takes no part
  std::vector<Real> hourglass_member_;     // 1: i is neither failed nor yielded
  std::vector<Index> hourglass_group_;     // pairs of one group only (add_hourglass_forces)
  std::vector<bool> yields_;  // per material: its model's state[0] is the plastic strain
  EffectSet effects_;
  PhysicsParameters<D> parameters_;
  std::optional<Box<D>> domain_;
  CubicSpline<D> kernel_;
  CellGrid<D> grid_;
  PhaseTimer timer_;
  Real time_ = 0;
  long steps_ = 0;
  Real last_dt_ = 0;
  Real first_dt_ = 0;
  std::size_t pair_evaluations_ = 0;
  std::vector<CrackOf<D>> cracks_;
  std::vector<std::uint8_t> near_crack_;
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace iksph
