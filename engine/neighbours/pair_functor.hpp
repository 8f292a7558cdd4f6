// What the pair traversals call. A plain functor is fn(i, j, x_ij, r2) and writes both
// particles at once. An accumulating one keeps particle i's share of its pairs in a local
// `Own` while a traversal runs over i's partners, so that share stays in registers instead of
// going to memory once per pair:
//   Own own(i);  fn(own, i, j, x_ij, r2);  (writes j's share)  flush(own, i);
#pragma once

#include <concepts>

#include "engine/core/types.hpp"

namespace iksph {

template <class Fn>
concept AccumulatingPairFn = requires(Fn& fn, typename Fn::Own& own, Index i) {
  { fn.own(i) } -> std::same_as<typename Fn::Own>;
  fn.flush(own, i);
};

// A plain functor seen as one that accumulates nothing.
template <class Fn>
struct Immediate {
  Fn& fn;
  struct Own {};
  Own own(Index) const { return {}; }
  template <class V>
  void operator()(Own&, Index i, Index j, const V& xij, Real r2) const {
    fn(i, j, xij, r2);
  }
  void flush(Own&, Index) const {}
};

// The functor itself if it accumulates, otherwise a view of it that does not.
template <class Fn>
decltype(auto) as_accumulating(Fn& fn) {
  if constexpr (AccumulatingPairFn<Fn>)
    return (fn);
  else
    return Immediate<Fn>{fn};
}

}  // namespace iksph
