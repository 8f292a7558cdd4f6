// What `iksph check` warns of: set-ups the engine runs but that are known to be fragile
// (issue 17), each named with the thing it concerns and why. A warning does not stop a run.
//   - h/dx outside 1.2-1.3, the range the cases were studied at: at 1.5 the pit stops with
//     particles overlapping, and below 1.2 a particle has too few neighbours for the sums;
//   - a boundary thinner than the kernel's support 2h: a fixed or roller body, or a
//     surround's layers, that a particle near it can see through, so that its sums are
//     truncated and the boundary leaks;
//   - a surround that holds its fixed layers' stress with fewer of them than the support
//     needs: the held state's truncated sums push the stress layers outwards;
//   - a box whose sides are not whole multiples of dx under the per-body lattice: the
//     particles of the bodies beside it sit closer or further apart than dx (the pit at
//     dx = 0.35 m stops with two particles overlapping at such a seam);
//   - the corrected formulation with a surround whose fixed layers are thinner than the
//     support or not held: the stress layers' truncated moments scale their stress into the
//     plate (the crack plate's far field: 16.5 % of P off with the source's one layer, 3.6 %
//     with three held ones, against 4.5 % in the paper formulation).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/scene/scene.hpp"

namespace iksph {

namespace detail {

inline std::string format_number(double v, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

}  // namespace detail

inline std::vector<std::string> fragile_setup_warnings(const Scene& scene) {
  using detail::format_number;
  std::vector<std::string> out;
  const double ratio = scene.smoothing_ratio, dx = scene.spacing;
  const double support = 2 * ratio * dx;
  if (ratio < 1.2 - 1e-9 || ratio > 1.3 + 1e-9)
    out.push_back("scene.smoothing_ratio = " + format_number(ratio) +
                  ": outside 1.2-1.3, where the cases were studied (at 1.5 the pit stops with "
                  "particles overlapping; below 1.2 the sums have few neighbours)");
  const std::string reach = "the kernel's support 2h = " + format_number(support) + " m";
  for (const auto& b : scene.bodies) {
    if (b.rings) continue;  // its box only bounds it; the parser checks its host
    if (scene.lattice == Lattice::bodies)
      for (std::size_t d = 0; d < b.box.lower.size(); ++d) {
        const double cells = (b.box.upper[d] - b.box.lower[d]) / dx;
        if (std::abs(cells - std::round(cells)) <= 1e-6) continue;
        out.push_back("body '" + b.name + "': " + format_number(cells, 5) + " dx along " +
                      "xyz"[d] + ", not a whole number: its particles end " +
                      format_number(std::abs(cells - std::round(cells)), 2) +
                      " dx off its box, and those of the bodies beside it sit closer or "
                      "further apart than dx (scene.lattice = \"shared\" lays every body on "
                      "one lattice)");
        break;  // one warning a body
      }
    const bool boundary = b.role == Role::fixed || !b.fixed_axes.empty();
    if (boundary) {
      double thinnest = b.box.upper[0] - b.box.lower[0];
      for (std::size_t d = 1; d < b.box.lower.size(); ++d)
        thinnest = std::min(thinnest, b.box.upper[d] - b.box.lower[d]);
      if (thinnest < support - 1e-9 * dx)
        out.push_back("body '" + b.name + "': " + format_number(thinnest) + " m (" +
                      format_number(thinnest / dx) + " dx) thick, less than " + reach +
                      ": particles beside it see through it, and can be pushed through it");
    }
    if (b.surround) {
      const auto& s = *b.surround;
      const double layers = (s.stress_layers + s.fixed_layers) * dx;
      if (layers < support - 1e-9 * dx)
        out.push_back("body '" + b.name + "': its surround is " +
                      std::to_string(s.stress_layers + s.fixed_layers) + " layers (" +
                      format_number(layers) + " m), thinner than " + reach +
                      ": the body's outer particles see past it");
      if (s.hold_fixed && s.fixed_layers * dx < support - 1e-9 * dx)
        out.push_back(
            "body '" + b.name + "': its surround holds " + std::to_string(s.fixed_layers) +
            " fixed layer(s) (" + format_number(s.fixed_layers * dx) + " m), thinner than " +
            reach + ": the outer stress particles see past them and are pushed out (use " +
            std::to_string(static_cast<int>(std::ceil(support / dx - 1e-9))) + " fixed layers)");
      if (scene.formulation == Formulation::corrected &&
          (!s.hold_fixed || s.fixed_layers * dx < support - 1e-9 * dx))
        out.push_back("body '" + b.name +
                      "': physics.formulation = \"corrected\" with a surround of " +
                      std::to_string(s.fixed_layers) + (s.hold_fixed ? " held" : " free") +
                      " fixed layer(s): the stress layers' corrected force needs fixed layers "
                      "covering " +
                      reach + ", held (hold_fixed = true, fixed_layers = " +
                      std::to_string(static_cast<int>(std::ceil(support / dx - 1e-9))) + ")");
    }
  }
  return out;
}

}  // namespace iksph
