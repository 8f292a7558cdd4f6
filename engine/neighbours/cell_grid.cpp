#include "engine/neighbours/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/core/parallel.hpp"

namespace iksph {

namespace {

template <int D>
Box<D> bounding_box(const PositionView<D>& positions, std::span<const Index> ids) {
  Box<D> box;
  const Index n = positions.size;
  for (int d = 0; d < D; ++d) {
    const Real* x = positions.x[d];
    if (!all_finite(std::span<const Real>(x, n)))
      for (Index i = 0; i < n; ++i)
        if (!std::isfinite(x[i])) {
          std::ostringstream msg;
          msg << "particle " << ids[i] << ": position component " << d << " is " << x[i];
          throw NumericalFault(msg.str());
        }
    const Real lowest = -std::numeric_limits<Real>::infinity();
    box.lower[d] = -max_over_particles(
        n, [x](Index i) { return -x[i]; }, lowest);
    box.upper[d] = max_over_particles(
        n, [x](Index i) { return x[i]; }, lowest);
  }
  return box;
}

}  // namespace

template <int D>
void CellGrid<D>::fit(const PositionView<D>& positions, std::span<const Index> ids, Real cell_size,
                      const std::optional<Box<D>>& core_box) {
  if (!(cell_size > 0)) throw InternalError("cell grid: cell size must be positive");
  Box<D> box = bounding_box(positions, ids);
  if (box.is_empty()) box = Box<D>{Vec<D>::Zero(), Vec<D>::Zero()};
  if (core_box) box = box.intersection(core_box->grown(kMarginCells * cell_size));
  if (box.is_empty()) box = *core_box;  // every particle is far outside: all are clamped

  Vec<D> extent = box.upper - box.lower;
  auto cells_needed = [&](Real size) {
    double cells = 1;
    for (int d = 0; d < D; ++d)
      cells *= std::floor(extent[d] / size) + 1;
    return cells * kColumnsPerCell;
  };
  while (cells_needed(cell_size) > kMaxCells)
    cell_size *= 2;

  cell_size_ = cell_size;
  inverse_column_width_ = kColumnsPerCell / cell_size;
  origin_ = box.lower;
  cell_count_ = 1;
  for (int d = 0; d < D; ++d) {
    dims_[d] = static_cast<Index>(std::floor(extent[d] / cell_size)) + 1;
    cell_count_ *= dims_[d];
  }
}

template <int D>
IVec<D> CellGrid<D>::coords_of(const Vec<D>& x) const {
  IVec<D> c;
  c[0] = column_of(x[0]) / kColumnsPerCell;
  for (int d = 1; d < D; ++d) {
    const Real s = std::floor((x[d] - origin_[d]) / cell_size_);
    c[d] = static_cast<Index>(std::clamp<Real>(s, 0, dims_[d] - 1));
  }
  return c;
}

template <int D>
Index CellGrid<D>::linear(const IVec<D>& c) const {
  Index k = c[D - 1];
  for (int d = D - 2; d >= 0; --d)
    k = k * dims_[d] + c[d];
  return k;
}

template <int D>
void CellGrid<D>::sort(ParticleStore<D>& store, const PositionView<D>& keys) {
  const Index n = store.size();
  if (keys.size != n)
    throw InternalError("cell sort: key positions differ in number from the store");
  column_index_.resize(n);
  clamped_count_ = count_particles(n, [&](Index i) {
    const Vec<D> x = keys[i];
    const IVec<D> c = coords_of(x);
    column_index_[i] = linear(c) * kColumnsPerCell + column_of(x[0]) % kColumnsPerCell;
    const Vec<D> cell_lower = origin_ + c.template cast<Real>() * cell_size_;
    return ((x - cell_lower).array() < 0).any() || ((x - cell_lower).array() > cell_size_).any();
  });
  const Index columns = cell_count_ * kColumnsPerCell;
  column_start_.assign(columns + 1, 0);
  for (Index i = 0; i < n; ++i)
    ++column_start_[column_index_[i] + 1];
  for (Index c = 0; c < columns; ++c)
    column_start_[c + 1] += column_start_[c];
  new_to_old_.resize(n);
  // Within a column the particles stay in the order of their ids, whatever order they arrived
  // in: the lattice order they were made in, so that a particle's partners come in the same
  // spatial pattern step after step and the pair loop's distance and approach branches keep
  // predicting well (with the order of arrival they did not: the pair phase grew from 6.0 to
  // 8.2 ms a step over the pit run, perf/RESULTS.md). Between two steps few particles change
  // columns, often none: then the order is already right and the fields are not moved.
  const auto id = store.integer(Field::id);
  const auto before = [&](Index a, Index b) {
    return column_index_[a] < column_index_[b] ||
           (column_index_[a] == column_index_[b] && id[a] < id[b]);
  };
  bool in_order = true;
  for (Index i = 1; i < n && in_order; ++i)
    in_order = before(i - 1, i);
  if (in_order) {
    std::iota(new_to_old_.begin(), new_to_old_.end(), Index(0));
    return;
  }
  cursor_.assign(column_start_.begin(), column_start_.end() - 1);
  for (Index i = 0; i < n; ++i)
    new_to_old_[cursor_[column_index_[i]]++] = i;
  // Insertion sort by id inside each column: a few particles, nearly in order already.
  for (Index c = 0; c < columns; ++c)
    for (Index k = column_start_[c] + 1; k < column_start_[c + 1]; ++k)
      for (Index m = k; m > column_start_[c] && id[new_to_old_[m]] < id[new_to_old_[m - 1]]; --m)
        std::swap(new_to_old_[m], new_to_old_[m - 1]);
  store.permute(new_to_old_);
}

template class CellGrid<2>;
template class CellGrid<3>;

}  // namespace iksph
