// Which SPH discretisation of the solid's equations a scene runs (`physics.formulation`).
//   paper      the source's (DESIGN.md 1.3): m_i a_i = sum_j m_i m_j (S_i + S_j) g_ij with
//              S = sigma / rho^2, continuity and energy as pair sums. Its force is central
//              only where a support is full: at free faces it exerts a torque.
//   corrected  Bonet & Lok's (1999) variationally consistent correction: with the corrected
//              gradient M_i^-1 g_ij, m_i a_i = sum_j V_i V_j (sigma_i M_i^-1 + sigma_j M_j^-1)
//              g_ij, drho_i = -rho_i tr(L_i M_i^-1), de_i = sigma_i : L_i M_i^-1 / rho_i in
//              effect (the energy's pair form, with the same tensor). It conserves linear
//              and angular momentum exactly wherever the support is a body's, free faces and
//              corners included (sum_j V_j x_ij (x) M_i^-1 g_ij = -I), and is exact for linear
//              velocity fields; a support of a few particles is not corrected
//              (invert_moment_for_force, gradient_correction.hpp).
// The pair shape each selects (pair_terms.hpp): the paper's with the plain g or, with the
// effect gradient_correction, the mean-corrected (M_i^-1 + M_j^-1) g_ij / 2; the corrected
// formulation's own.
#pragma once

namespace iksph {

enum class Formulation { paper, corrected };

enum class PairGradient { plain, mean_corrected, corrected };

}  // namespace iksph
