#pragma once
// The one numerical integrator every plant model uses (rig, rack, vehicle, tires).
//
// Choice (see docs/plant.md): semi-implicit (symplectic) Euler on second-order mechanical
// states, with the velocity updated first from the acceleration at the current state and the
// position then advanced with the *new* velocity. Reasons:
//  - stiction: the friction force is decided once per step from the current velocity and the
//    net applied torque (stick if it can hold, slip otherwise). A multi-stage method (RK4)
//    evaluates the discontinuous friction law at intermediate states across the stick/slip
//    boundary and chatters; a single-stage method resolves it cleanly.
//  - stiffness: the stiffest loops here (the rack's position controller, the FFb current loop
//    lag, tyre relaxation at low speed) have time constants well above 1 ms; semi-implicit
//    Euler keeps mechanical oscillators bounded (it preserves energy for an undamped spring)
//    where explicit Euler would add energy. First-order lags are integrated exactly.
//  - determinism and cost: one evaluation per step, no adaptivity.
//
// Everything here is a pure template on Eigen fixed-size vectors: no allocation.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "steerfeel/plant/lag_gain.h"

namespace steerfeel::plant {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

/// The time-step range of a model: the largest step at which its update stays accurate and
/// stable, and the condition that sets it (docs/ranges.md). Every model states one next to it;
/// the scenario loader refuses a dt_s beyond any of them (sim/physics_checks.h).
struct StepLimit {
  double max_dt_s = std::numeric_limits<double>::infinity();
  const char* model = "";   // e.g. "rig.rack"
  const char* rule = "";    // e.g. "velocity loop: (Kv + b) dt / J <= 1"
  const char* fields = "";  // the parameters that set it
};

/// The tighter (smaller max_dt_s) of two limits; `a` when they are equal.
inline StepLimit Tighter(const StepLimit& a, const StepLimit& b) {
  return b.max_dt_s < a.max_dt_s ? b : a;
}

/// One semi-implicit Euler step of q'' = accel(q, v, t):
///   v <- v + dt * accel(q, v, t);  q <- q + dt * v.
/// `accel` is any callable (const Vec<N>& q, const Vec<N>& v, double t) -> Vec<N>.
template <int N, class Accel>
void SemiImplicitEulerStep(Vec<N>& q, Vec<N>& v, double t, double dt, Accel&& accel) {
  const Vec<N> a = accel(q, v, t);
  v += dt * a;
  q += dt * v;
}

/// Exact step of a first-order lag y' = (u - y) / tau with u held over the step.
/// tau <= 0 means no lag (y = u).
inline double FirstOrderLagStep(double y, double u, double tau_s, double dt_s) {
  if (!(tau_s > 0.0)) return u;
  const double k = 1.0 - std::exp(-dt_s / tau_s);
  return y + k * (u - y);
}

/// FirstOrderLagStep with the gain taken from (and kept in) `gain`: the same result.
inline double FirstOrderLagStep(double y, double u, double tau_s, double dt_s, LagGain& gain) {
  if (!(tau_s > 0.0)) return u;
  return y + gain(tau_s, dt_s) * (u - y);
}

/// One semi-implicit Euler step of a first-order system x' = f(x, t) split as
/// x <- x + dt * f(x, t). Used for the vehicle's lateral states (v_y, r), whose coupling is
/// mild at 1 kHz; the same unit keeps every model on one scheme.
template <int N, class Deriv>
void EulerStep(Vec<N>& x, double t, double dt, Deriv&& f) {
  x += dt * f(x, t);
}

}  // namespace steerfeel::plant
