// Neighbour machinery: sort, cell build, one pair loop, and the ways to thread a pair loop.
//   build/release/perf/bench_neighbours --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// Arguments: /threads. Scenes: the pit's 360 x 140 lattice (h = 1.3 dx, jittered) and a
// 3D lattice of 58^3 = 195,112 particles.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/neighbours/pair_loop.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.5;
constexpr Real kRadius = 2 * 1.3 * kDx;

template <int D>
ParticleStore<D> jittered_lattice(const IVec<D>& n) {
  ParticleStore<D> store;
  std::mt19937 rng(42);
  std::uniform_real_distribution<Real> u(-0.1, 0.1);
  store.reserve(n.prod());
  for (Index k = 0; k < n.prod(); ++k) {
    const Index i = store.add_particle();
    Index rest = k;
    for (int d = 0; d < D; ++d) {
      store.real(Field::position, d)[i] = (rest % n[d] + u(rng)) * kDx;
      rest /= n[d];
    }
    store.real(Field::mass)[i] = 1;
    store.real(Field::density)[i] = 1;
  }
  return store;
}

template <int D>
ParticleStore<D> scene() {
  if constexpr (D == 2)
    return jittered_lattice<2>(IVec<2>(360, 140));
  else
    return jittered_lattice<3>(IVec<3>(58, 58, 58));
}

// A representative pair: a kernel value and gradient, a density sum and an antisymmetric force.
template <int D>
struct DensityAndForce {
  Real* rho;
  std::array<Real*, D> f;
  const Real* mass;
  static Real shape(Real r2) {
    const Real q = 1 - std::sqrt(r2) * (1 / kRadius);
    return q * q * q;
  }
  void operator()(Index i, Index j, const Vec<D>& xij, Real r2) const {
    const Real w = shape(r2);
    rho[i] += mass[j] * w;
    rho[j] += mass[i] * w;
    for (int d = 0; d < D; ++d) {
      const Real fd = xij[d] * w;
      f[d][i] += fd;
      f[d][j] -= fd;
    }
  }
};

// The same pair with atomic updates, for the uncoloured traversal.
template <int D>
struct DensityAndForceAtomic : DensityAndForce<D> {
  void operator()(Index i, Index j, const Vec<D>& xij, Real r2) const {
    const Real w = DensityAndForce<D>::shape(r2);
#pragma omp atomic
    this->rho[i] += this->mass[j] * w;
#pragma omp atomic
    this->rho[j] += this->mass[i] * w;
    for (int d = 0; d < D; ++d) {
      const Real fd = xij[d] * w;
#pragma omp atomic
      this->f[d][i] += fd;
#pragma omp atomic
      this->f[d][j] -= fd;
    }
  }
};

// One-sided: evaluated from both ends, writes i only.
template <int D>
struct DensityAndForceOneSided : DensityAndForce<D> {
  void operator()(Index i, Index j, const Vec<D>& xij, Real r2) const {
    const Real w = DensityAndForce<D>::shape(r2);
    this->rho[i] += this->mass[j] * w;
    for (int d = 0; d < D; ++d)
      this->f[d][i] += xij[d] * w;
  }
};

// The alternative to the library's for_each_pair that BM_pairs_both_sides measures: every
// ordered pair (i, j), i != j, over the full 3^D stencil of each cell, fn writing particle i
// only; cells taken dynamically by the threads, since no two of them write the same
// particle. Returns the number of calls.
template <int D, class PairFn>
std::size_t pairs_from_both_sides(const CellGrid<D>& grid, const PositionView<D>& pos, Real radius,
                                  PairFn&& fn) {
  const Real r2max = radius * radius;
  const IVec<D> dims = grid.dims();
  std::size_t calls = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : calls)
  for (Index cell = 0; cell < grid.cell_count(); ++cell) {
    if (grid.begin(cell) == grid.end(cell)) continue;
    const IVec<D> c = grid.cell_coords(cell);
    constexpr int stencil = D == 2 ? 9 : 27;
    for (int k = 0; k < stencil; ++k) {
      IVec<D> other;
      int code = k;
      for (int d = 0; d < D; ++d) {
        other[d] = c[d] + code % 3 - 1;
        code /= 3;
      }
      if ((other.array() < 0).any() || (other.array() >= dims.array()).any()) continue;
      const Index b = grid.linear(other);
      for (Index i = grid.begin(cell); i < grid.end(cell); ++i) {
        const Vec<D> xi = pos[i];
        for (Index j = grid.begin(b); j < grid.end(b); ++j) {
          if (j == i) continue;
          const Vec<D> xij = xi - pos[j];
          const Real r2 = xij.squaredNorm();
          if (r2 < r2max) {
            fn(i, j, xij, r2);
            ++calls;
          }
        }
      }
    }
  }
  return calls;
}

template <int D>
struct Fixture {
  ParticleStore<D> store = scene<D>();
  CellGrid<D> grid;
  std::vector<Real> rho, f[D];
  Fixture() {
    grid.fit(store, kRadius, std::nullopt);
    grid.sort(store);
    rho.assign(store.size(), 0);
    for (auto& c : f)
      c.assign(store.size(), 0);
  }
  template <class Functor>
  Functor functor() {
    Functor fn{};
    fn.rho = rho.data();
    fn.mass = store.real(Field::mass).data();
    for (int d = 0; d < D; ++d)
      fn.f[d] = f[d].data();
    return fn;
  }
  std::size_t pair_count() {
    std::size_t pairs = 0;
    omp_set_num_threads(1);
    for_each_pair(grid, PositionView<D>(store), kRadius,
                  [&](Index, Index, const Vec<D>&, Real) { ++pairs; });
    return pairs;
  }
};

