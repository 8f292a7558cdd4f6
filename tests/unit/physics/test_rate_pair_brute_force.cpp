// RatePair (rate_pair.hpp) taken through the library's traversal (for_each_pair) against an
// all-pairs O(N^2) evaluation of the same rates, written here from the formulas of the header
// of pair_terms.hpp and DESIGN.md 1.2, 1.3 and 1.5: continuity, momentum with the artificial
// viscosity and the artificial stress, energy, velocity gradient, with the coupling that acts
// per pair (pairwise) and without one (none; the paper coupling scales a particle's sums
// after them), with and without the gradient correction's G~ = (M_i + M_j) / 2 G_ij, and the
// corrected formulation's (V_j / rho_i) (Q_i + Q_j - rho_i rho_j (Pi I - R f^n)) G_ij with
// Q = sigma M (engine/physics/formulation.hpp), which has no continuity pair term. The reference
// shares nothing with RatePair but the inputs: its own cubic spline, every ordered pair (i, j), j
// != i, summed from particle i's side only, in index order, with no cut-off test (the kernel and
// its gradient are zero from 2h on, and zero from a coincident partner). So the traversal's pairs,
// its symmetric writes, the kernel's batch pass and the arrangement of each term are all checked.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "engine/neighbours/pair_loop.hpp"
#include "engine/physics/rate_pair.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.1, kH = 1.3 * kDx;
constexpr Real kAlpha = 1.5, kBeta = 0.7;  // unequal, so that swapping them shows
constexpr int kStressExponent = 4;

// DESIGN.md 1.2: W(q) = a_d (2/3 - q^2 + q^3/2) for q < 1, a_d (2 - q)^3 / 6 for 1 <= q < 2,
// 0 beyond; q = r / h, a_2 = 15 / (7 pi h^2), a_3 = 3 / (2 pi h^3).
template <int D>
Real normalisation() {
  return D == 2 ? 15 / (7 * M_PI * kH * kH) : 3 / (2 * M_PI * kH * kH * kH);
}

template <int D>
Real kernel(Real r) {
  const Real q = r / kH, a = normalisation<D>();
  if (q < 1) return a * (Real(2) / 3 - q * q + q * q * q / 2);
  if (q < 2) return a * (2 - q) * (2 - q) * (2 - q) / 6;
  return 0;
}

// g_ij = grad_i W_ij = x_ij / r dW/dr, as x_ij times (dW/dr) / r: a finite factor at r = 0,
// so a coincident partner gives g = 0 and with it no term at all.
template <int D>
Vec<D> kernel_gradient(const Vec<D>& xij) {
  const Real r = xij.norm(), q = r / kH, a = normalisation<D>();
  Real per_r = 0;
  if (q < 1)
    per_r = a / (kH * kH) * (-2 + Real(1.5) * q);
  else if (q < 2)
    per_r = -a / kH * (2 - q) * (2 - q) / (2 * r);
  return xij * per_r;
}

// The rates, one array each: drho, acceleration (D), velocity gradient (D x D, row-major), de.
template <int D>
constexpr int kRateCount = 1 + D + D* D + 1;

template <int D>
using Rates = std::vector<std::vector<Real>>;

// A jittered lattice (144 particles in 2D, 125 in 3D) plus a partner coincident with one of
// them and one at almost exactly the support's radius from another; random mid-step inputs.
template <int D>
struct Inputs {
  static constexpr int NS = symmetric_components<D>;
  ParticleStore<D> store = test::lattice<D>(D == 2 ? 12 : 5, kDx, 0.3, 7);
  CellGrid<D> grid;
  std::vector<Vec<D>> v;
  std::vector<Mat<D>> S, R;  // sigma / rho^2 and the artificial stress, per particle
  std::vector<Mat<D>> M;     // the inverse moment of the gradient correction
  std::vector<Mat<D>> Q;     // sigma M, the corrected formulation's stress
  std::vector<Real> rho, c, eta, volume, inverse_density;
  std::vector<std::vector<Real>> columns;  // the same, one array per component

