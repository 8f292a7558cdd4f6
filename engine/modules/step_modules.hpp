// The modules' per-particle hooks, called by the step skeleton (engine/sim/simulation.cpp) at
// fixed points. A module is a struct with `static constexpr Effect effect` and any of the
// hooks below; a hook it does not have costs nothing, and one of a module that is off is
// skipped by a test the compiler hoists out of the particle loop. Hooks run in the order of
// StepModules' list, which is part of what the results' bits depend on.
//
//   pair_sums(view, i)                   reads or completes the pair sums before the factor
//   mid_step(view, i, half, energy&)      the mid-step internal energy (for the pressure)
//   stress(view, i, sigma, rho)           per-particle inputs from the mid-step stress
//   rate_factor(view, i, own&)            a factor on every rate of i (the paper coupling)
//   body_force(view, i, b&)               adds to the body force b of i
//   velocity_gradient(view, i, l&)        changes the velocity gradient the stress rate takes
//   correct(view, i, dt, written&)        integrates a module's own state
//   after_step(view, i)                   after the corrector (stress boundaries)
#pragma once

#include "engine/boundaries/reactions.hpp"
#include "engine/boundaries/stress_boundary.hpp"
#include "engine/failure/failure.hpp"
#include "engine/physics/artificial_stress/artificial_stress.hpp"
#include "engine/physics/damping/damping.hpp"
#include "engine/physics/energy/energy.hpp"
#include "engine/physics/gradient_correction/gradient_correction.hpp"
#include "engine/physics/gravity/gravity.hpp"

namespace iksph {

template <class... Modules>
struct ModuleHooks {
  template <int D>
  static void pair_sums(const StepView<D>& s, Index i) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::pair_sums(s, i); }) M::pair_sums(s, i);
                   }),
     ...);
  }
  template <int D>
  static void mid_step(const StepView<D>& s, Index i, Real half, Real& energy) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::mid_step(s, i, half, energy); })
                       M::mid_step(s, i, half, energy);
                   }),
     ...);
  }
  template <int D>
  static void stress(const StepView<D>& s, Index i, const Mat<D>& sigma, Real rho) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::stress(s, i, sigma, rho); })
                       M::stress(s, i, sigma, rho);
                   }),
     ...);
  }
  template <int D>
  static void rate_factor(const StepView<D>& s, Index i, Real& own) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::rate_factor(s, i, own); })
                       M::rate_factor(s, i, own);
                   }),
     ...);
  }
  template <int D>
  static void body_force(const StepView<D>& s, Index i, Vec<D>& b) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::body_force(s, i, b); }) M::body_force(s, i, b);
                   }),
     ...);
  }
  template <int D>
  static void velocity_gradient(const StepView<D>& s, Index i, Mat<D>& l) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::velocity_gradient(s, i, l); })
                       M::velocity_gradient(s, i, l);
                   }),
     ...);
  }
  template <int D>
  static void correct(const StepView<D>& s, Index i, Real dt, Real& written) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::correct(s, i, dt, written); })
                       M::correct(s, i, dt, written);
                   }),
     ...);
  }
  template <int D>
  static void after_step(const StepView<D>& s, Index i) {
    (call<Modules>(s,
                   [&]<class M>() {
                     if constexpr (requires { M::after_step(s, i); }) M::after_step(s, i);
                   }),
     ...);
  }
  // Whether any module that is on has an after_step hook: the skeleton runs that pass only then.
  template <int D>
  static bool any_after_step(const StepView<D>& s) {
    return ((requires { Modules::after_step(s, Index{}); } && s.has(Modules::effect)) || ...);
  }

 private:
  template <class M, int D, class Body>
  static void call(const StepView<D>& s, Body&& body) {
    if (s.has(M::effect)) body.template operator()<M>();
  }
};

// The modules with per-particle hooks, in the order their hooks run.
using StepModules =
    ModuleHooks<EnergyHooks, ArtificialStressHooks, FailureHooks, GravityHooks, DampingHooks,
                GradientCorrectionHooks, StressBoundaryHooks, ReactionHooks>;

}  // namespace iksph
