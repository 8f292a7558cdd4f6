// The coloured, symmetric pair loop: bit-identical for any thread count and between plain
// and batched functors, equal to a brute-force reference to round-off, each pair exactly
// once, exact momentum balance; and its vector distance test against the scalar one.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/neighbours/brute_force.hpp"
#include "engine/neighbours/pair_loop.hpp"
#include "tests/support/pair_sums.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

namespace {

// PairSumFunctor taken through the batched traversal; prepare() stores r for the pairs.
template <int D>
struct BatchedPairSums {
  test::PairSumFunctor<D> inner;
  struct Own {};
  Own own(Index) const { return {}; }
  void flush(Own&, Index) const {}
  void prepare(PairBatch<D>& b) const {
    for (Index p = 0; p < b.size; ++p)
      b.r[p] = std::sqrt(b.r2[p]), b.gradient_factor[p] = -b.r[p];
  }
  void operator()(Own&, Index i, const BatchedPair<D>& p) const {
    inner(i, p.j, p.xij, p.r2);
    // Prepared values that belong to another pair spoil i's sum (Catch is not thread-safe).
    if (p.r != std::sqrt(p.r2) || p.gradient_factor != -p.r || p.r2 != p.xij.squaredNorm())
      inner.out.density[i] = std::numeric_limits<Real>::quiet_NaN();
  }
};
static_assert(BatchedPairFn<BatchedPairSums<2>, 2>);
static_assert(!BatchedPairFn<test::PairSumFunctor<2>, 2>);

template <int D>
test::PairSums coloured_sums(const ParticleStore<D>& store, const CellGrid<D>& grid, Real radius,
                             int threads, bool batched = false) {
  test::PairSums sums = test::make_sums(store);
  const test::PairSumFunctor<D> fn{sums, store.real(Field::mass).data(), radius};
  omp_set_num_threads(threads);
  if (batched)
    for_each_pair(grid, PositionView<D>(store), radius, BatchedPairSums<D>{fn});
  else
    for_each_pair(grid, PositionView<D>(store), radius, fn);
  omp_set_num_threads(omp_get_num_procs());
  return sums;
}

template <int D>
void check_pair_loop(ParticleStore<D> store, Real radius) {
  // Masses differ so that a swapped i and j would show.
  auto mass = store.real(Field::mass);
  for (Index i = 0; i < store.size(); ++i)
    mass[i] = 1 + 0.01 * (i % 17);
  CellGrid<D> grid;
  grid.fit(store, radius, std::nullopt);
  grid.sort(store);
  mass = store.real(Field::mass);  // the sort replaced the arrays: views taken before are stale

  const test::PairSums one = coloured_sums(store, grid, radius, 1);
  for (int threads : {2, 3, 4}) {
    INFO(threads << " threads");
    const test::PairSums many = coloured_sums(store, grid, radius, threads);
    REQUIRE(many.density == one.density);  // bit for bit
    REQUIRE(many.force_x == one.force_x);
    REQUIRE(many.force_y == one.force_y);
  }

  // A batched functor gets the same pairs in the same order: the same sums to the bit.
  for (int threads : {1, 2, 3}) {
    INFO(threads << " threads, batched");
    const test::PairSums batched = coloured_sums(store, grid, radius, threads, true);
    REQUIRE(batched.density == one.density);
    REQUIRE(batched.force_x == one.force_x);
    REQUIRE(batched.force_y == one.force_y);
  }

  test::PairSums serial = test::make_sums(store);
  for_each_pair_brute_force(PositionView<D>(store), radius,
                            test::PairSumFunctor<D>{serial, mass.data(), radius});
  // Same terms in another order: round-off of a sum of ~50 positive terms, far below 1e-12.
  for (Index i = 0; i < store.size(); ++i) {
    REQUIRE(one.density[i] == Approx(serial.density[i]).epsilon(1e-12));
    REQUIRE(one.force_x[i] == Approx(serial.force_x[i]).epsilon(1e-12).margin(1e-12));
  }

  Real sum_x = 0, sum_y = 0, scale = 0;
  for (Index i = 0; i < store.size(); ++i) {
    sum_x += one.force_x[i];
    sum_y += one.force_y[i];
    scale += std::abs(one.force_x[i]) + std::abs(one.force_y[i]);
  }
  // Each pair adds +f and -f exactly, so only the summation's round-off remains.
  REQUIRE(std::abs(sum_x) <= 1e-13 * scale);
  REQUIRE(std::abs(sum_y) <= 1e-13 * scale);
}

}  // namespace

// Each particle's partners, as a traversal hands them over: its functor may write both i and
// j (no other thread holds either).
namespace test_partners {
using Partners = std::vector<std::vector<Index>>;
template <int D>
auto record(Partners& partners) {
  return [&partners](Index i, Index j, const Vec<D>&, Real) {
    partners[i].push_back(j);
    partners[j].push_back(i);
  };
}
}  // namespace test_partners

TEMPLATE_TEST_CASE_SIG("coloured pair loop is thread-count independent", "[neighbours][pairs]",
                       ((int D), D), 2, 3) {
  const Real dx = 0.1;
  const Real radius = 2.6 * dx;
  check_pair_loop(test::lattice<D>(D == 2 ? 40 : 12, dx, 0.25, 11), radius);
  check_pair_loop(test::clustered<D>(1500, 1.0, 13), radius);
}

