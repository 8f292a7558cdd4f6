// Scalar and index types and the fixed-size Eigen vectors used as locals in kernels.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace iksph {

// Double unless the build asks for single precision (CMake IKSPH_SINGLE_PRECISION, the
// release-float preset): a build for the accuracy study of float against double, not a mode
// of one program, so that no pair loop pays a branch or a conversion for it.
#ifdef IKSPH_SINGLE_PRECISION
using Real = float;
#else
using Real = double;
#endif
inline constexpr const char* kPrecisionName = sizeof(Real) == 4 ? "float" : "double";
// Particle and cell indices: 32 bits halve the memory traffic of index arrays and suffice for
// the two billion particles no desktop run will reach.
using Index = std::int32_t;

template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;

template <int D>
using IVec = Eigen::Matrix<Index, D, 1>;

template <int D>
concept SupportedDimension = (D == 2 || D == 3);

}  // namespace iksph
