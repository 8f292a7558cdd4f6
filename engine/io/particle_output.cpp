#include "engine/io/particle_output.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstring>
#include <numeric>

#include "engine/core/tensor.hpp"

namespace iksph {

namespace {

template <int D>
std::vector<Index> id_order(const ParticleStore<D>& store) {
  std::vector<Index> order(store.size());
  std::iota(order.begin(), order.end(), 0);
  const auto ids = store.integer(Field::id);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return ids[a] < ids[b]; });
  return order;
}

// Total stress sigma = -p I + tau as a 3 x 3 tensor (plane strain keeps sigma_zz).
template <int D>
Mat3 total_stress(const Simulation<D>& sim, Index i) {
  constexpr int ND = component_count(FieldShape::deviatoric, D);
  Real t[ND];
  for (int k = 0; k < ND; ++k)
    t[k] = sim.particles().real(Field::deviatoric_stress, k)[i];
  Mat3 s = deviatoric_matrix<D>(t);
  s.diagonal().array() -= sim.pressure(i);
  return s;
}

}  // namespace

// Component c of Field::model_state by the names the scene's models give it ("a/b" when two
// models give it different names).
template <int D>
std::string model_state_name(const Simulation<D>& sim, int c) {
  std::string name;
  for (const ConstitutiveModel& m : sim.models()) {
    if (static_cast<int>(m.info().state.size()) <= c) continue;
    const std::string_view own = m.info().state[c].name;
    if (name.empty())
      name = own;
    else if (("/" + name + "/").find("/" + std::string(own) + "/") == std::string::npos)
      name += "/" + std::string(own);
  }
  return name;
}

template <int D>
ParticleOutput particle_output(const Simulation<D>& sim) {
  const auto& s = sim.particles();
  const std::vector<Index> order = id_order(s);
  const std::size_t n = order.size();
  ParticleOutput out;
  out.points.resize(3 * n, 0.0);
  auto add_int = [&](const std::string& name, Field f) {
    OutputArray a{name, 1, true, {}, {}};
    for (Index i : order)
      a.ints.push_back(s.integer(f)[i]);
    out.arrays.push_back(std::move(a));
  };
  auto add_real = [&](const std::string& name, int components, auto value) {
    OutputArray a{name, components, false, {}, {}};
    a.real.reserve(n * components);
    for (Index i : order)
      for (int c = 0; c < components; ++c)
        a.real.push_back(value(i, c));
    out.arrays.push_back(std::move(a));
  };
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < D; ++d)
      out.points[3 * k + d] = s.real(Field::position, d)[order[k]];

  add_int("id", Field::id);
  add_int("material", Field::material);
  add_int("role", Field::role);
  if (s.has(Field::failure_mark)) {
    add_real("eta", 1, [&](Index i, int) { return s.real(Field::failure_mark)[i]; });
    add_int("failure_mode", Field::failure_mode);
    add_int("failure_step", Field::failure_step);
  }
  add_real("velocity", 3,
           [&](Index i, int c) { return c < D ? s.real(Field::velocity, c)[i] : 0.0; });
  add_real("displacement", 3, [&](Index i, int c) {
    return c < D ? s.real(Field::position, c)[i] - s.real(Field::initial_position, c)[i] : 0.0;
  });
  add_real("density", 1, [&](Index i, int) { return s.real(Field::density)[i]; });
  // The models' state, one array per component, named as the models name them.
  if (s.has(Field::model_state))
    for (int c = 0; c < s.components(Field::model_state); ++c)
      add_real(model_state_name(sim, c), 1,
               [&, c](Index i, int) { return s.real(Field::model_state, c)[i]; });
  add_real("pressure", 1, [&](Index i, int) { return sim.pressure(i); });
  // Voigt order xx, yy, zz, xy, yz, zx, as ParaView's tensor arrays expect.
  add_real("stress", 6, [&](Index i, int c) {
    const Mat3 st = total_stress(sim, i);
    constexpr int rows[6] = {0, 1, 2, 0, 1, 0}, cols[6] = {0, 1, 2, 1, 2, 2};
    return st(rows[c], cols[c]);
  });
  add_real("max_principal_stress", 1, [&](Index i, int) {
    Eigen::SelfAdjointEigenSolver<Mat3> eigen;
    eigen.computeDirect(total_stress(sim, i), Eigen::EigenvaluesOnly);
    return eigen.eigenvalues().maxCoeff();
  });
  return out;
}

template <int D>
std::uint64_t state_hash(const Simulation<D>& sim) {
  const auto& s = sim.particles();
  const std::vector<Index> order = id_order(s);
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k)
      h = (h ^ p[k]) * 1099511628211ull;
  };
  for (Index i : order)
    for (Field f : s.enabled_fields()) {
      if (!info(f).persistent) continue;
      if (info(f).type == FieldType::integer) {
        mix(&s.integer(f)[i], sizeof(Index));
      } else {
        for (int c = 0; c < s.components(f); ++c)
          mix(&s.real(f, c)[i], sizeof(Real));
      }
    }
  return h;
}

template ParticleOutput particle_output(const Simulation<2>&);
template ParticleOutput particle_output(const Simulation<3>&);
template std::uint64_t state_hash(const Simulation<2>&);
template std::uint64_t state_hash(const Simulation<3>&);

}  // namespace iksph