TEMPLATE_TEST_CASE_SIG("each pair is visited exactly once", "[neighbours][pairs]", ((int D), D), 2,
                       3) {
  const Real radius = 0.26;
  ParticleStore<D> store = test::lattice<D>(D == 2 ? 30 : 10, 0.1, 0.2, 17);
  CellGrid<D> grid;
  grid.fit(store, radius, std::nullopt);
  grid.sort(store);
  // Each particle's partners, as the traversal hands them over and as the O(N^2) reference
  // finds them.
  test_partners::Partners brute(store.size()), coloured(store.size());
  for_each_pair_brute_force(PositionView<D>(store), radius, test_partners::record<D>(brute));
  const std::size_t calls =
      for_each_pair(grid, PositionView<D>(store), radius, test_partners::record<D>(coloured));
  std::size_t brute_pairs = 0;
  for (Index i = 0; i < store.size(); ++i) {
    std::sort(brute[i].begin(), brute[i].end());
    std::sort(coloured[i].begin(), coloured[i].end());
    brute_pairs += brute[i].size();
  }
  brute_pairs /= 2;
  REQUIRE(brute_pairs > 0);
  REQUIRE(calls == brute_pairs);
  // The same partners for every particle, none twice: every pair once, seen from both ends.
  for (Index i = 0; i < store.size(); ++i)
    REQUIRE(coloured[i] == brute[i]);
}

TEMPLATE_TEST_CASE_SIG("pairs of particles moved since the sort equal brute force",
                       "[neighbours][pairs]", ((int D), D), 2, 3) {
  // The overlap check's search (Simulation::check_overlap): a radius of a fifth of the cells,
  // the particles moved by up to 0.35 of a cell since the sort, across columns and rows.
  // for_each_pair on the moved positions themselves loses pairs here (the rows are cut to
  // the reach of the positions the grid was sorted by).
  const Real cell = 0.26, radius = 0.05;
  ParticleStore<D> keys = test::lattice<D>(D == 2 ? 30 : 10, 0.1, 0.2, 23);
  CellGrid<D> grid;
  grid.fit(keys, cell, std::nullopt);
  grid.sort(keys);
  ParticleStore<D> moved = keys;
  std::mt19937 rng(31);
  std::uniform_real_distribution<Real> step(-0.35 * cell / std::sqrt(Real(D)),
                                            0.35 * cell / std::sqrt(Real(D)));
  for (int d = 0; d < D; ++d)
    for (Real& x : moved.real(Field::position, d))
      x += step(rng);
  test_partners::Partners brute(keys.size()), found(keys.size());
  for_each_pair_brute_force(PositionView<D>(moved), radius, test_partners::record<D>(brute));
  for_each_pair_moved(grid, PositionView<D>(keys), PositionView<D>(moved), radius,
                      test_partners::record<D>(found));
  std::size_t brute_pairs = 0;
  for (Index i = 0; i < keys.size(); ++i) {
    std::sort(brute[i].begin(), brute[i].end());
    std::sort(found[i].begin(), found[i].end());
    brute_pairs += brute[i].size();
    REQUIRE(found[i] == brute[i]);  // also catches a pair visited twice
  }
  REQUIRE(brute_pairs / 2 > 20);  // enough close pairs to lose some
}

TEST_CASE("the vector distance test keeps what the scalar one keeps, in order, to the bit",
          "[neighbours][pairs]") {
  // Particles on a half-spacing lattice, jittered or not, so that some distances equal the
  // radius exactly (a tie the strict test must refuse in both forms); every range length from
  // 0 to 40 from every third start, so every masked tail of the eight-wide form is met.
  for (const Real jitter : {0.0, 0.3}) {
    ParticleStore<2> store = test::lattice<2>(12, 0.5, jitter, 5);
    const PositionView<2> pos(store);
    const Real r2max = 1.0;  // radius 1: the lattice neighbours two spacings away tie
    for (Index i = 0; i < store.size(); i += 7)
      for (Index begin = 0; begin < 60; begin += 3)
        for (Index length = 0; length <= 40 && begin + length <= store.size(); ++length) {
          const Index end = begin + length, offset = 5;  // kept entries go after 5 others
          const Index room = offset + length + kWithinSupportSlack;
          const Index guard = 16;
          std::vector<Index> partner_s(room + guard, -7), partner_v(room + guard, -7);
          std::vector<Real> r2_s(room + guard, -7), r2_v(room + guard, -7);
          const Vec<2> xi = pos[i];
          const Index n_s = append_within_scalar<2>(pos, xi, begin, end, r2max, partner_s.data(),
                                                    r2_s.data(), offset);
          const Index n_v =
              append_within<2>(pos, xi, begin, end, r2max, partner_v.data(), r2_v.data(), offset);
          REQUIRE(n_v == n_s);
          for (Index k = offset; k < n_s; ++k) {
            REQUIRE(partner_v[k] == partner_s[k]);
            REQUIRE(r2_v[k] == r2_s[k]);  // bit for bit
          }
          for (Index k = 0; k < offset; ++k)  // what was there before is kept
            REQUIRE(partner_v[k] == -7);
          for (Index k = room; k < room + guard; ++k)  // nothing written past the slack
            REQUIRE((partner_v[k] == -7 && r2_v[k] == -7));
        }
  }
  if (!IKSPH_WITHIN_SUPPORT_AVX512)
    WARN("this build has no AVX-512: the scalar form was compared with itself");
}
