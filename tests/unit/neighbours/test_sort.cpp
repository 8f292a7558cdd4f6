// The cell sort: results do not depend on the input order (to the bit: within a cell the
// particles go by id), ids survive, removal is exact.
#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "engine/neighbours/pair_loop.hpp"
#include "tests/support/pair_sums.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

namespace {

// Density by particle id after sorting and one pair loop.
template <int D>
std::vector<Real> density_by_id(ParticleStore<D>& store, Real radius) {
  CellGrid<D> grid;
  grid.fit(store, radius, std::nullopt);
  grid.sort(store);
  test::PairSums sums = test::make_sums(store);
  for_each_pair(grid, PositionView<D>(store), radius,
                test::PairSumFunctor<D>{sums, store.real(Field::mass).data(), radius});
  std::vector<Real> by_id(store.size());
  const auto ids = store.integer(Field::id);
  for (Index i = 0; i < store.size(); ++i)
    by_id[ids[i]] = sums.density[i];
  return by_id;
}

template <int D>
ParticleStore<D> shuffled(const ParticleStore<D>& store, unsigned seed) {
  std::vector<Index> order(store.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  ParticleStore<D> copy = store;
  copy.permute(order);
  return copy;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("sorted results do not depend on the input order", "[neighbours][sort]",
                       ((int D), D), 2, 3) {
  const Real radius = 0.26;
  ParticleStore<D> original = test::lattice<D>(D == 2 ? 30 : 10, 0.1, 0.3, 23);
  const std::vector<Real> reference = density_by_id(original, radius);
  for (unsigned seed : {1u, 2u, 3u}) {
    ParticleStore<D> other = shuffled(original, seed);
    const std::vector<Real> got = density_by_id(other, radius);
    // Cells, and the ids within them, fix the order of every sum: the same bits.
    for (std::size_t k = 0; k < got.size(); ++k)
      REQUIRE(got[k] == reference[k]);
  }
}

TEST_CASE("the sort keeps each particle's fields together and groups columns by id",
          "[neighbours][sort]") {
  ParticleStore<2> store = shuffled(test::uniform_random<2>(500, 1.0, 29), 5);
  store.enable(Field::energy);
  auto energy = store.real(Field::energy);
  auto ids = store.integer(Field::id);
  for (Index i = 0; i < store.size(); ++i)
    energy[i] = 10.0 * ids[i] + store.position_of(i)[0];
  CellGrid<2> grid;
  grid.fit(store, 0.1, std::nullopt);
  grid.sort(store);
  energy = store.real(Field::energy);
  ids = store.integer(Field::id);
  std::vector<Index> seen(store.size(), 0);
  for (Index i = 0; i < store.size(); ++i) {
    REQUIRE(energy[i] == 10.0 * ids[i] + store.position_of(i)[0]);
    ++seen[ids[i]];
  }
  REQUIRE(std::all_of(seen.begin(), seen.end(), [](Index c) { return c == 1; }));
  constexpr int n = CellGrid<2>::kColumnsPerCell;
  for (Index c = 0; c < grid.cell_count(); ++c) {
    const IVec<2> coords = grid.cell_coords(c);
    const Index row = grid.linear(IVec<2>(0, coords[1])) * n;
    REQUIRE(grid.column_begin(row + coords[0] * n) == grid.begin(c));
    REQUIRE(grid.column_end(row + coords[0] * n + n - 1) == grid.end(c));
    for (int k = 0; k < n; ++k) {
      const Index column = coords[0] * n + k;
      for (Index i = grid.column_begin(row + column); i < grid.column_end(row + column); ++i) {
        const Vec<2> x = store.position_of(i);
        REQUIRE(grid.linear(grid.coords_of(x)) == c);
        REQUIRE(grid.column_of(x[0]) == column);
        if (i > grid.column_begin(row + column)) REQUIRE(ids[i - 1] < ids[i]);
      }
    }
  }
}

TEST_CASE("removing particles keeps the others and their ids", "[particles][sort]") {
  ParticleStore<3> store = test::lattice<3>(6, 0.1);
  std::vector<std::uint8_t> keep(store.size());
  const auto ids = store.integer(Field::id);
  for (Index i = 0; i < store.size(); ++i)
    keep[i] = ids[i] % 3 != 0;
  std::vector<Vec<3>> kept_positions;
  for (Index i = 0; i < store.size(); ++i)
    if (keep[i]) kept_positions.push_back(store.position_of(i));

  const Index removed = store.remove_unless(keep);
  REQUIRE(removed == 72);
  REQUIRE(store.size() == 216 - 72);
  const auto after = store.integer(Field::id);
  for (Index i = 0; i < store.size(); ++i) {
    REQUIRE(after[i] % 3 != 0);
    REQUIRE(store.position_of(i) == kept_positions[i]);
  }
  // New particles never reuse a removed particle's id.
  REQUIRE(store.integer(Field::id)[store.add_particle()] == 216);
}