  Inputs() {
    test::add_at(store, store.position_of(17));
    Vec<D> beyond = store.position_of(40);
    beyond[0] += 2 * kH * (1 - 1e-15);
    test::add_at(store, beyond);
    grid.fit(store, 2 * kH, std::nullopt);
    grid.sort(store);
    const Index n = store.size();
    std::mt19937 rng(11);
    std::uniform_real_distribution<Real> u(-1, 1), unit(0, 1);
    const auto symmetric = [&](Real size) {
      Mat<D> m;
      for (int p = 0; p < D; ++p)
        for (int q = p; q < D; ++q)
          m(p, q) = m(q, p) = size * u(rng);
      return m;
    };
    auto mass = store.real(Field::mass);
    for (Index i = 0; i < n; ++i) {
      Vec<D> vi;
      for (int k = 0; k < D; ++k)
        vi[k] = u(rng);  // m/s: approaching and separating pairs alike
      v.push_back(vi);
      // sigma / rho^2 of the size of Pi_ij here (mu ~ 1 m/s, c ~ 50 m/s, rho ~ 1000), and R
      // f^n of that size too near dx: a wrong term of any of them shows.
      S.push_back(symmetric(0.1));
      R.push_back(symmetric(0.05));
      M.push_back(Mat<D>::Identity() + symmetric(0.2));  // near I, positive definite
      rho.push_back(1000 * (1 + 0.1 * u(rng)));
      c.push_back(50 * (1 + 0.1 * u(rng)));
      eta.push_back(i % 5 == 0 ? 0 : unit(rng));  // some failed, the rest part way
      mass[i] = 10 * (1 + 0.1 * u(rng));
      volume.push_back(mass[i] / rho[i]);
      inverse_density.push_back(1 / rho[i]);
      Q.push_back(S[i] * (rho[i] * rho[i]) * M[i]);
    }
    columns.assign(D + 3 * NS + D * D, std::vector<Real>(n));
    for (Index i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k)
        columns[k][i] = v[i][k];
      for (int p = 0; p < D; ++p)
        for (int q = p; q < D; ++q) {
          columns[D + sym_index<D>(p, q)][i] = S[i](p, q);
          columns[D + NS + sym_index<D>(p, q)][i] = R[i](p, q);
          columns[D + 2 * NS + sym_index<D>(p, q)][i] = M[i](p, q);
        }
      for (int p = 0; p < D; ++p)
        for (int q = 0; q < D; ++q)
          columns[D + 3 * NS + p * D + q][i] = Q[i](p, q);
    }
  }

  RatePairData<D> data(Rates<D>& rates) {
    rates.assign(kRateCount<D>, std::vector<Real>(store.size(), 0));
    RatePairData<D> d;
    for (int k = 0; k < D; ++k) {
      d.v[k] = columns[k].data();
      d.acceleration[k] = rates[1 + k].data();
    }
    for (int k = 0; k < NS; ++k) {
      d.specific_stress[k] = columns[D + k].data();
      d.artificial_stress[k] = columns[D + NS + k].data();
      d.inverse_moment[k] = columns[D + 2 * NS + k].data();
    }
    for (int k = 0; k < D * D; ++k) {
      d.velocity_gradient[k] = rates[1 + D + k].data();
      d.corrected_stress[k] = columns[D + 3 * NS + k].data();
    }
    d.inverse_density = inverse_density.data();
    d.rho = rho.data();
    d.mass = store.real(Field::mass).data();
    d.volume = volume.data();
    d.sound_speed = c.data();
    d.eta = eta.data();
    d.drho = rates[0].data();
    d.denergy = rates[1 + D + D * D].data();
    d.set_smoothing_length(kH);
    d.alpha = kAlpha;
    d.beta = kBeta;
    d.inv_w_dx = 1 / kernel<D>(kDx);
    d.stress_exponent = kStressExponent;
    return d;
  }
};

// The rates of every particle from every other one, i's side only. scale receives, for each
// sum, the sum of its terms' magnitudes: the size its round-off is measured against.
template <int D, class Terms>
Rates<D> all_pairs(const Inputs<D>& in, Rates<D>& scale, std::size_t& pairs_within) {
  const Index n = in.store.size();
  Rates<D> out(kRateCount<D>, std::vector<Real>(n, 0));
  scale.assign(kRateCount<D>, std::vector<Real>(n, 0));
  const auto mass = in.store.real(Field::mass);
  const auto add = [&](int rate, Index i, Real term) {
    out[rate][i] += term;
    scale[rate][i] += std::abs(term);
  };
  pairs_within = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec<D> xij = in.store.position_of(i) - in.store.position_of(j);
      const Real r2 = xij.squaredNorm(), r = std::sqrt(r2);
      if (j > i && r2 < 4 * kH * kH) ++pairs_within;
      const Vec<D> vij = in.v[i] - in.v[j];
      // G_ij = g_ij, or eta_i eta_j g_ij under the pairwise coupling.
      const Real coupling = Terms::coupling == Coupling::pairwise ? in.eta[i] * in.eta[j] : 1;
      const Vec<D> G = coupling * kernel_gradient<D>(xij);
      // The conservative sums take the corrected G~ = (M_i + M_j) / 2 G_ij, the velocity
      // gradient the plain G (corrected per particle afterwards).
      const Vec<D> Gc = Terms::mean_corrected ? Vec<D>(0.5 * (in.M[i] + in.M[j]) * G) : G;
      // The momentum's tensor: S_i + S_j - Pi_ij I + (R_i + R_j) f_ij^n, or the corrected
      // formulation's Q_i + Q_j - rho_i rho_j (Pi_ij I - (R_i + R_j) f_ij^n), with its
      // weight m_j or V_j / rho_i.
      const bool corrected = Terms::corrected;
      const Real densities = corrected ? in.rho[i] * in.rho[j] : 1;
      Mat<D> A = corrected ? Mat<D>(in.Q[i] + in.Q[j]) : Mat<D>(in.S[i] + in.S[j]);
      if (Terms::viscosity && vij.dot(xij) < 0) {
        const Real mu = kH * vij.dot(xij) / (r2 + 0.01 * kH * kH);
        const Real c = (in.c[i] + in.c[j]) / 2, rho = (in.rho[i] + in.rho[j]) / 2;
        const Real Pi = (-kAlpha * c * mu + kBeta * mu * mu) / rho;
        A -= densities * Pi * Mat<D>::Identity();
      }
      if (Terms::artificial_stress)
        A += densities * (in.R[i] + in.R[j]) *
             std::pow(kernel<D>(r) / kernel<D>(kDx), kStressExponent);
      const Real weight = corrected ? in.volume[j] / in.rho[i] : mass[j];
      if (!corrected) add(0, i, mass[j] * vij.dot(Gc));
      const Vec<D> AG = A * (corrected ? G : Gc);
      for (int k = 0; k < D; ++k)
        add(1 + k, i, weight * AG[k]);
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          add(1 + D + a * D + b, i, -(mass[j] / in.rho[j]) * vij[a] * G[b]);
      // The energy takes the momentum's tensor, the "..." of pair_terms.hpp's header included:
      // A : (v_ij (x) G_ij) = v_ij . (A G_ij).
      if (Terms::energy) add(1 + D + D * D, i, -Real(0.5) * weight * vij.dot(AG));
    }
  return out;
}

