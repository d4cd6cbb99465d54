#include "solver/integrate/auto_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/integrate/damping_split.hpp"
#include "solver/integrate/low_storage_rk.hpp"
#include "solver/physics/carried_points.hpp"
#include "solver/physics/chord_points.hpp"

namespace vivfarm::integrate {

double estimate_spectral_radius(physics::System& sys, double t, const physics::StateVec& x,
                                const physics::EvalOptions& opt, int iterations, double* direction) {
  const auto n = x.size();
  if (n == 0) {  // nothing moves (every node held): no mode to bound the step
    if (direction != nullptr) *direction = 0.0;
    return 0.0;
  }
  physics::StateVec f0, f1, v(n);
  // A fixed, deterministic start vector with components in every direction.
  for (Eigen::Index i = 0; i < n; ++i) v[i] = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  v.normalize();
  sys.derivative(t, x, f0, opt);
  const double xscale = std::max(1.0, x.cwiseAbs().maxCoeff());
  // Geometric mean of |J v_k| over the later iterations: robust to complex
  // pairs (the iterate rotates) and to the slow transients of near-defective
  // (critically damped) axial modes, which a single ratio overestimates.
  double log_sum = 0, cos_sum = 0;
  int counted = 0;
  for (int it = 0; it < iterations; ++it) {
    const double eps = 1e-7 * xscale;
    sys.derivative(t, x + eps * v, f1, opt);
    physics::StateVec jv = (f1 - f0) / eps;
    const double norm = jv.norm();
    if (!(norm > 0)) break;
    const double cosine = v.dot(jv) / norm;  // v is a unit vector
    v = jv / norm;
    if (it >= iterations / 2) {
      log_sum += std::log(norm);
      cos_sum += cosine;
      ++counted;
    }
  }
  const double rho = counted > 0 ? std::exp(log_sum / counted) : 0.0;
  if (direction != nullptr) *direction = counted > 0 ? cos_sum / counted : 0.0;
  return rho;
}

namespace {

// One candidate plan: lsrk54 or lsrk54-split, its step from rho(J) of that
// scheme's (cable) flow and from the chord points it leaves in the step.
AutoPlan candidate(physics::System& sys, const physics::StateVec& x0, double rms_memory, bool split,
                   bool bnes, const std::vector<physics::ChordPoint>& chord_points,
                   const std::vector<physics::CarriedPoint>& carried) {
  AutoPlan p;
  p.split = split;
  p.bnes = bnes;
  physics::EvalOptions opt;
  opt.rms_memory = rms_memory;
  opt.split_chords = split;
  double direction = 0;
  p.spectral_radius = estimate_spectral_radius(sys, 0.0, x0, opt, 200, &direction);
  // BNES masses on chords that stay in the step: tension-only chords at
  // natural length or slack (as at t = 0) do not show in the Jacobian. Once
  // taut their modes are lightly damped oscillations, which meet lsrk54's
  // limit on the imaginary axis, and the rod's compliance (the pair's reduced
  // mass) can raise their frequency by up to about sqrt(2).
  for (const auto& cp : chord_points) {
    const bool is_carried = std::any_of(carried.begin(), carried.end(),
                                        [&](const physics::CarriedPoint& c) { return c.point == cp.point; });
    if (split && is_carried) continue;
    p.chord_rate = std::max(p.chord_rate, cp.rate * std::sqrt(2.0));
  }
  // With BNES masses (on sliders or on chords) the cable's stable step leaves
  // the coupling of the masses and the cable coarse (measured over 20 designs,
  // docs/solver-model.md), so auto takes kBnesStepFraction of it, or the
  // chords' step where that is smaller.
  // The cable's step: kAutoStabilityFraction of lsrk54's real-axis limit (measured
  // on the study decks, whose largest eigenvalues are the damped axial modes), but
  // no more than kDirectionMargin of the stability radius along the direction those
  // eigenvalues point: an undamped line's are an imaginary pair, where the radius is
  // 3.34, and a BA 0 line diverged at the real-axis step.
  const double angle = std::acos(std::clamp(direction, -1.0, 0.0));  // pi/2 (imaginary) to pi (real)
  const double limit = std::min(kAutoStabilityFraction * kLsrk54RealStabilityLimit,
                                kDirectionMargin * lsrk54_stability_radius(angle));
  double rate = p.spectral_radius;
  if (!bnes && direction > -kOscillatoryDirection) {  // (BNES chords have their own bound, chord_rate)
    // Oscillatory: power iteration underestimates such a spectrum (an undamped chain, BA 0:
    // rho(J) 199 1/s where its top axial mode is 283 1/s and lsrk54 breaks at 242), so the
    // taut lines' axial modes bound it too (Gershgorin, as for lsrk54-damp).
    p.axial_bound = axial_mode_bound(sys.model());
    rate = std::max(rate, p.axial_bound);
  }
  const double dt_cable = rate > 0 ? limit / rate * (bnes ? kBnesStepFraction : 1.0) : 1e-3;
  const double dt_chords =
      p.chord_rate > 0 ? kAutoStabilityFraction * kLsrk54ImagStabilityLimit / p.chord_rate : dt_cable;
  p.dt = std::min(dt_cable, dt_chords);
  return p;
}

}  // namespace

AutoPlan plan_auto_scheme(physics::System& sys, const physics::StateVec& x0, std::optional<double> dt,
                          double rms_memory) {
  // With sliders auto splits their chords off (lsrk54-split), and the step is
  // the split cable flow's. BNES masses hung on chords from a free rod (no
  // slider) are carried in the same split when their chords would cut the
  // plain scheme's step below kCarrySplitRatio of the split's.
  const auto& m = sys.model();
  const auto carried = physics::find_carried_points(m);
  const auto chord_points = physics::find_chord_points(m);
  const bool bnes = !m.sliders.empty() || !chord_points.empty();
  AutoPlan p;
  if (!m.sliders.empty()) {
    p = candidate(sys, x0, rms_memory, true, bnes, chord_points, carried);
  } else {
    p = candidate(sys, x0, rms_memory, false, bnes, chord_points, carried);
    if (!bnes) {
      // lsrk54-damp: the rest's Jacobian, whose largest eigenvalues are then
      // oscillatory (lsrk54's imaginary limit), bounded by the taut axial modes.
      const auto split_lines = damping_split_lines(m);
      if (std::any_of(split_lines.begin(), split_lines.end(), [](char c) { return c != 0; })) {
        physics::EvalOptions opt;
        opt.rms_memory = rms_memory;
        opt.damping_off = &split_lines;
        AutoPlan d;
        d.damp = true;
        d.spectral_radius = estimate_spectral_radius(sys, 0.0, x0, opt);
        d.axial_bound = axial_mode_bound(m);
        // With every line split (both ends fixed, no free bodies) the bound is
        // Gershgorin's on the whole elastic axial spectrum, and the rest's
        // stiffness adds to it in omega^2: the step may come closer to the limit.
        const bool all_split =
            std::all_of(split_lines.begin(), split_lines.end(), [](char c) { return c != 0; });
        const double rate = all_split ? std::hypot(d.spectral_radius, d.axial_bound)
                                      : std::max(d.spectral_radius, d.axial_bound);
        const double fraction = all_split ? kDampBoundFraction : kAutoStabilityFraction;
        d.dt = rate > 0 ? fraction * kLsrk54ImagStabilityLimit / rate : p.dt;
        if (d.dt >= kDampSplitGain * p.dt) p = d;
      }
    }
    if (!carried.empty()) {
      const AutoPlan s = candidate(sys, x0, rms_memory, true, bnes, chord_points, carried);
      if (p.dt < kCarrySplitRatio * s.dt) p = s;
    }
  }
  if (dt) p.dt = *dt;
  return p;
}

std::string describe_auto_plan(const AutoPlan& p) {
  char buf[360], bnes[80] = "";
  const char* scheme = p.split  ? "lsrk54-split (BNES chords sub-stepped in a flow of their own)"
                       : p.damp ? "lsrk54-damp (the lines' axial damping applied implicitly)"
                                : "lsrk54";
  if (p.bnes)
    std::snprintf(bnes, sizeof bnes, "; BNES masses: %.2g of the cable's stable step", kBnesStepFraction);
  if (p.chord_rate > 0)
    std::snprintf(buf, sizeof buf,
                  "%s with continuous VIV memory, dt %.4g s (rho(J) = %.4g 1/s; BNES points on chords "
                  "not carried by a free rod, up to %.4g 1/s%s)",
                  scheme, p.dt, p.spectral_radius, p.chord_rate, bnes);
  else if (p.damp)
    std::snprintf(
        buf, sizeof buf,
        "%s with continuous VIV memory, dt %.4g s (rho(J) without the damping = %.4g 1/s; taut axial modes "
        "up to %.4g 1/s)",
        scheme, p.dt, p.spectral_radius, p.axial_bound);
  else if (p.axial_bound > 0)
    std::snprintf(
        buf, sizeof buf,
        "%s with continuous VIV memory, dt %.4g s (rho(J) = %.4g 1/s, oscillatory; taut axial modes up to "
        "%.4g 1/s%s)",
        scheme, p.dt, p.spectral_radius, p.axial_bound, bnes);
  else
    std::snprintf(buf, sizeof buf, "%s with continuous VIV memory, dt %.4g s (rho(J) = %.4g 1/s%s)", scheme,
                  p.dt, p.spectral_radius, bnes);
  return buf;
}

namespace {
class AutoScheme final : public Stepper {
 public:
  AutoScheme(StepSettings s, std::unique_ptr<Stepper> inner) : Stepper(s), inner_(std::move(inner)) {}
  std::string name() const override { return "auto"; }
  void step(physics::System& sys, double t, physics::StateVec& x) override {
    inner_->step(sys, t, x);
    start_power_ = inner_->start_power();
  }

 private:
  std::unique_ptr<Stepper> inner_;
};
}  // namespace

std::unique_ptr<Stepper> make_auto_stepper(StepSettings s, const AutoPlan& plan) {
  s.dt = plan.dt;
  return std::make_unique<AutoScheme>(s, plan.split  ? make_lsrk54_split(s)
                                         : plan.damp ? make_lsrk54_damp(s)
                                                     : make_lsrk54(s));
}

}  // namespace vivfarm::integrate
