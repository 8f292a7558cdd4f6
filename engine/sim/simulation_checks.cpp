// What a step is checked for (non-finite values, motion no stable step makes, overlapping
// particles), the sums a run reports (energies, momenta) and the snapshots it continues from.
#include <cmath>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/core/parallel.hpp"
#include "engine/neighbours/pair_loop.hpp"
#include "engine/particles/views.hpp"
#include "engine/sim/simulation.hpp"

namespace iksph {

template <int D>
void Simulation<D>::check_finite() const {
  const auto ids = store_.integer(Field::id);
  for (Field f : store_.enabled_fields()) {
    if (info(f).type != FieldType::real || !info(f).persistent) continue;
    for (int k = 0; k < store_.components(f); ++k) {
      const auto c = store_.real(f, k);
      if (all_finite(c)) continue;
      for (Index i = 0; i < store_.size(); ++i)
        if (!std::isfinite(c[i])) {
          std::ostringstream msg;
          msg << "step " << steps_ << ": particle " << ids[i] << ": " << info(f).name
              << " component " << k << " is " << c[i];
          throw NumericalFault(msg.str());
        }
    }
  }
}

template <int D>
void Simulation<D>::check_motion(Real dt) const {
  const auto vh = vector_field(store_, Field::half_velocity);
  auto move2 = [&](Index i) {
    Real v2 = 0;
    for (int d = 0; d < D; ++d)
      v2 += vh[d][i] * vh[d][i];
    return v2 * dt * dt;
  };
  const Real limit = max_move_distance();
  // The first such particle in id order, so the message does not depend on the storage order.
  const auto ids = store_.integer(Field::id);
  Index worst = -1;
  for (Index i = 0; i < store_.size(); ++i)
    if (move2(i) > limit * limit && (worst < 0 || ids[i] < ids[worst])) worst = i;
  if (worst < 0) return;
  std::ostringstream msg;
  msg << "step " << steps_ << ": particle " << ids[worst] << ": position moved "
      << std::sqrt(move2(worst)) << " m in one step, " << std::sqrt(move2(worst)) / kernel_.h()
      << " h (more than checks.max_move = " << parameters_.checks.max_move
      << " h): the time step is far too large for the motion";
  throw NumericalFault(msg.str());
}

// Pairs closer than overlap_fraction h, found through the step's cell grid, which was sorted
// by the mid-step positions: a particle is now at most half a step's move from there, under
// checks.max_move (1 h by default; check_motion has stopped the run beyond it).
template <int D>
void Simulation<D>::check_overlap() {
  const Real limit = parameters_.checks.overlap_fraction * kernel_.h();
  std::vector<Real> closest(store_.size(), std::numeric_limits<Real>::infinity());
  std::vector<Index> partner(store_.size(), -1);
  const auto role = store_.integer(Field::role);
  const Index fixed = static_cast<Index>(Role::fixed);
  // Failed particles that no longer interact may pass through each other: under `paper` two
  // failed ones (each moves on at its velocity at failure), under `pairwise` any failed one.
  const Real* eta =
      store_.has(Field::failure_mark) ? store_.real(Field::failure_mark).data() : nullptr;
  const bool pairwise = parameters_.coupling == Coupling::pairwise;
  auto interact = [&](Index i, Index j) {
    if (!eta) return true;
    return pairwise ? eta[i] != 0 && eta[j] != 0 : eta[i] != 0 || eta[j] != 0;
  };
  const auto note_pair = [&](Index i, Index j, const Vec<D>&, Real r2) {
    if (role[i] == fixed && role[j] == fixed) return;  // never moved: laid apart
    if (!interact(i, j)) return;
    const Real r = std::sqrt(r2);
    if (r < closest[i]) closest[i] = r, partner[i] = j;
    if (r < closest[j]) closest[j] = r, partner[j] = i;
  };
  for_each_pair_moved(grid_, mid_step_positions(), PositionView<D>(store_), limit, note_pair);
  const auto ids = store_.integer(Field::id);
  Index worst = -1;
  for (Index i = 0; i < store_.size(); ++i)
    if (partner[i] >= 0 && (worst < 0 || closest[i] < closest[worst] ||
                            (closest[i] == closest[worst] && ids[i] < ids[worst])))
      worst = i;
  if (worst < 0) return;
  std::ostringstream msg;
  msg << "step " << steps_ << ": particles " << ids[worst] << " and " << ids[partner[worst]]
      << " overlap: position " << closest[worst] << " m apart, " << closest[worst] / kernel_.h()
      << " h (less than checks.overlap_fraction = " << parameters_.checks.overlap_fraction << " h)";
  throw NumericalFault(msg.str());
}

template <int D>
typename Simulation<D>::Snapshot Simulation<D>::snapshot() const {
  return {store_, time_, last_dt_, first_dt_, steps_, pair_evaluations_};
}

template <int D>
void Simulation<D>::restore(Snapshot s) {
  if (s.particles.enabled_fields() != store_.enabled_fields())
    throw InputError("the saved state has other fields than this scene's simulation");
  for (Field f : store_.enabled_fields())
    if (s.particles.components(f) != store_.components(f))
      throw InputError("the saved state's field '" + std::string(info(f).name) +
                       "' has other components than this scene's simulation");
  store_ = std::move(s.particles);
  check_finite();  // a step only watches the values it writes
  time_ = s.time;
  last_dt_ = s.last_dt;
  first_dt_ = s.first_dt;
  steps_ = s.steps;
  pair_evaluations_ = s.pair_evaluations;
}

template <int D>
Energies Simulation<D>::energies() const {
  Energies out;
  const auto m = store_.real(Field::mass);
  const auto v = vector_field(store_, Field::velocity);
  const auto x = vector_field(store_, Field::position);
  const Real* e = store_.has(Field::energy) ? store_.real(Field::energy).data() : nullptr;
  const bool gravity = effects_.has(Effect::gravity);
  for (Index i = 0; i < store_.size(); ++i) {
    Real v2 = 0, height = 0;
    for (int d = 0; d < D; ++d) {
      v2 += v[d][i] * v[d][i];
      height += parameters_.gravity[d] * x[d][i];
    }
    out.kinetic += Real(0.5) * m[i] * v2;
    if (e) out.internal += m[i] * e[i];
    if (gravity) out.potential -= m[i] * height;
  }
  return out;
}

template <int D>
Vec<D> Simulation<D>::linear_momentum() const {
  Vec<D> p = Vec<D>::Zero();
  const auto m = store_.real(Field::mass);
  const auto v = vector_field(store_, Field::velocity);
  for (Index i = 0; i < store_.size(); ++i)
    for (int d = 0; d < D; ++d)
      p[d] += m[i] * v[d][i];
  return p;
}

template <int D>
Eigen::Matrix<Real, D == 2 ? 1 : 3, 1> Simulation<D>::angular_momentum() const {
  Eigen::Matrix<Real, 3, 1> l = Eigen::Matrix<Real, 3, 1>::Zero();
  const auto m = store_.real(Field::mass);
  const auto v = vector_field(store_, Field::velocity);
  const auto x = vector_field(store_, Field::position);
  for (Index i = 0; i < store_.size(); ++i) {
    Eigen::Matrix<Real, 3, 1> xi = Eigen::Matrix<Real, 3, 1>::Zero(), vi = xi;
    for (int d = 0; d < D; ++d) {
      xi[d] = x[d][i];
      vi[d] = v[d][i];
    }
    l += m[i] * xi.cross(vi);
  }
  if constexpr (D == 2)
    return Eigen::Matrix<Real, 1, 1>(l[2]);
  else
    return l;
}

template void Simulation<2>::check_finite() const;
template void Simulation<3>::check_finite() const;
template void Simulation<2>::check_motion(Real) const;
template void Simulation<3>::check_motion(Real) const;
template void Simulation<2>::check_overlap();
template void Simulation<3>::check_overlap();
template Simulation<2>::Snapshot Simulation<2>::snapshot() const;
template Simulation<3>::Snapshot Simulation<3>::snapshot() const;
template void Simulation<2>::restore(Snapshot);
template void Simulation<3>::restore(Snapshot);
template Energies Simulation<2>::energies() const;
template Energies Simulation<3>::energies() const;
template Vec<2> Simulation<2>::linear_momentum() const;
template Vec<3> Simulation<3>::linear_momentum() const;
template Eigen::Matrix<Real, 1, 1> Simulation<2>::angular_momentum() const;
template Eigen::Matrix<Real, 3, 1> Simulation<3>::angular_momentum() const;

}  // namespace iksph
