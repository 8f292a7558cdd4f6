// The structure-of-arrays store: only enabled fields exist, the sort permutes persistent
// fields only, and access to an absent field is refused.
#include <catch2/catch.hpp>

#include "engine/core/error.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

TEST_CASE("a new store holds only the core fields", "[particles]") {
  ParticleStore<2> store = test::lattice<2>(4, 0.1);
  REQUIRE(store.size() == 16);
  REQUIRE(store.real(Field::position, 1).size() == 16);
  for (Field f : {Field::energy, Field::failure_mark, Field::deviatoric_stress}) {
    REQUIRE_FALSE(store.has(f));
    REQUIRE_THROWS_AS(store.real(f), InternalError);
  }
  for (Field f : {Field::failure_mode, Field::excavation_part}) {
    REQUIRE_FALSE(store.has(f));
    REQUIRE_THROWS_AS(store.integer(f), InternalError);
  }
  REQUIRE(store.enabled_fields().size() == 7);
}

TEST_CASE("enabling a field allocates all its components at the current size", "[particles]") {
  ParticleStore<2> store2 = test::lattice<2>(3, 0.1);
  store2.enable(Field::deviatoric_stress);
  for (int c = 0; c < 4; ++c)
    REQUIRE(store2.real(Field::deviatoric_stress, c).size() == 9);
  REQUIRE_THROWS_AS(store2.real(Field::deviatoric_stress, 4), InternalError);

  ParticleStore<3> store3 = test::lattice<3>(2, 0.1);
  const std::size_t before = store3.bytes();
  store3.enable(Field::deviatoric_stress);
  for (int c = 0; c < 6; ++c)
    REQUIRE(store3.real(Field::deviatoric_stress, c).size() == 8);
  REQUIRE(store3.bytes() >= before + 6 * 8 * sizeof(Real));
  store3.add_particle();
  REQUIRE(store3.real(Field::deviatoric_stress, 5).size() == 9);
}

TEST_CASE("permute carries persistent fields and leaves derived ones alone", "[particles]") {
  ParticleStore<2> store = test::lattice<2>(2, 1.0);  // x = 0,1,0,1
  store.enable(Field::half_density);
  auto rate = store.real(Field::half_density);
  for (Index i = 0; i < 4; ++i)
    rate[i] = i;
  const std::vector<Index> new_to_old{3, 2, 1, 0};
  store.permute(new_to_old);
  const auto ids = store.integer(Field::id);
  REQUIRE(std::vector<Index>(ids.begin(), ids.end()) == std::vector<Index>{3, 2, 1, 0});
  REQUIRE(store.real(Field::position, 0)[0] == 1.0);
  REQUIRE(store.real(Field::half_density)[0] == 0.0);  // derived: recomputed, not carried
  REQUIRE_THROWS_AS(store.permute(std::vector<Index>{0, 1}), InternalError);
}
