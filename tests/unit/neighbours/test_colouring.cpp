// The C08 cell pairs scheduled in slabs: two slabs of one parity never write a common cell
// (they run on different threads), every base is visited once, and every pair of neighbouring
// cells is handled exactly once. Checked exhaustively over several grid shapes.
#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "engine/neighbours/colouring.hpp"

using namespace iksph;

namespace {

template <int D>
Index linear(const IVec<D>& c, const IVec<D>& dims) {
  Index k = c[D - 1];
  for (int d = D - 2; d >= 0; --d)
    k = k * dims[d] + c[d];
  return k;
}

template <int D>
bool inside(const IVec<D>& c, const IVec<D>& dims) {
  return (c.array() >= 0).all() && (c.array() < dims.array()).all();
}

template <int D>
void check_grid(const IVec<D>& dims) {
  INFO("grid " << dims.transpose());
  std::map<std::pair<Index, Index>, int> visits;  // unordered cell pair -> times handled
  using Slabs = SlabSchedule<D>;
  std::set<Index> bases_seen;
  for (int parity = 0; parity < Slabs::parity_count; ++parity) {
    std::map<Index, Index> writer;  // cell -> the slab of this parity that writes it
    for (Index j = 0; j < Slabs::slabs_of_parity(dims, parity); ++j) {
      const Index slab = Slabs::slab(parity, j);
      REQUIRE(slab % 2 == parity);
      for (Index k = 0; k < Slabs::bases_per_slab(dims); ++k) {
        const IVec<D> base = Slabs::base(dims, slab, k);
        REQUIRE(inside<D>(base, dims));
        REQUIRE(bases_seen.insert(linear<D>(base, dims)).second);
        for (const auto& [s, t] : C08<D>::cell_pairs) {
          const IVec<D> a = base + C08<D>::corner(s);
          const IVec<D> b = base + C08<D>::corner(t);
          if (!inside<D>(a, dims) || !inside<D>(b, dims)) continue;
          const Index la = linear<D>(a, dims), lb = linear<D>(b, dims);
          ++visits[{std::min(la, lb), std::max(la, lb)}];
          for (Index cell : {la, lb}) {
            auto [it, fresh] = writer.emplace(cell, slab);
            INFO("parity " << parity << " slab " << slab << " cell " << cell);
            REQUIRE((fresh || it->second == slab));
          }
        }
      }
    }
  }
  REQUIRE(static_cast<Index>(bases_seen.size()) == dims.prod());
  // Every neighbouring (3^D stencil) cell pair, self pairs included, exactly once.
  Index expected_pairs = 0;
  for (Index c = 0; c < dims.prod(); ++c) {
    IVec<D> cc;
    Index rest = c;
    for (int d = 0; d < D; ++d) {
      cc[d] = rest % dims[d];
      rest /= dims[d];
    }
    for (int k = 0; k < (D == 2 ? 9 : 27); ++k) {
      IVec<D> o;
      int code = k;
      for (int d = 0; d < D; ++d) {
        o[d] = cc[d] + code % 3 - 1;
        code /= 3;
      }
      if (!inside<D>(o, dims)) continue;
      const Index lo = linear<D>(o, dims);
      if (lo < c) continue;
      ++expected_pairs;
      INFO("cell pair " << c << ", " << lo);
      REQUIRE(visits[{c, lo}] == 1);
    }
  }
  REQUIRE(static_cast<Index>(visits.size()) == expected_pairs);
}

}  // namespace

TEST_CASE("C08 pairs in slabs in 2D", "[neighbours][colouring]") {
  for (Index nx : {1, 2, 3, 4, 7})
    for (Index ny : {1, 2, 5, 6})
      check_grid<2>(IVec<2>(nx, ny));
}

TEST_CASE("C08 pairs in slabs in 3D", "[neighbours][colouring]") {
  for (Index nx : {1, 2, 3, 5})
    for (Index ny : {1, 4})
      for (Index nz : {1, 2, 3})
        check_grid<3>(IVec<3>(nx, ny, nz));
}

TEST_CASE("C08 has 5 cell pairs per base in 2D, 14 in 3D", "[neighbours][colouring]") {
  STATIC_REQUIRE(C08<2>::cell_pairs.size() == 5);
  STATIC_REQUIRE(C08<3>::cell_pairs.size() == 14);
}
