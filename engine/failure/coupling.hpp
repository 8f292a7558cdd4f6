// How the failure mark enters the sums (DESIGN.md 1.6): `paper` G_ij = eta_i g_ij, applied per
// particle after the sums; `pairwise` G_ij = eta_i eta_j g_ij, per pair; `none` without the
// failure module.
#pragma once

namespace iksph {

enum class Coupling { none, paper, pairwise };

}  // namespace iksph
