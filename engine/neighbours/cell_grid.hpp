// Linked cells: a regular grid of cells at least as wide as the kernel support, with the
// particles sorted so that each cell's particles are contiguous (begin(c) .. end(c)).
// Each cell is cut along x into kColumnsPerCell columns, and a cell's particles are sorted by
// column (then by id), so that the pair loop's gathering can cut a row of cells to the
// columns within reach of a particle (pair_loop.hpp): a ball fills a third of its 3^D cells
// in 2D and a sixth in 3D. The vector lanes take rows whole but gain from the column order
// (perf/RESULTS.md, "Rows of cells").
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "engine/core/box.hpp"
#include "engine/core/types.hpp"
#include "engine/particles/particle_store.hpp"
#include "engine/particles/views.hpp"

namespace iksph {

template <int D>
class CellGrid {
  static_assert(SupportedDimension<D>, "iksph runs in 2D and 3D");

 public:
  // Lays the grid over the particles' bounding box. When a core box is given, the grid never
  // reaches more than a few cells beyond it: particles further out are clamped into the edge
  // cells and counted. Clamping cannot lose a pair: it never moves two cells further apart.
  // Without a core box a grid that would need more than kMaxCells grows its cells instead.
  // Throws NumericalFault naming the particle if a position is not finite.
  // The positions may be other than the store's (the integrator sorts by predicted ones).
  void fit(const PositionView<D>& positions, std::span<const Index> ids, Real cell_size,
           const std::optional<Box<D>>& core_box);
  void fit(const ParticleStore<D>& store, Real cell_size, const std::optional<Box<D>>& core_box) {
    fit(PositionView<D>(store), store.integer(Field::id), cell_size, core_box);
  }

  // Counting sort of the store by the columns of `keys`, by id within each column; rebuilds
  // the cell and column ranges. Post: the particles of cell c are [begin(c), end(c)), those
  // of its column k [column_begin(c * kColumnsPerCell + k), ...), each in increasing id.
  void sort(ParticleStore<D>& store, const PositionView<D>& keys);
  void sort(ParticleStore<D>& store) { sort(store, PositionView<D>(store)); }

  // Cell of a position (clamped to the grid), as coordinates and as a linear index. Its x
  // coordinate is the column's divided by kColumnsPerCell, so cell and column always agree.
  IVec<D> coords_of(const Vec<D>& x) const;
  Index linear(const IVec<D>& c) const;
  // The coordinates of a cell from its linear index (the inverse of linear()).
  IVec<D> cell_coords(Index cell) const {
    IVec<D> c;
    for (int d = 0; d < D; ++d) {
      c[d] = cell % dims_[d];
      cell /= dims_[d];
    }
    return c;
  }

  const IVec<D>& dims() const { return dims_; }
  Index cell_count() const { return cell_count_; }
  Real cell_size() const { return cell_size_; }
  const Vec<D>& origin() const { return origin_; }
  Index begin(Index cell) const { return column_start_[cell * kColumnsPerCell]; }
  Index end(Index cell) const { return column_start_[(cell + 1) * kColumnsPerCell]; }

  // Columns: the cells cut along x. column_of(x) counts along x over the whole grid
  // (0 .. dims[0] * kColumnsPerCell - 1, clamped); column k of the cell row whose first cell
  // has linear index `first` is first * kColumnsPerCell + k. column_of is monotone in x.
  Index column_of(Real x) const {
    const Real s = std::floor((x - origin_[0]) * inverse_column_width_);
    return static_cast<Index>(std::clamp<Real>(s, 0, Real(dims_[0] * kColumnsPerCell - 1)));
  }
  Index column_begin(Index column) const { return column_start_[column]; }
  Index column_end(Index column) const { return column_start_[column + 1]; }
  // Particles that lay outside the grid at the last sort and were clamped into an edge cell.
  Index clamped_count() const { return clamped_count_; }
  // Positions of the last sort: new index -> index before the sort.
  std::span<const Index> last_permutation() const { return new_to_old_; }

  // Cells beyond the core box on each side; enough for boundary layers and small motion.
  static constexpr int kMarginCells = 4;
  static constexpr double kMaxCells = 1 << 26;  // counted in columns
  static constexpr int kColumnsPerCell = 4;     // perf/RESULTS.md, "Rows of cells"

 private:
  Vec<D> origin_ = Vec<D>::Zero();
  Real cell_size_ = 1;
  IVec<D> dims_ = IVec<D>::Ones();
  Index cell_count_ = 1;
  Real inverse_column_width_ = 1;
  Index clamped_count_ = 0;
  std::vector<Index> column_start_;
  std::vector<Index> column_index_;
  std::vector<Index> new_to_old_;
  std::vector<Index> cursor_;
};

extern template class CellGrid<2>;
extern template class CellGrid<3>;

}  // namespace iksph
