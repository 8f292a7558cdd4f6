// Neighbour pairs found through the coloured cell traversal equal an O(N^2) search.
#include <algorithm>
#include <catch2/catch.hpp>

#include "engine/neighbours/brute_force.hpp"
#include "engine/neighbours/pair_loop.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

namespace {

using NeighbourLists = std::vector<std::vector<Index>>;  // by particle id, sorted

template <int D>
NeighbourLists lists_from_cells(ParticleStore<D>& store, Real radius,
                                const std::optional<Box<D>>& core, Real cell_size) {
  CellGrid<D> grid;
  grid.fit(store, cell_size, core);
  grid.sort(store);
  const auto ids = store.integer(Field::id);
  NeighbourLists by_index(store.size());
  // Writing both particles' lists is safe only because the colouring keeps threads apart.
  for_each_pair(grid, PositionView<D>(store), radius, [&](Index i, Index j, const Vec<D>&, Real) {
    by_index[i].push_back(ids[j]);
    by_index[j].push_back(ids[i]);
  });
  NeighbourLists by_id(store.size());
  for (Index i = 0; i < store.size(); ++i) {
    by_id[ids[i]] = by_index[i];
    std::sort(by_id[ids[i]].begin(), by_id[ids[i]].end());
  }
  return by_id;
}

template <int D>
NeighbourLists lists_brute_force(const ParticleStore<D>& store, Real radius) {
  const auto ids = store.integer(Field::id);
  NeighbourLists by_id(store.size());
  for_each_pair_brute_force(PositionView<D>(store), radius,
                            [&](Index i, Index j, const Vec<D>&, Real) {
                              by_id[ids[i]].push_back(ids[j]);
                              by_id[ids[j]].push_back(ids[i]);
                            });
  for (auto& l : by_id)
    std::sort(l.begin(), l.end());
  return by_id;
}

template <int D>
void require_same_pairs(ParticleStore<D> store, Real radius,
                        const std::optional<Box<D>>& core = std::nullopt, Real cell_size = 0) {
  const NeighbourLists expected = lists_brute_force(store, radius);
  const NeighbourLists found =
      lists_from_cells(store, radius, core, cell_size > 0 ? cell_size : radius);
  REQUIRE(found.size() == expected.size());
  for (std::size_t k = 0; k < found.size(); ++k) {
    INFO("particle id " << k);
    REQUIRE(found[k] == expected[k]);  // also catches a pair visited twice
  }
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("cell pairs equal brute force", "[neighbours]", ((int D), D), 2, 3) {
  const Real dx = 0.1;
  const Real radius = 2 * 1.3 * dx;
  const int n = D == 2 ? 24 : 9;
  SECTION("lattice") {
    require_same_pairs(test::lattice<D>(n, dx), radius);
  }
  SECTION("jittered lattice") {
    require_same_pairs(test::lattice<D>(n, dx, 0.3, 7), radius);
  }
  SECTION("uniform random") {
    require_same_pairs(test::uniform_random<D>(D == 2 ? 600 : 800, 1.0, 3), radius);
  }
  SECTION("clustered") {
    require_same_pairs(test::clustered<D>(500, 1.0, 5), radius);
  }
  SECTION("on cell edges and corners") {
    // Spacing radius/2 puts particles exactly on cell faces, edges and corners, and pairs at
    // exactly the support radius, which both searches must exclude alike.
    require_same_pairs(test::lattice<D>(n, radius / 2), radius);
  }
  SECTION("cells wider than the support, far from the origin") {
    // Rows beyond the support across x are skipped and rows cut to fewer columns; a lattice
    // 1e6 m out makes the rounding of the columns' bounds larger than a billionth of a cell.
    ParticleStore<D> store = test::lattice<D>(n, dx, 0.3, 7);
    auto x = store.real(Field::position, 0);
    for (Index i = 0; i < store.size(); ++i)
      x[i] += 1e6;
    require_same_pairs<D>(std::move(store), radius, std::nullopt, 1.7 * radius);
  }
  SECTION("one particle") {
    require_same_pairs(test::lattice<D>(1, dx), radius);
  }
  SECTION("no particle") {
    require_same_pairs(ParticleStore<D>{}, radius);
  }
}

TEMPLATE_TEST_CASE_SIG("particles far outside the core box are clamped and never lost",
                       "[neighbours]", ((int D), D), 2, 3) {
  const Real dx = 0.1;
  const Real radius = 0.26;
  ParticleStore<D> store = test::lattice<D>(D == 2 ? 12 : 6, dx);
  Box<D> core{Vec<D>::Zero(), Vec<D>::Constant(1.1)};
  // Two escaped particles close to each other far away, one far on the other side.
  test::add_at<D>(store, Vec<D>::Constant(1e6));
  test::add_at<D>(store, Vec<D>::Constant(1e6 + 0.05));
  test::add_at<D>(store, Vec<D>::Constant(-3e7));
  require_same_pairs(store, radius, std::optional(core));

  CellGrid<D> grid;
  grid.fit(store, radius, core);
  grid.sort(store);
  CHECK(grid.clamped_count() == 3);
  // The grid stops kMarginCells beyond the core box instead of growing to the escapees.
  const Real span = 1.1 + 2 * CellGrid<D>::kMarginCells * radius;
  CHECK(grid.cell_count() <= std::pow(std::floor(span / radius) + 1, D));
}

TEST_CASE("a non-finite position stops the sort with the particle's id", "[neighbours]") {
  ParticleStore<2> store = test::lattice<2>(3, 0.1);
  store.real(Field::position, 1)[4] = std::numeric_limits<Real>::quiet_NaN();
  CellGrid<2> grid;
  REQUIRE_THROWS_WITH(grid.fit(store, 0.26, std::nullopt),
                      Catch::Contains("particle 4") && Catch::Contains("component 1"));
}