template <int D>
Fixture<D>& fixture() {
  static Fixture<D> f;
  return f;
}

template <int D>
void report_pairs(benchmark::State& state, std::size_t pairs_per_iteration) {
  state.counters["pairs_per_s"] = benchmark::Counter(
      static_cast<double>(pairs_per_iteration) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(0));
}

template <int D>
void BM_sort(benchmark::State& state) {
  auto& fx = fixture<D>();
  for (auto _ : state) {
    fx.grid.fit(fx.store, kRadius, std::nullopt);
    fx.grid.sort(fx.store);
  }
  state.counters["particles"] = fx.store.size();
}

template <int D>
void BM_cell_fit(benchmark::State& state) {
  auto& fx = fixture<D>();
  for (auto _ : state)
    fx.grid.fit(fx.store, kRadius, std::nullopt);
}

template <int D>
void BM_pairs_coloured(benchmark::State& state) {
  auto& fx = fixture<D>();
  const std::size_t pairs = fx.pair_count();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto fn = fx.template functor<DensityAndForce<D>>();
  for (auto _ : state)
    for_each_pair(fx.grid, PositionView<D>(fx.store), kRadius, fn);
  report_pairs<D>(state, pairs);
}

template <int D>
void BM_pairs_atomic(benchmark::State& state) {
  auto& fx = fixture<D>();
  const std::size_t pairs = fx.pair_count();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto fn = fx.template functor<DensityAndForceAtomic<D>>();
  auto acc = as_accumulating(fn);
  const PositionView<D> pos(fx.store);
  const detail::AsBatched<D, decltype(acc)> batched{acc};
  for (auto _ : state) {
    // Every cell at once, no colours: concurrent writes need atomics.
#pragma omp parallel
    {
      detail::BatchRoom<D> room;
#pragma omp for schedule(dynamic, 8)
      for (Index cell = 0; cell < fx.grid.cell_count(); ++cell)
        detail::batched_pairs_of_cell(fx.grid, pos, fx.grid.cell_coords(cell), kRadius * kRadius,
                                      batched, room);
    }
  }
  report_pairs<D>(state, pairs);
}

// The same half-stencil traversal, all cells in order, without OpenMP.
template <int D>
void BM_pairs_serial(benchmark::State& state) {
  auto& fx = fixture<D>();
  const std::size_t pairs = fx.pair_count();
  auto fn = fx.template functor<DensityAndForce<D>>();
  auto acc = as_accumulating(fn);
  const PositionView<D> pos(fx.store);
  const detail::AsBatched<D, decltype(acc)> batched{acc};
  detail::BatchRoom<D> room;
  for (auto _ : state) {
    for (Index cell = 0; cell < fx.grid.cell_count(); ++cell)
      detail::batched_pairs_of_cell(fx.grid, pos, fx.grid.cell_coords(cell), kRadius * kRadius,
                                    batched, room);
  }
  report_pairs<D>(state, pairs);
}

template <int D>
void BM_pairs_both_sides(benchmark::State& state) {
  auto& fx = fixture<D>();
  const std::size_t pairs = fx.pair_count();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto fn = fx.template functor<DensityAndForceOneSided<D>>();
  for (auto _ : state)
    pairs_from_both_sides(fx.grid, PositionView<D>(fx.store), kRadius, fn);
  report_pairs<D>(state, pairs);
}

// Mean |i - j| over neighbour pairs, before and after the cell sort: how near in memory a
// particle's neighbours are.
template <int D>
void BM_locality(benchmark::State& state) {
  ParticleStore<D> store = scene<D>();
  std::vector<Index> order(store.size());
  for (Index k = 0; k < store.size(); ++k)
    order[k] = k;
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  store.permute(order);
  CellGrid<D> grid;
  auto mean_distance = [&] {
    double sum = 0, count = 0;
    omp_set_num_threads(1);
    for_each_pair(grid, PositionView<D>(store), kRadius,
                  [&](Index i, Index j, const Vec<D>&, Real) {
                    sum += std::abs(static_cast<double>(grid.last_permutation()[i]) -
                                    grid.last_permutation()[j]);
                    ++count;
                  });
    return sum / count;
  };
  grid.fit(store, kRadius, std::nullopt);
  grid.sort(store);
  const double shuffled = mean_distance();
  double sorted = 0;
  for (auto _ : state) {
    grid.fit(store, kRadius, std::nullopt);
    grid.sort(store);
    double s = 0, c = 0;
    for_each_pair(grid, PositionView<D>(store), kRadius,
                  [&](Index i, Index j, const Vec<D>&, Real) {
                    s += std::abs(static_cast<double>(i) - j);
                    ++c;
                  });
    sorted = s / c;
  }
  state.counters["mean_index_distance_shuffled"] = shuffled;
  state.counters["mean_index_distance_sorted"] = sorted;
}

}  // namespace

BENCHMARK(BM_sort<2>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_cell_fit<2>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_pairs_coloured<2>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_atomic<2>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_serial<2>)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_both_sides<2>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_locality<2>)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sort<3>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_cell_fit<3>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_pairs_coloured<3>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_atomic<3>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_serial<3>)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_pairs_both_sides<3>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
