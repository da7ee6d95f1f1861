// Scene-level probes of an anchor engine (rest, drop, incline) and the bare step loop the
// harness-overhead benchmark measures: each builds a fresh engine from the factory.
#include "anchor_probes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::anchor {

using namespace model;  // the template's parameters, profiles and result records

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

double BareStepLoop(const AnchorTrialSpec& spec, const AnchorEngineFactory& make, long steps) {
  // The same scene driven by the same references (the scene's input), and nothing else: no
  // energies, work, contact events, diagnostics or outcome checks.
  const std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{}, PlanarVector{0.0, -spec.robot.gravity});
  const ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, false);
  const double dt = engine->time_step(), ramp = spec.anchor.motor_ramp;
  const double t_begin = spec.anchor.start_before_ramp ? -0.5 * ramp : 0.0;
  for (long k = 0; k < steps; ++k) {
    const double t = t_begin + static_cast<double>(k) * dt,
                 t1 = t_begin + static_cast<double>(k + 1) * dt;
    engine->Drive(DriveFor(prof, t, t1, ramp));
    engine->Step();
  }
  return engine->observation().body.z;
}

SceneProbe ProbeRest(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                     double wing_angle, double duration) {
  const std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{wing_angle, 0.0, 0.0}, PlanarVector{0.0, -spec.robot.gravity});
  const PlanarVector p0 = engine->observation().body;
  SceneProbe out;
  const AnchorDrive hold = HoldDrive(wing_angle, 0.0);
  const long n = std::lround(duration / engine->time_step());
  for (long k = 0; k < n; ++k) {
    engine->Drive(hold);
    engine->Step();
    const AnchorObservation& o = engine->observation();
    out.max_drift = std::max(out.max_drift, std::hypot(o.body.x - p0.x, o.body.z - p0.z));
    for (int i : {kAnchorLeftWing, kAnchorRightWing}) {
      out.max_penetration =
          std::max(out.max_penetration,
                   spec.anchor.tip_radius - o.contact_centre[static_cast<std::size_t>(i)].z);
    }
  }
  return out;
}

SceneProbe ProbeDrop(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                     double wing_angle, double height, double duration) {
  const std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{wing_angle, 0.0, height}, PlanarVector{0.0, -spec.robot.gravity});
  SceneProbe out;
  const AnchorDrive hold = HoldDrive(wing_angle, 0.0);
  bool landed = false;
  double v_impact = 0, v_up = 0, z_low = kInf;
  const long n = std::lround(duration / engine->time_step());
  for (long k = 0; k < n; ++k) {
    engine->Drive(hold);
    const double vz_before = engine->observation().com_velocity.z;
    engine->Step();
    const AnchorObservation& o = engine->observation();
    if (!landed && (o.touching[kAnchorLeftWing] || o.touching[kAnchorRightWing])) {
      landed = true;
      v_impact = -vz_before;
    }
    if (landed) {
      // Rebound: the CoM's largest upward speed after touch-down (as a fraction of the impact
      // speed, an effective restitution) and its rise above its lowest point.
      v_up = std::max(v_up, o.com_velocity.z);
      z_low = std::min(z_low, o.com.z);
      out.max_rebound = std::max(out.max_rebound, o.com.z - z_low);
    }
    for (int i : {kAnchorLeftWing, kAnchorRightWing}) {
      out.max_penetration =
          std::max(out.max_penetration,
                   spec.anchor.tip_radius - o.contact_centre[static_cast<std::size_t>(i)].z);
    }
  }
  out.restitution = v_impact > 0 ? v_up / v_impact : 0.0;
  return out;
}

SlopeProbe ProbeIncline(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                        double wing_angle, double incline, double duration) {
  // Tilting gravity by `incline` about y is the same as tilting the ground the other way.
  const double g = spec.robot.gravity;
  const std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{wing_angle, 0.0, 0.0},
           PlanarVector{g * std::sin(incline), -g * std::cos(incline)});
  const AnchorDrive hold = HoldDrive(wing_angle, 0.0);
  const double x0 = engine->observation().com.x;
  const long n = std::lround(duration / engine->time_step());
  // Acceleration: the least-squares slope of the CoM velocity against time over the last 80 % of
  // the run (after the contact has settled), so that a soft contact's small oscillations average
  // out instead of deciding the result through two end points; displacement over the whole run.
  const long k_from = n / 5;
  double st = 0, sv = 0, stt = 0, stv = 0, count = 0;
  for (long k = 0; k < n; ++k) {
    engine->Drive(hold);
    engine->Step();
    if (k + 1 >= k_from) {
      const double t = static_cast<double>(k + 1) * engine->time_step(),
                   v = engine->observation().com_velocity.x;
      st += t;
      sv += v;
      stt += t * t;
      stv += t * v;
      count += 1;
    }
  }
  SlopeProbe out;
  const AnchorObservation& o = engine->observation();
  out.displacement = o.com.x - x0;
  out.acceleration = (count * stv - st * sv) / (count * stt - st * st);
  return out;
}

}  // namespace selfright::anchor