template <int D, class Terms>
void check_against_all_pairs() {
  Inputs<D> in;
  Rates<D> rates;
  const std::size_t pairs = for_each_pair(in.grid, PositionView<D>(in.store), 2 * kH,
                                          RatePair<D, Terms>{in.data(rates), CubicSpline<D>(kH)});
  Rates<D> scale;
  std::size_t pairs_within = 0;
  const Rates<D> reference = all_pairs<D, Terms>(in, scale, pairs_within);
  REQUIRE(pairs == pairs_within);
  REQUIRE(pairs > static_cast<std::size_t>(
                      5 * in.store.size()));  // 17 partners a particle on average in 2D, 39 in 3D
  for (int r = 0; r < kRateCount<D>; ++r) {
    INFO("rate " << r << " (drho, acceleration, velocity gradient row by row, de)");
    if ((r == kRateCount<D> - 1 && !Terms::energy) || (r == 0 && Terms::corrected)) {
      for (Real value : rates[r])
        REQUIRE(value == 0);
      continue;
    }
    Index nonzero = 0;
    for (Index i = 0; i < in.store.size(); ++i) {
      INFO("particle " << i << ": RatePair " << rates[r][i] << ", all pairs " << reference[r][i]
                       << ", scale " << scale[r][i]);
      // The same terms in another order, each rounded a little otherwise (the kernel's batch
      // pass, the viscosity's shared reciprocal, g_ji = -g_ij): only the summation order and a
      // few ulp a term differ, some 1e-15 of the sum of the terms' magnitudes for the 5-70
      // terms of a sum. 1e-12 of that leaves room; a wrong or missing term is of the size of
      // the scale itself here (every term is of a size), some 1e11 times the tolerance.
      REQUIRE(std::abs(rates[r][i] - reference[r][i]) <= 1e-12 * scale[r][i]);
      nonzero += scale[r][i] > 0;
    }
    // A failed particle (eta 0) has no pairwise terms; every other particle has partners.
    REQUIRE(nonzero >=
            (Terms::coupling == Coupling::pairwise ? in.store.size() * 3 / 4 : in.store.size()));
  }
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("RatePair through the traversal equals an all-pairs evaluation",
                       "[physics][pairs]", ((int D), D), 2, 3) {
  SECTION("no viscosity") {
    check_against_all_pairs<D,
                            PairTerms<false, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("viscosity") {
    check_against_all_pairs<D,
                            PairTerms<true, false, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("energy") {
    check_against_all_pairs<D,
                            PairTerms<false, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("viscosity and energy") {
    check_against_all_pairs<D, PairTerms<true, false, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("artificial stress") {
    check_against_all_pairs<D,
                            PairTerms<false, true, false, Coupling::none, PairGradient::plain>>();
  }
  SECTION("artificial stress, viscosity and energy") {
    check_against_all_pairs<D, PairTerms<true, true, true, Coupling::none, PairGradient::plain>>();
  }
  SECTION("gradient correction, viscosity and energy") {
    check_against_all_pairs<
        D, PairTerms<true, false, true, Coupling::none, PairGradient::mean_corrected>>();
  }
  SECTION("pairwise coupling, every term") {
    check_against_all_pairs<
        D, PairTerms<true, true, true, Coupling::pairwise, PairGradient::mean_corrected>>();
  }
  SECTION("corrected formulation") {
    check_against_all_pairs<
        D, PairTerms<false, false, false, Coupling::none, PairGradient::corrected>>();
  }
  SECTION("corrected formulation, viscosity and energy") {
    check_against_all_pairs<
        D, PairTerms<true, false, true, Coupling::none, PairGradient::corrected>>();
  }
  SECTION("corrected formulation, pairwise coupling, every term") {
    check_against_all_pairs<
        D, PairTerms<true, true, true, Coupling::pairwise, PairGradient::corrected>>();
  }
}
