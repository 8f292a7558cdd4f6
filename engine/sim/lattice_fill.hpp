// Fills regions with a square (cubic) lattice of particles: the initial particle set of bodies
// and boundary layers, each particle carrying rho0 dx^D. Two ways to lay the lattice:
//   bodies  each box its own, from its lower corner: lower + (k + 1/2) dx (the source's). A box
//           whose sides are not whole multiples of dx then ends off the lattice of the next,
//           and particles of neighbouring bodies sit closer or further apart than dx;
//   shared  one lattice for the whole scene, anchored at the origin: the sites (m + 1/2) dx
//           that lie in [lower, upper) on every axis, so neighbouring bodies tile without a
//           seam at any spacing (their edges become steps of dx).
// Where every box side is a multiple of dx from the origin the two lay the same sites.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/core/box.hpp"
#include "engine/particles/particle_store.hpp"
#include "engine/sim/lattice.hpp"
#include "engine/sim/parameters.hpp"

namespace iksph {

template <int D>
struct FillSpec {
  Index material = 0;
  Role role = Role::solid;
  Real density = 0;  // rho0 of the material
};

// Lattice sites of the box, counted per axis; the region covered is lower + n dx.
template <int D>
IVec<D> lattice_counts(const Box<D>& box, Real dx) {
  IVec<D> n;
  for (int d = 0; d < D; ++d)
    n[d] = static_cast<Index>(std::llround((box.upper[d] - box.lower[d]) / dx));
  return n;
}

// The sites of a box: origin + (first + k + 1/2) dx for k = 0 .. count - 1 on each axis.
template <int D>
struct LatticeSites {
  Vec<D> origin;
  IVec<D> first, count;
};

template <int D>
LatticeSites<D> lattice_sites(const Box<D>& box, Real dx, Lattice lattice) {
  LatticeSites<D> s;
  if (lattice == Lattice::bodies) {
    s.origin = box.lower;
    s.first = IVec<D>::Zero();
    s.count = lattice_counts(box, dx);
    return s;
  }
  s.origin = Vec<D>::Zero();
  for (int d = 0; d < D; ++d) {
    s.first[d] = first_shared_site(box.lower[d], dx);
    s.count[d] = std::max<Index>(0, first_shared_site(box.upper[d], dx) - s.first[d]);
  }
  return s;
}

// Appends a particle at every lattice site of the box for which keep(x) holds.
template <int D, class Keep>
Index fill_box_if(ParticleStore<D>& store, const Box<D>& box, Real dx, const FillSpec<D>& spec,
                  Keep&& keep, Lattice lattice = Lattice::bodies) {
  const LatticeSites<D> sites = lattice_sites(box, dx, lattice);
  const IVec<D>& n = sites.count;
  const Real mass = spec.density * std::pow(dx, D);
  Index added = 0;
  for (Index k = 0; k < n.prod(); ++k) {
    Vec<D> x;
    Index rest = k;
    for (int d = 0; d < D; ++d) {
      x[d] = sites.origin[d] + (sites.first[d] + rest % n[d] + Real(0.5)) * dx;
      rest /= n[d];
    }
    if (!keep(x)) continue;
    const Index i = store.add_particle();
    for (int d = 0; d < D; ++d)
      store.real(Field::position, d)[i] = x[d];
    store.real(Field::mass)[i] = mass;
    store.real(Field::density)[i] = spec.density;
    store.integer(Field::material)[i] = spec.material;
    store.integer(Field::role)[i] = static_cast<Index>(spec.role);
    ++added;
  }
  return added;
}

template <int D>
Index fill_box(ParticleStore<D>& store, const Box<D>& box, Real dx, const FillSpec<D>& spec,
               Lattice lattice = Lattice::bodies) {
  return fill_box_if(
      store, box, dx, spec, [](const Vec<D>&) { return true; }, lattice);
}

}  // namespace iksph
