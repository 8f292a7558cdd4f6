// Per-particle loops, threaded here so that physics code holds no OpenMP.
#pragma once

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

// Max over particles of value(i); deterministic (max is order-independent).
template <class Fn>
Real max_over_particles(Index n, Fn&& value, Real start) {
  Real result = start;
#pragma omp parallel for schedule(static) reduction(max : result)
  for (Index i = 0; i < n; ++i) {
    const Real v = value(i);
    if (v > result) result = v;
  }
  return result;
}

// How many particles satisfy the predicate (which may also write particle i's own data).
template <class Fn>
Index count_particles(Index n, Fn&& predicate) {
  Index count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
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
