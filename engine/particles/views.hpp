// Small views of the store for hot loops: raw restrict pointers built once per pass.
#pragma once

#include <array>

#include "engine/core/types.hpp"
#include "engine/particles/particle_store.hpp"

namespace iksph {

template <int D>
struct PositionView {
  std::array<const Real* __restrict, D> x{};
  Index size = 0;

  explicit PositionView(const ParticleStore<D>& store) : size(store.size()) {
    for (int d = 0; d < D; ++d)
      x[d] = store.real(Field::position, d).data();
  }
  Vec<D> operator[](Index i) const {
    Vec<D> p;
    for (int d = 0; d < D; ++d)
      p[d] = x[d][i];
    return p;
  }
};

// The D component arrays of a vector field.
template <int D>
std::array<Real*, D> vector_field(ParticleStore<D>& s, Field f) {
  std::array<Real*, D> out;
  for (int d = 0; d < D; ++d)
    out[d] = s.real(f, d).data();
  return out;
}

template <int D>
std::array<const Real*, D> vector_field(const ParticleStore<D>& s, Field f) {
  std::array<const Real*, D> out;
  for (int d = 0; d < D; ++d)
    out[d] = s.real(f, d).data();
  return out;
}

}  // namespace iksph
