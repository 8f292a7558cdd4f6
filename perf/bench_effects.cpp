// What each effect costs in the step, and that one switched off costs nothing: the pit's
// 360 x 140 lattice (dx = 0.5 m, h = 1.3 dx) stepped with one effect on at a time.
//   build/release/perf/bench_effects --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
// Counter pairs_ms: the pair-loop phase per step; the rest of the step is sort and updates.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "engine/sim/lattice_fill.hpp"
#include "engine/sim/simulation.hpp"

using namespace iksph;

namespace {

Material soil(bool gruneisen) {
  Material m;
  m.name = "soil";
  m.density = 1800;
  m.youngs_modulus = 2e7;
  m.poisson_ratio = 0.3;
  if (gruneisen) {
    m.model = "mie_gruneisen";
    const Real bulk = m.youngs_modulus / (3 * (1 - 2 * m.poisson_ratio));
    m.set("c0", std::sqrt(bulk / m.density)).set("s", 1.5).set("gamma", 1.0);
  }
  return m;
}

Simulation<2> pit_lattice(EffectSet effects, bool gruneisen) {
  const Real dx = 0.5;
  ParticleStore<2> store;
  fill_box(store, Box<2>{Vec<2>(0, 0), Vec<2>(180, 70)}, dx, FillSpec<2>{0, Role::solid, 1800});
  for (Index i = 0; i < store.size(); ++i)
    store.real(Field::velocity, 0)[i] = 1e-3 * std::sin(store.position_of(i)[1]);
  PhysicsParameters<2> p;
  p.dx = dx;
  p.gravity = Vec<2>(0, -9.81);
  p.modules.set(kDampingRate, 1);
  return Simulation<2>(std::move(store), {soil(gruneisen)}, effects, p);
}

void step_with(benchmark::State& state, EffectSet effects, bool gruneisen = false) {
  omp_set_num_threads(1);
  Simulation<2> sim = pit_lattice(effects, gruneisen);
  for (int s = 0; s < 3; ++s)
    sim.step();  // warm the caches and the sort
  const double pairs_before = sim.timer().seconds(Phase::pairs);
  const long steps_before = sim.steps();
  for (auto _ : state)
    sim.step();
  state.counters["pairs_ms"] =
      1e3 * (sim.timer().seconds(Phase::pairs) - pairs_before) / (sim.steps() - steps_before);
}

void BM_none(benchmark::State& s) {
  step_with(s, {});
}
void BM_gravity(benchmark::State& s) {
  step_with(s, {Effect::gravity});
}
void BM_damping(benchmark::State& s) {
  step_with(s, {Effect::damping});
}
void BM_viscosity(benchmark::State& s) {
  step_with(s, {Effect::viscosity});
}
void BM_artificial_stress(benchmark::State& s) {
  step_with(s, {Effect::artificial_stress});
}
void BM_energy(benchmark::State& s) {
  step_with(s, {Effect::energy}, true);
}
void BM_gradient_correction(benchmark::State& s) {
  step_with(s, {Effect::gradient_correction});
}
void BM_failure_mark(benchmark::State& s) {
  step_with(s, {Effect::failure});
}
void BM_all(benchmark::State& s) {
  step_with(s,
            {Effect::gravity, Effect::damping, Effect::viscosity, Effect::artificial_stress,
             Effect::energy, Effect::gradient_correction, Effect::failure},
            true);
}

}  // namespace

BENCHMARK(BM_none)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_gravity)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_damping)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_viscosity)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_artificial_stress)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_energy)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_gradient_correction)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_failure_mark)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_all)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK_MAIN();
