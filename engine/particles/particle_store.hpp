// Structure-of-arrays particle store: one contiguous array per scalar component of each field.
// Fields other than the always-present core exist only once an effect enables them, so a scene
// without an energy equation or failure carries no such arrays.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "engine/core/types.hpp"
#include "engine/particles/field.hpp"

namespace iksph {

template <int D>
class ParticleStore {
  static_assert(SupportedDimension<D>, "iksph runs in 2D and 3D");

 public:
  static constexpr int dim = D;

  ParticleStore();

  Index size() const { return size_; }
  bool empty() const { return size_ == 0; }

  // Allocates the field's arrays (zero-filled) at the current size; enabling twice is harmless.
  // A field of FieldShape::model takes its component count here (at most kMaxComponents).
  void enable(Field f, int components = 0);
  // Components per particle of an enabled field.
  int components(Field f) const { return components_[static_cast<int>(f)]; }
  bool has(Field f) const { return enabled_[static_cast<int>(f)]; }
  std::vector<Field> enabled_fields() const;
  std::size_t bytes() const;

  std::span<Real> real(Field f, int component = 0);
  std::span<const Real> real(Field f, int component = 0) const;
  std::span<Index> integer(Field f);
  std::span<const Index> integer(Field f) const;

  // Appends one particle: every enabled field is zero, the id is the next unused one.
  Index add_particle();
  void reserve(Index n);

  // Reorders the particles: afterwards particle k is the one that was at new_to_old[k].
  // Pre: new_to_old is a permutation of [0, size). Post: every persistent field follows it;
  // derived fields keep their length and must be recomputed. Spans taken before are stale.
  void permute(std::span<const Index> new_to_old);

  // Removes the particles whose keep flag is 0, preserving the order of the rest and their ids.
  // Pre: keep.size() == size(). Returns the number removed.
  Index remove_unless(std::span<const std::uint8_t> keep);

  Vec<D> position_of(Index i) const;

  // For checkpoints: the id the next added particle gets, and resizing to n particles (new
  // ones zero in every field) with the next id set, before the saved arrays are copied in.
  Index next_id() const { return next_id_; }
  void resize_for_restore(Index n, Index next_id);

 private:
  void resize_all(Index n);
  // Applies op to every array of every enabled field (persistent ones only if asked).
  template <class ColumnOp>
  void for_each_column(bool persistent_only, ColumnOp&& op);
  std::vector<Real>& column(Field f, int component);
  const std::vector<Real>& column(Field f, int component) const;

  Index size_ = 0;
  Index next_id_ = 0;
  std::array<bool, kFieldCount> enabled_{};
  std::array<int, kFieldCount> components_{};
  // real_[field][component] and int_[field]; unused ones stay empty.
  std::array<std::array<std::vector<Real>, kMaxComponents>, kFieldCount> real_;
  std::array<std::vector<Index>, kFieldCount> int_;
  std::vector<Real> scratch_real_;
  std::vector<Index> scratch_int_;
  std::vector<Index> moved_;  // positions a permutation moves (permute)
};

extern template class ParticleStore<2>;
extern template class ParticleStore<3>;

}  // namespace iksph
