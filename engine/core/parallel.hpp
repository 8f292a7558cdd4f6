// Per-particle loops, threaded here so that physics code holds no OpenMP.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "engine/core/types.hpp"

namespace iksph {

template <class Fn>
void for_each_particle(Index n, Fn&& fn) {
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    fn(i);
}

// The same, for a body the compiler is to run in vector lanes, several particles at once
// (branches become selects): fn(i) must read and write particle i's data only. Flattened,
// because a body left as a call cannot be vectorised.
template <class Fn>
[[gnu::flatten]] void for_each_particle_simd(Index n, Fn&& fn) {
#pragma omp parallel for simd schedule(static)
  for (Index i = 0; i < n; ++i)
    fn(i);
}

// Max over particles of value(i); deterministic (max is order-independent).
// In vector lanes, as for_each_particle_simd.
template <class Fn>
[[gnu::flatten]] Real max_over_particles(Index n, Fn&& value, Real start) {
  Real result = start;
#pragma omp parallel for simd schedule(static) reduction(max : result)
  for (Index i = 0; i < n; ++i) {
    const Real v = value(i);
    result = v > result ? v : result;
  }
  return result;
}

// Two maxima over particles in one pass: values(i) returns particle i's pair.
template <class Fn>
[[gnu::flatten]] std::array<Real, 2> two_maxima_over_particles(Index n, Fn&& values,
                                                               std::array<Real, 2> start) {
  Real first = start[0], second = start[1];
#pragma omp parallel for simd schedule(static) reduction(max : first, second)
  for (Index i = 0; i < n; ++i) {
    const std::array<Real, 2> v = values(i);
    first = v[0] > first ? v[0] : first;
    second = v[1] > second ? v[1] : second;
  }
  return {first, second};
}

// A per-particle pass that also reports on what it did: a sum and a maximum over particles.
// The sum's order depends on the thread count, so it suits sums that order cannot change,
// such as all_finite's zeros and NaN; the maximum starts at 0, for values that are not
// negative.
struct SumAndMax {
  Real sum = 0, max = 0;
};

template <class Fn>
[[gnu::flatten]] SumAndMax sum_and_max_over_particles(Index n, Fn&& fn) {
  Real sum = 0, largest = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : sum) reduction(max : largest)
  for (Index i = 0; i < n; ++i) {
    const SumAndMax r = fn(i);
    sum += r.sum;
    largest = r.max > largest ? r.max : largest;
  }
  return {sum, largest};
}

// How many particles satisfy the predicate (which may also write particle i's own data); in
// vector lanes, as for_each_particle_simd.
template <class Fn>
[[gnu::flatten]] Index count_particles(Index n, Fn&& predicate) {
  Index count = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : count)
  for (Index i = 0; i < n; ++i)
    count += predicate(i) ? 1 : 0;
  return count;
}

// Whether every value is finite, in one vectorised pass: x - x is 0 for a finite x and NaN for
// an infinite or NaN one, and a NaN stays NaN through the sum.
inline bool all_finite(std::span<const Real> values) {
  Real sum = 0;
  const std::size_t n = values.size();
  const Real* x = values.data();
#pragma omp parallel for simd schedule(static) reduction(+ : sum)
  for (std::size_t i = 0; i < n; ++i)
    sum += x[i] - x[i];
  return sum == 0;
}

}  // namespace iksph
