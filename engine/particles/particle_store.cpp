#include "engine/particles/particle_store.hpp"

#include <string>
#include <type_traits>

#include "engine/core/error.hpp"

namespace iksph {

namespace {

template <class T>
void gather(std::vector<T>& data, std::span<const Index> new_to_old, std::vector<T>& scratch) {
  scratch.resize(data.size());
  for (std::size_t k = 0; k < data.size(); ++k)
    scratch[k] = data[new_to_old[k]];
  data.swap(scratch);
}

// The same for a permutation that moves only the positions in `moved`: all of them are read
// before any is written.
template <class T>
void gather_moved(std::vector<T>& data, std::span<const Index> new_to_old,
                  std::span<const Index> moved, std::vector<T>& scratch) {
  scratch.resize(moved.size());
  for (std::size_t m = 0; m < moved.size(); ++m)
    scratch[m] = data[new_to_old[moved[m]]];
  for (std::size_t m = 0; m < moved.size(); ++m)
    data[moved[m]] = scratch[m];
}

template <class T>
void compact(std::vector<T>& data, std::span<const std::uint8_t> keep) {
  std::size_t out = 0;
  for (std::size_t k = 0; k < data.size(); ++k)
    if (keep[k]) data[out++] = data[k];
  data.resize(out);
}

}  // namespace

template <int D>
ParticleStore<D>::ParticleStore() {
  for (Field f : {Field::id, Field::material, Field::role, Field::position, Field::velocity,
                  Field::density, Field::mass})
    enable(f);
}

template <int D>
void ParticleStore<D>::enable(Field f, int components) {
  const int k = static_cast<int>(f);
  const int count = info(f).shape == FieldShape::model ? components : component_count(f, D);
  if (enabled_[k]) {
    if (count != components_[k])
      throw InternalError("particle field '" + std::string(info(f).name) + "' enabled with " +
                          std::to_string(count) + " components, had " +
                          std::to_string(components_[k]));
    return;
  }
  if (count < 1 || count > kMaxComponents)
    throw InternalError("particle field '" + std::string(info(f).name) + "' cannot have " +
                        std::to_string(count) + " components");
  enabled_[k] = true;
  components_[k] = count;
  if (info(f).type == FieldType::integer) {
    int_[k].assign(size_, 0);
  } else {
    for (int c = 0; c < count; ++c)
      real_[k][c].assign(size_, Real{0});
  }
}

template <int D>
std::vector<Field> ParticleStore<D>::enabled_fields() const {
  std::vector<Field> fields;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k]) fields.push_back(static_cast<Field>(k));
  return fields;
}

template <int D>
std::size_t ParticleStore<D>::bytes() const {
  std::size_t total = 0;
  for (int k = 0; k < kFieldCount; ++k) {
    total += int_[k].capacity() * sizeof(Index);
    for (const auto& c : real_[k])
      total += c.capacity() * sizeof(Real);
  }
  return total;
}

template <int D>
std::vector<Real>& ParticleStore<D>::column(Field f, int component) {
  const int k = static_cast<int>(f);
  if (!enabled_[k] || info(f).type != FieldType::real || component < 0 ||
      component >= components_[k])
    throw InternalError("particle field '" + std::string(info(f).name) + "' component " +
                        std::to_string(component) + " is not an enabled real field");
  return real_[k][component];
}

template <int D>
const std::vector<Real>& ParticleStore<D>::column(Field f, int component) const {
  return const_cast<ParticleStore*>(this)->column(f, component);
}

template <int D>
std::span<Real> ParticleStore<D>::real(Field f, int component) {
  return column(f, component);
}

template <int D>
std::span<const Real> ParticleStore<D>::real(Field f, int component) const {
  return column(f, component);
}

template <int D>
std::span<Index> ParticleStore<D>::integer(Field f) {
  const int k = static_cast<int>(f);
  if (!enabled_[k] || info(f).type != FieldType::integer)
    throw InternalError("particle field '" + std::string(info(f).name) +
                        "' is not an enabled integer field");
  return int_[k];
}

template <int D>
std::span<const Index> ParticleStore<D>::integer(Field f) const {
  return const_cast<ParticleStore*>(this)->integer(f);
}

template <int D>
template <class ColumnOp>
void ParticleStore<D>::for_each_column(bool persistent_only, ColumnOp&& op) {
  for (int k = 0; k < kFieldCount; ++k) {
    const Field f = static_cast<Field>(k);
    if (!enabled_[k] || (persistent_only && !info(f).persistent)) continue;
    if (info(f).type == FieldType::integer) {
      op(int_[k]);
    } else {
      for (int c = 0; c < components_[k]; ++c)
        op(real_[k][c]);
    }
  }
}

template <int D>
void ParticleStore<D>::resize_all(Index n) {
  for_each_column(false, [n](auto& column) { column.resize(n, 0); });
  size_ = n;
}

template <int D>
void ParticleStore<D>::resize_for_restore(Index n, Index next_id) {
  resize_all(n);
  next_id_ = next_id;
}

template <int D>
void ParticleStore<D>::reserve(Index n) {
  for_each_column(false, [n](auto& column) { column.reserve(n); });
}

template <int D>
Index ParticleStore<D>::add_particle() {
  const Index i = size_;
  resize_all(size_ + 1);
  int_[static_cast<int>(Field::id)][i] = next_id_++;
  return i;
}

template <int D>
void ParticleStore<D>::permute(std::span<const Index> new_to_old) {
  if (static_cast<Index>(new_to_old.size()) != size_)
    throw InternalError("permute: permutation length differs from the particle count");
  // After a step's motion only a few particles change cells: then only they are moved.
  moved_.clear();
  for (Index k = 0; k < size_; ++k)
    if (new_to_old[k] != k) moved_.push_back(k);
  const bool few = moved_.size() * 4 < static_cast<std::size_t>(size_);
  for_each_column(true, [&](auto& column) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    auto& scratch = [&]() -> std::vector<T>& {
      if constexpr (std::is_same_v<T, Index>)
        return scratch_int_;
      else
        return scratch_real_;
    }();
    if (few)
      gather_moved(column, new_to_old, moved_, scratch);
    else
      gather(column, new_to_old, scratch);
  });
}

template <int D>
Index ParticleStore<D>::remove_unless(std::span<const std::uint8_t> keep) {
  if (static_cast<Index>(keep.size()) != size_)
    throw InternalError("remove_unless: mask length differs from the particle count");
  for_each_column(false, [keep](auto& column) { compact(column, keep); });
  const Index removed = size_ - static_cast<Index>(int_[static_cast<int>(Field::id)].size());
  size_ -= removed;
  return removed;
}

template <int D>
Vec<D> ParticleStore<D>::position_of(Index i) const {
  Vec<D> x;
  for (int d = 0; d < D; ++d)
    x[d] = real_[static_cast<int>(Field::position)][d][i];
  return x;
}

template class ParticleStore<2>;
template class ParticleStore<3>;

}  // namespace iksph
