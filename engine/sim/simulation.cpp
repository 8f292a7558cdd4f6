#include "engine/sim/simulation.hpp"

#include <cmath>
#include <sstream>

#include "engine/boundaries/stress_state.hpp"
#include "engine/core/error.hpp"
#include "engine/core/parallel.hpp"
#include "engine/core/tensor.hpp"
#include "engine/materials/plastic_keys.hpp"
#include "engine/modules/step_modules.hpp"
#include "engine/neighbours/pair_loop.hpp"
#include "engine/physics/artificial_stress/artificial_stress.hpp"
#include "engine/physics/gradient_correction/gradient_correction.hpp"
#include "engine/physics/gradient_correction/moment_lanes.hpp"
#include "engine/physics/hourglass/hourglass_lanes.hpp"
#include "engine/physics/rate_terms.hpp"
#include "engine/physics/stress_rate.hpp"

namespace iksph {

// The positions the cell sort and the pair loop use.
template <int D>
PositionView<D> Simulation<D>::mid_step_positions() const {
  PositionView<D> positions(store_);
  for (int d = 0; d < D; ++d)
    positions.x[d] = store_.real(Field::half_position, d).data();
  return positions;
}

template <int D>
template <class PairFn>
std::size_t Simulation<D>::pairs_with(PairFn&& fn) {
  return for_each_uncut_pair(grid_, mid_step_positions(), kernel_.support(), fn, crack_cut());
}

template <int D>
Simulation<D>::Simulation(ParticleStore<D> particles, std::vector<Material> materials,
                          EffectSet effects, PhysicsParameters<D> parameters,
                          std::optional<Box<D>> domain)
    : store_(std::move(particles)),
      materials_(std::move(materials)),
      effects_(effects),
      parameters_(parameters),
      domain_(domain),
      kernel_(parameters.h()) {
  if (materials_.empty()) throw InputError("a simulation needs at least one material");
  // The corrected formulation stands on the moments and the corrected velocity gradient.
  if (parameters_.formulation == Formulation::corrected) effects_.on(Effect::gradient_correction);
  for (const auto& m : materials_) {
    models_.emplace_back(m);
    if (models_.back().needs_energy()) effects_.on(Effect::energy);
    if (const auto needed = models_.back().info().needs_effect; needed && !effects_.has(*needed))
      throw InputError("material '" + m.name + "' has model '" + m.model +
                       "', which needs the effect '" + std::string(name_of(*needed)) + "'");
    stress_updates_ = stress_updates_ || models_.back().updates_stress();
    const auto state = models_.back().info().state;
    yields_.push_back(!state.empty() && state[0].name == kPlasticShearStrain[0].name);
  }
  if (!(parameters_.dx > 0)) throw InputError("the particle spacing dx must be positive");
  const auto mat = store_.integer(Field::material);
  for (Index i = 0; i < store_.size(); ++i)
    if (mat[i] < 0 || mat[i] >= static_cast<Index>(materials_.size()))
      throw InputError("particle " + std::to_string(store_.integer(Field::id)[i]) +
                       " names material " + std::to_string(mat[i]) + ", which does not exist");
  enable_fields();
  check_finite();  // a step only watches the values it writes
  after_step_hooks_ = StepModules::any_after_step(view());
  if (after_step_hooks_) after_step_hooks();
  evaluate_rates(0);  // rates of the initial state, for the first predictor
}

// The skeleton's own fields, then those of the modules that are on and of the models the
// materials use: which module needs which field is read from their declarations.
template <int D>
void Simulation<D>::enable_fields() {
  for (Field f :
       {Field::initial_position, Field::deviatoric_stress, Field::density_rate, Field::acceleration,
        Field::deviatoric_stress_rate, Field::half_position, Field::half_velocity,
        Field::half_density, Field::specific_stress, Field::velocity_gradient})
    store_.enable(f);
  const bool fresh_mark = !store_.has(Field::failure_mark);
  for (const ModuleInfo& m : kModules)
    if (effects_.has(m.effect))
      for (Field f : m.fields)
        store_.enable(f);
  std::size_t state = 0;
  for (const ConstitutiveModel& m : models_) {
    for (Field f : m.info().fields)
      store_.enable(f);
    if (m.info().writes_pressure) store_.enable(Field::pressure_shift);
    state = std::max(state, m.state_size());
  }
  if (state > 0) store_.enable(Field::model_state, static_cast<int>(state));
  enable_log_density();
  if (parameters_.formulation == Formulation::corrected) store_.enable(Field::corrected_stress);
  if (fresh_mark && store_.has(Field::failure_mark))
    for (Real& eta : store_.real(Field::failure_mark))
      eta = 1;  // every particle starts intact
  for (int d = 0; d < D; ++d) {
    const auto x = store_.real(Field::position, d);
    auto x0 = store_.real(Field::initial_position, d);
    std::copy(x.begin(), x.end(), x0.begin());
  }
}

// ln(rho / rho0) per particle where some material's pressure law is logarithmic, so that the
// step advances it with the density (the corrector) instead of taking its logarithm twice per
// particle. A store that does not carry it yet (a new run, an older checkpoint) takes it from
// the density once; a checkpoint that carries it keeps its bits.
template <int D>
void Simulation<D>::enable_log_density() {
  const bool logarithmic = std::any_of(models_.begin(), models_.end(),
                                       [](const auto& m) { return m.elastic().logarithmic_law; });
  if (!logarithmic || store_.has(Field::log_density)) return;
  store_.enable(Field::log_density);
  const auto material = store_.integer(Field::material);
  const auto rho = store_.real(Field::density);
  auto log_density = store_.real(Field::log_density);
  for (Index i = 0; i < store_.size(); ++i)
    log_density[i] = std::log(rho[i] * models_[material[i]].elastic().inverse_rest_density);
}

// The arrays of the store and the modules' constants, for one pass over the particles. Const
// members use it to read only.
template <int D>
StepView<D> Simulation<D>::view() const {
  auto& store = const_cast<ParticleStore<D>&>(store_);
  StepView<D> s;
  constexpr int ND = StepView<D>::ND, NS = StepView<D>::NS;
  auto real = [&](Field f, int k = 0) { return store.has(f) ? store.real(f, k).data() : nullptr; };
  for (int d = 0; d < D; ++d) {
    s.x[d] = real(Field::position, d);
    s.v[d] = real(Field::velocity, d);
    s.a[d] = real(Field::acceleration, d);
    s.xh[d] = real(Field::half_position, d);
    s.vh[d] = real(Field::half_velocity, d);
    s.reaction[d] = real(Field::reaction, d);
  }
  s.rho = real(Field::density);
  s.drho = real(Field::density_rate);
  s.rhoh = real(Field::half_density);
  s.mass = real(Field::mass);
  s.volume = const_cast<Real*>(volume_.data());
  s.material = store.integer(Field::material).data();
  s.role = store.integer(Field::role).data();
  if (store.has(Field::fixed_axes)) s.fixed_axes = store.integer(Field::fixed_axes).data();
  if (store.has(Field::reaction_group))
    s.reaction_group = store.integer(Field::reaction_group).data();
  if (store.has(Field::holds_stress)) s.holds_stress = store.integer(Field::holds_stress).data();
  for (int k = 0; k < ND; ++k) {
    s.tau[k] = real(Field::deviatoric_stress, k);
    s.dtau[k] = real(Field::deviatoric_stress_rate, k);
    s.prescribed_stress[k] = real(Field::prescribed_stress, k);
  }
  for (int k = 0; k < NS; ++k) {
    s.specific_stress[k] = real(Field::specific_stress, k);
    s.artificial_stress[k] = real(Field::artificial_stress, k);
    s.gradient_moment[k] = real(Field::gradient_moment, k);
  }
  for (int k = 0; k < D * D; ++k)
    s.velocity_gradient[k] = real(Field::velocity_gradient, k);
  s.models = models_.data();
  s.energy = real(Field::energy);
  s.denergy = real(Field::energy_rate);
  s.eta = real(Field::failure_mark);
  s.sound_speed = real(Field::sound_speed);
  s.pressure_shift = real(Field::pressure_shift);
  s.log_density = real(Field::log_density);
  s.gravity = parameters_.gravity;
  s.damping = parameters_.damped ? parameters_.modules.get(kDampingRate) : 0;
  s.coupling = effects_.has(Effect::failure) ? parameters_.coupling : Coupling::none;
  s.formulation = parameters_.formulation;
  if (effects_.has(Effect::artificial_stress))
    s.artificial_stress_epsilon = parameters_.modules.get(kArtificialStressEpsilon);
  for (int k = 0; k < kEffectCount; ++k)
    s.on[k] = effects_.has(static_cast<Effect>(k));
  return s;
}

template <int D>
Real Simulation<D>::pressure(Index i) const {
  const Real e = store_.has(Field::energy) ? store_.real(Field::energy)[i] : 0;
  const Real* log_density =
      store_.has(Field::log_density) ? store_.real(Field::log_density).data() : nullptr;
  const Real p = law_pressure(models_[store_.integer(Field::material)[i]].elastic(),
                              store_.real(Field::density)[i], e, log_density, i);
  const Real* shift =
      store_.has(Field::pressure_shift) ? store_.real(Field::pressure_shift).data() : nullptr;
  return shifted_pressure(p, shift, i);
}

template <int D>
Real Simulation<D>::allowed_time_step() const {
  const auto material_index = store_.integer(Field::material);
  const auto& ts = parameters_.time_step;
  if (ts.fixed > 0) return ts.fixed;
  const Real h = kernel_.h();
  const StepView<D> s = view();
  const auto& v = s.v;
  const auto& a = s.a;
  // Inverse time scales, maximised: max over i of (c + |v|) / (C h) and sqrt(|a| / h) / C_f.
  // Both are increasing in c + |v| and |a|^2, so those are maximised and transformed once.
  const auto n = store_.size();
  const auto [fastest_signal, largest_a2] = two_maxima_over_particles(
      n,
      [&](Index i) -> std::array<Real, 2> {
        if (s.held(i) == StepView<D>::all_axes) return {0, 0};
        Real v2 = 0, a2 = 0;
        for (int d = 0; d < D; ++d) {
          v2 += v[d][i] * v[d][i];
          a2 += a[d][i] * a[d][i];
        }
        return {models_[material_index[i]].wave_speed() + std::sqrt(v2), a2};
      },
      {0, 0});
  const Real inverse =
      std::max(fastest_signal / (ts.cfl * h), std::sqrt(std::sqrt(largest_a2) / h) / ts.force);
  if (inverse == 0) return std::numeric_limits<Real>::infinity();
  return 1 / inverse;
}

// The rates of particle i after the pair sums: the modules' factor on every rate and body
// forces, the held axes, the velocity gradient the modules make and the Jaumann stress rate.
// A function of i, which finish_rates runs alone and a step with its corrector in one pass.
template <int D>
auto Simulation<D>::rate_finisher(Real dt) {
  constexpr int ND = StepView<D>::ND;
  const Real half = Real(0.5) * dt;
  return [s = view(), half](Index i) {
    StepModules::pair_sums(s, i);
    Real own = 1;
    StepModules::rate_factor(s, i, own);
    Vec<D> b = Vec<D>::Zero();
    StepModules::body_force(s, i, b);
    for (int d = 0; d < D; ++d)
      s.a[d][i] = own * s.a[d][i] + own * b[d];
    const Index mask = s.held(i);
    for (int d = 0; d < D; ++d)
      if ((mask >> d) & 1) s.a[d][i] = 0;
    Mat<D> l;
    for (int p = 0; p < D; ++p)
      for (int q = 0; q < D; ++q)
        l(p, q) = s.velocity_gradient[p * D + q][i];
    StepModules::velocity_gradient(s, i, l);
    Real t[ND];
    for (int k = 0; k < ND; ++k)
      t[k] = s.tau[k][i] + half * s.dtau[k][i];
    Real out[ND];
    jaumann_stress_rate<D>(l, t, s.models[s.material[i]].shear_modulus(), out);
    for (int k = 0; k < ND; ++k)
      s.dtau[k][i] = own * out[k];
  };
}

// The corrector of particle i, as a function of i. It reports on the step for its checks
// from the same pass, so that they cost no pass of their own: sum is the sum of x - x over
// every value written (0 when all are finite, NaN otherwise, as in all_finite), max the
// largest squared displacement |v_half dt|^2.
template <int D>
auto Simulation<D>::corrector(Real dt) {
  constexpr int ND = StepView<D>::ND;
  return [s = view(), dt](Index i) {
    const Index mask = s.held(i);
    Real written = 0, v2 = 0;
    for (int d = 0; d < D; ++d) {
      const bool held = (mask >> d) & 1;
      s.x[d][i] += dt * s.vh[d][i];  // a held axis moves at its prescribed velocity
      s.v[d][i] = held ? s.v[d][i] : s.v[d][i] + dt * s.a[d][i];
      written += (s.x[d][i] - s.x[d][i]) + (s.v[d][i] - s.v[d][i]);
      v2 += s.vh[d][i] * s.vh[d][i];
    }
    if (s.log_density) {  // ln(rho_new / rho) before rho moves
      s.log_density[i] += log1p_small(dt * s.drho[i] / s.rho[i]);
      written += s.log_density[i] - s.log_density[i];
    }
    s.rho[i] += dt * s.drho[i];
    written += s.rho[i] - s.rho[i];
    for (int k = 0; k < ND; ++k) {
      s.tau[k][i] += dt * s.dtau[k][i];
      written += s.tau[k][i] - s.tau[k][i];
    }
    StepModules::correct(s, i, dt, written);
    return SumAndMax{written, v2 * dt * dt};
  };
}

template <int D>
void Simulation<D>::step() {
  const Real dt = [&] {
    auto scope = timer_.measure(Phase::time_step);
    return allowed_time_step();
  }();
  if (!std::isfinite(dt)) throw InputError("no particle can move: nothing to integrate");
  if (first_dt_ == 0) first_dt_ = dt;
  if (dt < parameters_.time_step.collapse_fraction * first_dt_) {
    std::ostringstream msg;
    msg << "step " << steps_ << ": the time step collapsed to " << dt << " s (first step "
        << first_dt_ << " s); accelerations or velocities have grown without bound";
    throw NumericalFault(msg.str());
  }
  sum_pair_rates(dt);
  const SumAndMax health = [&] {
    auto scope = timer_.measure(Phase::update);
    // The rates' finish and the corrector in one pass: the rates are used while in cache.
    return sum_and_max_over_particles(
        store_.size(), [finish = rate_finisher(dt), correct = corrector(dt)](Index i) {
          finish(i);
          return correct(i);
        });
  }();
  time_ += dt;
  last_dt_ = dt;
  ++steps_;
  if (after_step_hooks_) after_step_hooks();
  if (stress_updates_) update_stresses();
  auto scope = timer_.measure(Phase::checks);
  // The corrector's pass found any non-finite value it wrote and any move beyond the limit;
  // the scans only name the particle.
  if (!(health.sum == 0)) check_finite();
  const Real limit = max_move_distance();
  if (health.max > limit * limit) check_motion(dt);
  const auto& checks = parameters_.checks;
  if (checks.overlap_fraction > 0 && steps_ % checks.overlap_every == 0) check_overlap();
}

template <int D>
void Simulation<D>::evaluate_rates(Real dt) {
  sum_pair_rates(dt);
  auto scope = timer_.measure(Phase::update);
  finish_rates(dt);
}

template <int D>
void Simulation<D>::sum_pair_rates(Real dt) {
  sort_by_predicted_positions(dt);
  {
    auto scope = timer_.measure(Phase::update);
    predict_mid_step(dt);
  }
  {
    auto scope = timer_.measure(Phase::pairs);
    accumulate_pair_terms();
  }
  if (effects_.has(Effect::hourglass)) add_hourglass_forces();
}

// The pair loop runs on the mid-step positions, so the cells are built from them: the
// predictor's positions depend only on persistent fields, so they are computed before the sort
// and again after it, in the new order.
template <int D>
void Simulation<D>::sort_by_predicted_positions(Real dt) {
  auto predicted = vector_field(store_, Field::half_position);
  const PositionView<D> keys = mid_step_positions();
  {
    auto scope = timer_.measure(Phase::cells);
    const StepView<D> s = view();
    const auto& x = s.x;
    const auto& v = s.v;
    for_each_particle_simd(store_.size(), [&](Index i) {
      for (int d = 0; d < D; ++d)
        predicted[d][i] = x[d][i] + Real(0.5) * dt * v[d][i];
    });
    grid_.fit(keys, store_.integer(Field::id), kernel_.support(), domain_);
  }
  auto scope = timer_.measure(Phase::sort);
  grid_.sort(store_, keys);
}

// The mid-step state the pair loop reads: positions, velocities, densities, sigma / rho^2 and
// the modules' per-particle inputs.
template <int D>
void Simulation<D>::predict_mid_step(Real dt) {
  constexpr int ND = StepView<D>::ND;
  const Real half = Real(0.5) * dt;
  volume_.resize(store_.size());
  const StepView<D> s = view();
  for_each_particle_simd(store_.size(), [&](Index i) {
    const Index mask = s.held(i);
    for (int d = 0; d < D; ++d) {
      const bool held = (mask >> d) & 1;
      s.xh[d][i] = s.x[d][i] + half * s.v[d][i];
      s.vh[d][i] = held ? s.v[d][i] : s.v[d][i] + half * s.a[d][i];
    }
    const Real r = s.rho[i] + half * s.drho[i];
    s.rhoh[i] = r;
    s.volume[i] = s.mass[i] / r;
    const ConstitutiveModel& m = s.models[s.material[i]];
    if (s.sound_speed) s.sound_speed[i] = m.wave_speed();
    Real t[ND];
    for (int k = 0; k < ND; ++k)
      t[k] = s.tau[k][i] + half * s.dtau[k][i];
    Real energy = 0;
    StepModules::mid_step(s, i, half, energy);
    // Where the particles carry ln(rho / rho0), its value at r by one step's series.
    const Real law_pressure =
        s.log_density
            ? m.pressure(r, energy, s.log_density[i] + log1p_small(half * s.drho[i] / s.rho[i]))
            : m.pressure(r, energy);
    const Real p = shifted_pressure(law_pressure, s.pressure_shift, i);
    Mat<D> sigma = in_plane<D>(deviatoric_matrix<D>(t));
    sigma.diagonal().array() -= p;
    const Real inv_r2 = 1 / (r * r);
    for (int p1 = 0; p1 < D; ++p1)
      for (int q = p1; q < D; ++q)
        s.specific_stress[sym_index<D>(p1, q)][i] = sigma(p1, q) * inv_r2;
    StepModules::stress(s, i, sigma, r);
  });
}

template <int D>
void Simulation<D>::accumulate_pair_terms() {
  constexpr int NS = symmetric_components<D>;
  RatePairData<D> data;
  for (int d = 0; d < D; ++d) {
    data.v[d] = store_.real(Field::half_velocity, d).data();
    data.acceleration[d] = store_.real(Field::acceleration, d).data();
  }
  data.rho = store_.real(Field::half_density).data();
  data.mass = store_.real(Field::mass).data();
  data.volume = volume_.data();
  for (int k = 0; k < NS; ++k)
    data.specific_stress[k] = store_.real(Field::specific_stress, k).data();
  if (effects_.has(Effect::viscosity)) data.sound_speed = store_.real(Field::sound_speed).data();
  if (effects_.has(Effect::artificial_stress))
    for (int k = 0; k < NS; ++k)
      data.artificial_stress[k] = store_.real(Field::artificial_stress, k).data();
  if (effects_.has(Effect::failure)) data.eta = store_.real(Field::failure_mark).data();
  data.drho = store_.real(Field::density_rate).data();
  for (int k = 0; k < D * D; ++k)
    data.velocity_gradient[k] = store_.real(Field::velocity_gradient, k).data();
  if (effects_.has(Effect::energy)) data.denergy = store_.real(Field::energy_rate).data();
  if (!cracks_.empty()) mark_near_cracks();
  const bool corrected = parameters_.formulation == Formulation::corrected;
  if (effects_.has(Effect::gradient_correction)) {
    compute_inverse_moments();
    for (int k = 0; k < NS; ++k)
      data.inverse_moment[k] = store_.real(Field::gradient_moment, k).data();
  }
  if (corrected) {
    compute_corrected_stress();
    for (int k = 0; k < D * D; ++k)
      data.corrected_stress[k] = store_.real(Field::corrected_stress, k).data();
    data.inverse_density = inverse_density_.data();
  }
  data.set_smoothing_length(kernel_.h());
  if (effects_.has(Effect::viscosity)) {
    data.alpha = parameters_.modules.get(kViscosityAlpha);
    data.beta = parameters_.modules.get(kViscosityBeta);
  }
  if (effects_.has(Effect::artificial_stress)) {
    data.inv_w_dx = 1 / kernel_.value(parameters_.dx);
    data.stress_exponent = static_cast<int>(parameters_.modules.get(kArtificialStressExponent));
  }

  // Rates are sums: start from zero.
  for (Field f :
       {Field::density_rate, Field::acceleration, Field::velocity_gradient, Field::energy_rate}) {
    if (!store_.has(f)) continue;
    for (int k = 0; k < store_.components(f); ++k) {
      auto c = store_.real(f, k);
      std::fill(c.begin(), c.end(), Real(0));
    }
  }

  const Coupling coupling = effects_.has(Effect::failure) ? parameters_.coupling : Coupling::none;
  with_pair_terms(effects_.has(Effect::viscosity), effects_.has(Effect::artificial_stress),
                  effects_.has(Effect::energy), coupling, pair_gradient(), [&]<class Terms>() {
                    pair_evaluations_ += sum_rate_terms<D, Terms>(grid_, mid_step_positions(), data,
                                                                  kernel_, crack_cut());
                  });
}

template <int D>
void Simulation<D>::set_cracks(std::vector<CrackOf<D>> cracks) {
  if (!cracks.empty() && !effects_.has(Effect::cracks))
    throw InputError("cracks need the effect 'cracks'");
  cracks_ = std::move(cracks);
  evaluate_rates(0);  // the initial rates without the cut pairs
}

// Particles within the support of a crack, at the mid-step positions of the pair loop.
template <int D>
void Simulation<D>::mark_near_cracks() {
  near_crack_.assign(store_.size(), 0);
  const Real reach = kernel_.support();
  const auto x = vector_field(store_, Field::half_position);
  for_each_particle(store_.size(), [&](Index i) {
    Vec<D> p;
    for (int d = 0; d < D; ++d)
      p[d] = x[d][i];
    for (const auto& c : cracks_)
      if (distance_to_crack(c, p) < reach) near_crack_[i] = 1;
  });
}

template <int D>
void Simulation<D>::compute_inverse_moments() {
  constexpr int NS = symmetric_components<D>;
  MomentPair<D> pair{{}, volume_.data(), kernel_};
  std::array<Real*, NS> moment;
  for (int k = 0; k < NS; ++k) {
    auto c = store_.real(Field::gradient_moment, k);
    std::fill(c.begin(), c.end(), Real(0));
    moment[k] = pair.moment[k] = c.data();
  }
  in_lanes_or_pairs<MomentLanesOf<D>>(pair);
  if (parameters_.formulation == Formulation::corrected)
    for_each_particle(store_.size(), [&](Index i) { invert_moment_for_force<D>(moment, i); });
  else
    for_each_particle(store_.size(), [&](Index i) { invert_moment<D>(moment, i); });
}

// Q_i = sigma_i M_i^-1 and 1 / rho_i at mid-step, the corrected formulation's inputs.
template <int D>
void Simulation<D>::compute_corrected_stress() {
  inverse_density_.resize(store_.size());
  const StepView<D> s = view();
  std::array<Real*, D * D> q;
  for (int k = 0; k < D * D; ++k)
    q[k] = store_.real(Field::corrected_stress, k).data();
  Real* inverse_density = inverse_density_.data();
  for_each_particle(store_.size(), [&](Index i) {
    const Real rho = s.rhoh[i];
    const Mat<D> sigma = symmetric_matrix<D>(s.specific_stress, i) * (rho * rho);
    const Mat<D> product = sigma * symmetric_matrix<D>(s.gradient_moment, i);
    for (int p = 0; p < D; ++p)
      for (int c = 0; c < D; ++c)
        q[p * D + c][i] = product(p, c);
    inverse_density[i] = 1 / rho;
  });
}

template <int D>
PairGradient Simulation<D>::pair_gradient() const {
  if (parameters_.formulation == Formulation::corrected) return PairGradient::corrected;
  return effects_.has(Effect::gradient_correction) ? PairGradient::mean_corrected
                                                   : PairGradient::plain;
}

template <int D>
void Simulation<D>::add_hourglass_forces() {
  constexpr int NS = symmetric_components<D>;
  auto scope = timer_.measure(Phase::hourglass);
  const Index n = store_.size();
  const auto material = store_.integer(Field::material);
  // The springs act between particles of one material, and not across the face between
  // stress-boundary particles and the rest: the stress layers slide on the held fixed layers
  // outside them (a jump in the displacement, which a spring a spacing long resists ever more
  // stiffly as dx falls: the plate with a hole's first row read 39-53 % low at the pole, 51-69 %
  // on the axis, at alpha 1 with it).
  const auto role = store_.integer(Field::role);
  const Index stress_group = static_cast<Index>(materials_.size());
  hourglass_group_.resize(n);
  for_each_particle(n, [&](Index i) {
    hourglass_group_[i] =
        material[i] + (role[i] == static_cast<Index>(Role::stress_boundary) ? stress_group : 0);
  });
  hourglass_member_.resize(n);
  {
    const Real* eta =
        effects_.has(Effect::failure) ? store_.real(Field::failure_mark).data() : nullptr;
    const Real* plastic_strain =
        store_.has(Field::model_state) ? store_.real(Field::model_state, 0).data() : nullptr;
    for_each_particle(n, [&](Index i) {
      const bool failed = eta && eta[i] == 0;
      const bool yielded = plastic_strain && yields_[material[i]] && plastic_strain[i] > 0;
      hourglass_member_[i] = failed || yielded ? 0 : 1;
    });
  }
  HourglassMomentPair<D> moments{kernel_};
  moments.volume = volume_.data();
  moments.member = hourglass_member_.data();
  moments.material = hourglass_group_.data();
  std::array<Real*, NS> current;
  std::array<Real*, D * D> start;
  for (int k = 0; k < NS; ++k) {
    hourglass_moment_[k].assign(n, Real(0));
    current[k] = moments.current[k] = hourglass_moment_[k].data();
  }
  for (int k = 0; k < D * D; ++k) {
    auto c = store_.real(Field::hourglass_deformation, k);
    std::fill(c.begin(), c.end(), Real(0));
    start[k] = moments.start[k] = c.data();
  }
  for (int d = 0; d < D; ++d)
    moments.x0[d] = store_.real(Field::initial_position, d).data();
  in_lanes_or_pairs<HourglassMomentLanesOf<D>>(moments);

  const Real alpha = parameters_.modules.get(kHourglassStiffness);
  hourglass_stiffness_.resize(n);
  for_each_particle(n, [&](Index i) {
    const bool usable = hourglass_deformation<D>(current, start, i);
    hourglass_stiffness_[i] = usable && hourglass_member_[i] != 0
                                  ? alpha * materials_[material[i]].youngs_modulus
                                  : Real(0);
  });

  HourglassForcePair<D> forces{kernel_};
  for (int k = 0; k < D * D; ++k)
    forces.deformation[k] = start[k];
  for (int d = 0; d < D; ++d) {
    forces.x0[d] = moments.x0[d];
    forces.acceleration[d] = store_.real(Field::acceleration, d).data();
  }
  forces.mass = store_.real(Field::mass).data();
  forces.rho = store_.real(Field::half_density).data();
  forces.stiffness = hourglass_stiffness_.data();
  forces.material = moments.material;
  in_lanes_or_pairs<HourglassForceLanesOf<D>>(forces);
}

// The lanes where the build and the scene allow them (2D, double, AVX-512, no cracks: the
// crack filter takes pairs one by one), the batched pairs otherwise.
template <int D>
template <class Lanes, class Pairs>
void Simulation<D>::in_lanes_or_pairs(const Pairs& pairs) {
#if IKSPH_EIGHT_CANDIDATES
  if constexpr (D == 2)
    if (cracks_.empty()) {
      for_each_pair(grid_, mid_step_positions(), kernel_.support(), Lanes(pairs));
      return;
    }
#endif
  Pairs copy = pairs;
  pairs_with(copy);
}

template <int D>
void Simulation<D>::finish_rates(Real dt) {
  for_each_particle_simd(store_.size(), rate_finisher(dt));
}

// The modules' after-step hooks (the stress boundaries' reset, the source's section 5).
template <int D>
void Simulation<D>::after_step_hooks() {
  auto scope = timer_.measure(Phase::boundaries);
  const StepView<D> s = view();
  for_each_particle(store_.size(), [&](Index i) { StepModules::after_step(s, i); });
}

// After the corrector: each particle's material model updates its stress (the failure mark
// sets eta, a plastic model returns the stress to its surface). Each particle writes only
// itself.
template <int D>
void Simulation<D>::update_stresses() {
  const auto material_index = store_.integer(Field::material);
  StressUpdate<D> s;
  for (int k = 0; k < StressUpdate<D>::ND; ++k)
    s.deviatoric_stress[k] = store_.real(Field::deviatoric_stress, k).data();
  s.density = store_.real(Field::density).data();
  s.energy = store_.has(Field::energy) ? store_.real(Field::energy).data() : nullptr;
  s.role = store_.integer(Field::role).data();
  if (store_.has(Field::pressure_shift))
    s.pressure_shift = store_.real(Field::pressure_shift).data();
  if (store_.has(Field::log_density)) s.log_density = store_.real(Field::log_density).data();
  if (store_.has(Field::model_state))
    for (int k = 0; k < store_.components(Field::model_state); ++k)
      s.model_state[k] = store_.real(Field::model_state, k).data();
  if (store_.has(Field::failure_mark)) {
    s.failure_mark = store_.real(Field::failure_mark).data();
    s.failure_mode = store_.integer(Field::failure_mode).data();
    s.failure_step = store_.integer(Field::failure_step).data();
  }
  s.step = static_cast<Index>(steps_);
  for_each_stress_update(models_, [&](const auto& by_material) {
    using Model = std::remove_cvref_t<decltype(*by_material.front())>;
    auto scope = timer_.measure(Model::info.phase);
    for_each_particle(store_.size(), [&](Index i) {
      if (const auto* model = by_material[material_index[i]]) model->update(s, i);
    });
  });
}

template <int D>
typename Simulation<D>::Balance Simulation<D>::balance_in_place(Real tolerance, Real time_limit) {
  const Real zeta = effects_.has(Effect::damping) ? parameters_.modules.get(kDampingRate) : 0;
  if (!(zeta > 0))
    throw InputError(
        "the balanced start is a damped relaxation: it needs the effect 'damping' "
        "and physics.damping > 0");
  const Real g = parameters_.gravity.norm();
  if (!(g > 0)) throw InputError("the balanced start balances gravity: physics.gravity is zero");
  const bool damped = parameters_.damped;
  parameters_.damped = true;
  Balance b;
  while (!b.converged && time_ < time_limit) {
    step();
    ++b.steps;
    const StepView<D> s = view();
    b.largest_acceleration = b.largest_speed = 0;
    const auto x0 = vector_field(store_, Field::initial_position);
    for (Index i = 0; i < store_.size(); ++i) {
      Real a2 = 0, v2 = 0;
      for (int d = 0; d < D; ++d) {
        s.x[d][i] = x0[d][i];
        a2 += s.a[d][i] * s.a[d][i];
        v2 += s.v[d][i] * s.v[d][i];
      }
      if (s.held(i) == StepView<D>::all_axes) continue;
      b.largest_acceleration = std::max(b.largest_acceleration, std::sqrt(a2));
      if (std::sqrt(v2) > b.largest_speed) {
        b.largest_speed = std::sqrt(v2);
        b.fastest = store_.integer(Field::id)[i];
        b.fastest_at = store_.position_of(i);
      }
    }
    b.converged =
        b.largest_acceleration <= tolerance * g && b.largest_speed <= tolerance * g / zeta;
  }
  b.time = time_;
  const StepView<D> s = view();
  for (Index i = 0; i < store_.size(); ++i)
    for (int d = 0; d < D; ++d)
      if (!((s.held(i) >> d) & 1)) s.v[d][i] = 0;  // a held axis keeps its prescribed velocity
  parameters_.damped = damped;
  time_ = last_dt_ = first_dt_ = 0;
  steps_ = 0;
  evaluate_rates(0);
  return b;
}

template <int D>
Index Simulation<D>::excavate(Index part, Real level) {
  if (!store_.has(Field::excavation_part))
    throw InternalError("excavate: no excavation parts were assigned");
  const auto parts = store_.integer(Field::excavation_part);
  const auto height = store_.real(Field::initial_position, D - 1);
  std::vector<std::uint8_t> keep(store_.size());
  bool any = false;
  for (Index i = 0; i < store_.size(); ++i) {
    keep[i] = parts[i] != part || height[i] <= level;
    any = any || !keep[i];
  }
  // A gradual release asks every step; most steps remove nothing and need no compaction.
  return any ? store_.remove_unless(keep) : 0;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace iksph
