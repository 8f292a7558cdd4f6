// The half stencil by rows scheduled in slabs: two slabs of one parity never write a common
// cell (they run on different threads), every cell is a source once, and every pair of
// neighbouring cells is handled exactly once. Checked exhaustively over several grid shapes.
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <vector>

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
  std::set<Index> sources_seen;
  for (int parity = 0; parity < Slabs::parity_count; ++parity) {
    std::map<Index, Index> writer;  // cell -> the slab of this parity that writes it
    for (Index j = 0; j < Slabs::slabs_of_parity(dims, parity); ++j) {
      const Index slab = Slabs::slab(parity, j);
      REQUIRE(slab % 2 == parity);
      for (Index k = 0; k < Slabs::cells_per_slab(dims); ++k) {
        const IVec<D> a = Slabs::cell(dims, slab, k);
        REQUIRE(inside<D>(a, dims));
        REQUIRE(sources_seen.insert(linear<D>(a, dims)).second);
        // The own row (a and a + x), then the other rows, three cells along x each.
        std::vector<IVec<D>> partners{a, a + IVec<D>::Unit(0)};
        for (const auto& offset : HalfRows<D>::offsets)
          for (int along = -1; along <= 1; ++along) {
            IVec<D> b = a;
            b[0] += along;
            for (int d = 1; d < D; ++d)
              b[d] += offset[d - 1];
            partners.push_back(b);
          }
        for (const IVec<D>& b : partners) {
          if (!inside<D>(b, dims)) continue;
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
  REQUIRE(static_cast<Index>(sources_seen.size()) == dims.prod());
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

TEST_CASE("half rows in slabs in 2D", "[neighbours][colouring]") {
  for (Index nx : {1, 2, 3, 4, 7})
    for (Index ny : {1, 2, 5, 6})
      check_grid<2>(IVec<2>(nx, ny));
}

TEST_CASE("half rows in slabs in 3D", "[neighbours][colouring]") {
  for (Index nx : {1, 2, 3, 5})
    for (Index ny : {1, 4})
      for (Index nz : {1, 2, 3})
        check_grid<3>(IVec<3>(nx, ny, nz));
}

TEST_CASE("half rows: 5 cell pairs per cell in 2D, 14 in 3D", "[neighbours][colouring]") {
  // The own cell, a + x and three cells per other row: (3^D + 1) / 2.
  STATIC_REQUIRE(2 + 3 * HalfRows<2>::count == 5);
  STATIC_REQUIRE(2 + 3 * HalfRows<3>::count == 14);
}
