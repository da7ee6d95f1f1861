// The anchor trial protocol shared by every engine: drive, events, outcome, budget, diagnostics.
// Decisions and measurements are in docs/anchor.md.
#include "anchor_protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "model/actuation.h"
#include "model/frames.h"
#include "model/number_format.h"
#include "model/repeated.h"
#include "physical_validity.h"

namespace selfright::anchor {

using namespace model;  // the template's parameters, profiles and result records

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Slack on comparisons of step times with window edges: step times are t_begin + k dt, so an
/// edge that falls on a step must not be missed by round-off (1e-12 s is 1e-8 of the smallest
/// step).
constexpr double kTimeSlack = 1e-12;
/// A part faster than this is a runaway state (the robot's fastest point moves at ~2 m/s).
constexpr double kRunawaySpeed = 100.0;

double TotalMass(const AnchorTrialSpec& s) {
  return s.robot.body_mass + AnchorLegOf(s.robot, s.anchor).mass + 2.0 * s.anchor.wing_mass;
}

/// Joint references at t on the ramped profiles (template convention: both wings share theta_W).
struct References {
  std::array<double, kAnchorParts> angle{}, rate{}, accel{};
};
References ReferencesAt(const ActuationProfile& prof, double t, double ramp) {
  References r;
  const double w = prof.wing().RampedAngle(t, ramp), l = prof.leg().RampedAngle(t, ramp);
  const double wr = prof.wing().RampedRate(t, ramp), lr = prof.leg().RampedRate(t, ramp);
  const double wa = prof.wing().RampedAcceleration(t, ramp),
               la = prof.leg().RampedAcceleration(t, ramp);
  r.angle = {0.0, w, w, l};
  r.rate = {0.0, wr, wr, lr};
  r.accel = {0.0, wa, wa, la};
  return r;
}

}  // namespace

AnchorDrive DriveFor(const ActuationProfile& prof, double t, double t1, double ramp) {
  const References a = ReferencesAt(prof, t, ramp), b = ReferencesAt(prof, t1, ramp);
  AnchorDrive d;
  d.t = t;
  d.t1 = t1;
  d.angle = a.angle;
  d.rate = a.rate;
  d.accel = a.accel;
  d.angle_end = b.angle;
  for (int j = 0; j < kAnchorParts; ++j) {
    const auto u = static_cast<std::size_t>(j);
    // The mean rate over the step, exact for the ramped profile.
    d.mean_rate[u] = (b.angle[u] - a.angle[u]) / (t1 - t);
  }
  return d;
}

/// A drive that holds the joints at fixed angles.
AnchorDrive HoldDrive(double wing_angle, double leg_angle) {
  AnchorDrive d;
  d.angle = {0.0, wing_angle, wing_angle, leg_angle};
  d.angle_end = d.angle;
  return d;
}

Part PartOfAnchor(int part) {
  switch (part) {
    case kAnchorBody:
      return Part::kBody;
    case kAnchorLeftWing:
      return Part::kLeft;
    case kAnchorRightWing:
      return Part::kRight;
    case kAnchorLeg:
      return Part::kLeg;
  }
  return Part::kNone;
}

const char* AnchorPartName(int part) { return Name(PartOfAnchor(part)); }

AnchorTrialSpec MakeAnchorTrialSpec(const experiment::ExperimentSpec& e, const TrialPoint& point) {
  return AnchorTrialSpec{e.robot, e.actuation, point, e.anchor, e.control};
}

AnchorBarrierSides AnchorBarriers(const AnchorTrialSpec& s, double tw, double tl) {
  // The leg as the anchors build it: its mass (m and its link's) at its centre of mass r.
  const AnchorLeg leg = AnchorLegOf(s.robot, s.anchor);
  const double M = s.robot.body_mass, m = leg.mass, mw = s.anchor.wing_mass;
  const double R = s.robot.wing_length, r = leg.com, mt = M + m + 2 * mw;
  const double xc = m * r * std::sin(tl) / mt;
  // Above the tip centres; each wing rod's mass sits at its middle, (R / 2) sin(tw) up.
  const double zc = ((M + m + mw) * R * std::sin(tw) + m * r * std::cos(tl)) / mt;
  const double h = R * std::cos(tw);
  auto side = [&](double dx) {
    return dx <= 0 ? 0.0 : mt * s.robot.gravity * (std::hypot(dx, zc) - zc);
  };
  return {side(h + xc), side(h - xc)};
}

double AnchorBarrier(const AnchorTrialSpec& s, double tw, double tl) {
  const AnchorBarrierSides b = AnchorBarriers(s, tw, tl);
  return std::min(b.left, b.right);
}

namespace {

/// One anchor trial, stage by stage. Each step of the loop in Run() is: Drive (the references of
/// the ramped profiles), Step (the engine), Observe (energy, budget terms, contact events,
/// diagnostics), Judge (numerical faults, then the outcome), and a trajectory sample. Finish()
/// closes the ledger and the budget in the template's terms.
class AnchorTrial {
 public:
  AnchorTrial(const AnchorTrialSpec& spec, const std::string& engine_name,
              const AnchorEngineFactory& make, std::vector<TrajectorySample>* trajectory,
              double sample_interval);
  TrialResult Run();

 private:
  /// What one step measured, for the stages after it.
  struct StepRecord {
    double t = 0, t1 = 0;
    double e_before = 0, e_after = 0, roll_before = 0;
    double motor_work = 0;
    double penetration = 0;  ///< m, the deepest part's contact sphere below the ground
    AnchorDrive drive;
  };

  double Energy(const AnchorObservation& o) const { return o.kinetic + o.potential - pe_ref_; }
  /// The budget windows (Sec. V.B) on the template's instants, widened by the ramp; again after
  /// the control changes the strokes.
  void Windows();
  bool WallClockCapPassed(long k);
  StepRecord DriveAndStep(long k);
  void Observe(StepRecord& s);
  void BudgetTerms(const StepRecord& s, double leg_w, double ground);
  void ContactEvents(const StepRecord& s);
  void Diagnostics(StepRecord& s);
  /// Numerical faults and the outcome; true when the trial ends at this step.
  bool Judge(const StepRecord& s);
  void Sample(const StepRecord& s);
  void Finish();
  void FinishBudget();
  /// Repeated attempts: each wing cycle's phase and outcome, and the one that righted the robot.
  void RecordAttempts();
  /// The physical-validity checks (physical_validity.h): a trial that fails one is invalid.
  void JudgeValidity();
  /// The potential energy of the robot at rest on both tips with its wings open and the leg at
  /// `theta_leg` (the anchor's own masses: the wing rods' centres (R / 2) sin A_W above the tips).
  double RestPotential(double theta_leg) const;

  const AnchorTrialSpec& spec_;
  const AnchorSettings& as_;
  std::vector<TrajectorySample>* trajectory_;
  const double sample_interval_;
  const double ramp_, half_, a_, g_;
  // Sec. VI control: after wing stop the leg waits for the first wing-tip contact onset (the
  // anchor's collision), then strokes. The ramp is a centred box filter, so a stroke whose ramp
  // begins at the step that saw the contact starts nominally half a ramp later.
  const bool controlled_;
  ActuationProfile prof_;
  const std::unique_ptr<AnchorEngine> engine_;
  const double dt_;
  /// Potential energy is zero with every part's centre at the tip radius (lying on the ground).
  const double pe_ref_;
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  double t_begin_ = 0;
  TrialResult res_;

  std::array<double, kAnchorParts> joint_work_{};
  double ground_work_total_ = 0, ground_normal_work_ = 0, step_residual_max_ = 0;
  WorkTrace ground_trace_, friction_trace_;  ///< the ground's work and friction's, from the start
  double leg_angle_at_e0_ = 0;               ///< rad, the leg's angle when the wings stopped
  double penetration_ = 0;                   ///< m, the deepest part at the last step's end
  double contact_store_ = 0;  ///< J, the largest normal force times depth (physical_validity.h)
  std::array<bool, kAnchorParts> touching_{};
  double cross_start_ = -1;
  int cross_side_ = 0;
  double next_sample_ = 0;
  double t_stop_wing_ = 0;
  int k1_ = -1;
  double t_window_end_ = 0;
  bool control_seen_ = false;
  double control_start_ = kInf;
  double stroke_leg_work_ = 0;
  bool e0_taken_ = false;
};

AnchorTrial::AnchorTrial(const AnchorTrialSpec& spec, const std::string& engine_name,
                         const AnchorEngineFactory& make, std::vector<TrajectorySample>* trajectory,
                         double sample_interval)
    : spec_(spec),
      as_(spec.anchor),
      trajectory_(trajectory),
      sample_interval_(sample_interval),
      ramp_(spec.anchor.motor_ramp),
      half_(0.5 * spec.anchor.motor_ramp),
      a_(spec.anchor.tip_radius),
      g_(spec.robot.gravity),
      controlled_(spec.control.strategy == ControlStrategy::kLegAfterCollision),
      prof_(spec.actuation, spec.point, spec.control.single_stroke, controlled_,
            spec.control.wing_cycle_periods),
      engine_(make(AnchorPose{}, PlanarVector{0.0, -g_})),
      dt_(engine_->time_step()),
      pe_ref_(g_ * a_ * TotalMass(spec)) {
  res_.engine = engine_name;
  AnchorDiagnostics& D = res_.anchor;
  D.present = true;
  D.ramp = ramp_;
  res_.ledger.E_initial = Energy(engine_->observation());
  // The ramped reference is the profile smoothed by a centred box, so a motor that starts at
  // t = 0 (the leg, and the wings at phase 0) begins to accelerate at -ramp / 2. The robot is at
  // rest until then (Sec. IV: static at t = 0), so the trial starts there: at its first step
  // reference and robot agree. Starting at 0 instead leaves the leg 0.67 deg behind its reference
  // (A_L = 40 deg), which an exact solver closes within a step or two with a velocity spike that
  // grows as dt shrinks.
  t_begin_ = as_.start_before_ramp ? -half_ : 0.0;
  touching_ = engine_->observation().touching;
  ground_trace_ = WorkTrace(t_begin_);
  friction_trace_ = WorkTrace(t_begin_);
  next_sample_ = t_begin_;
  t_stop_wing_ = prof_.t_wing_stop() + half_;
  Windows();
}

void AnchorTrial::Windows() {
  // E_collision's window (docs/compare.md, the same for every engine): from the end of the wing
  // stop's ramp until the stroke after the first starts, or would start: the first stroke's stop
  // plus one leg hold, so a single-stroke attempt and a whole attempt share one budget.
  const auto& strokes = prof_.strokes();
  k1_ = prof_.first_stroke();
  t_window_end_ = prof_.t_close_end();  // the first wing cycle's (repeated attempts run more)
  if (k1_ >= 0) {
    const auto u = static_cast<std::size_t>(k1_);
    t_window_end_ = std::min(t_window_end_, strokes[u].t_stop + spec_.actuation.leg_hold - half_);
    if (u + 1 < strokes.size())
      t_window_end_ = std::min(t_window_end_, strokes[u + 1].t_start - half_);
  }
  res_.budget.first_stroke = k1_;
}

TrialResult AnchorTrial::Run() {
  const double t_end = prof_.t_end() + as_.success_hold;
  const long n_steps = static_cast<long>(std::ceil((t_end - t_begin_) / dt_));
  for (long k = 0; k < n_steps; ++k) {
    if (WallClockCapPassed(k)) break;
    StepRecord s = DriveAndStep(k);
    Observe(s);
    if (Judge(s)) break;
    Sample(s);
    res_.t_end = s.t1;
  }
  if (res_.outcome == Outcome::kFailure && res_.reason.empty()) {
    res_.reason = prof_.cycles().size() > 1
                      ? "not righted in " + std::to_string(prof_.cycles().size()) + " wing cycles"
                      : "wings closed without rolling over";
  }
  Finish();
  if (!spec_.control.wing_cycle_periods.empty()) RecordAttempts();
  return res_;
}

void AnchorTrial::RecordAttempts() {
  // Each wing cycle the trial reached, the last with the trial's outcome; the anchor's budget is
  // its first cycle's only (the row's), so the per-cycle budget stays undefined.
  const int last = prof_.CycleAt(res_.t_success >= 0 ? cross_start_ : res_.t_end);
  for (int k = 0; k <= last; ++k) {
    const WingCycle& c = prof_.cycles()[static_cast<std::size_t>(k)];
    AttemptRecord a;
    a.phase = LegPhaseAt(spec_.actuation, c.t_start);
    a.t_start = c.t_start;
    a.outcome = k < last ? Outcome::kFailure : res_.outcome;
    res_.attempts.push_back(a);
  }
  if (IsRighted(res_.outcome)) res_.success_attempt = last + 1;
}

bool AnchorTrial::WallClockCapPassed(long k) {
  // A safety valve, read every 256 steps: the one rule that depends on the machine.
  if ((k & 255) != 255 ||
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count() <=
          as_.max_trial_wall_s) {
    return false;
  }
  res_.outcome = Outcome::kNumericalFault;
  res_.reason = "wall-clock cap: the trial ran past " + FormatDouble(as_.max_trial_wall_s) +
                " s (anchor.max_trial_wall_s) at t = " +
                std::to_string(t_begin_ + static_cast<double>(k) * dt_) + " s";
  return true;
}

AnchorTrial::StepRecord AnchorTrial::DriveAndStep(long k) {
  StepRecord s;
  s.t = t_begin_ + static_cast<double>(k) * dt_;
  s.t1 = t_begin_ + static_cast<double>(k + 1) * dt_;
  // The controlled stroke enters the profile before any reference reads past its start (the
  // reference at t1 averages the profile over [t1 - ramp/2, t1 + ramp/2]).
  if (s.t1 + half_ >= control_start_ - kTimeSlack) {
    if (prof_.LegHolding(control_start_)) prof_.StartLegStrokeAt(control_start_);
    control_start_ = kInf;
    Windows();
  }
  s.drive = DriveFor(prof_, s.t, s.t1, ramp_);
  s.e_before = Energy(engine_->observation());
  s.roll_before = engine_->observation().body_roll;
  engine_->Drive(s.drive);
  engine_->Step();
  ++res_.steps;
  s.e_after = Energy(engine_->observation());
  return s;
}

void AnchorTrial::Observe(StepRecord& s) {
  const AnchorStepWork& w = engine_->last_work();
  double motor_work = 0;
  for (int j = 1; j < kAnchorParts; ++j) {
    joint_work_[static_cast<std::size_t>(j)] += w.joint[static_cast<std::size_t>(j)];
    motor_work += w.joint[static_cast<std::size_t>(j)];
  }
  s.motor_work = motor_work;
  const double depth_before = penetration_;
  ground_work_total_ += w.ground;
  ground_normal_work_ += w.ground_normal;
  ground_trace_.Add(s.t1, w.ground);
  friction_trace_.Add(s.t1, w.ground - w.ground_normal);
  step_residual_max_ =
      std::max(step_residual_max_, std::abs((s.e_after - s.e_before) - motor_work - w.ground));
  BudgetTerms(s, w.joint[kAnchorLeg], w.ground);
  ContactEvents(s);
  touching_ = engine_->observation().touching;
  Diagnostics(s);
  penetration_ = s.penetration;
  // The step's mean normal force on the deeper of its two ends.
  contact_store_ =
      std::max(contact_store_,
               w.ground_normal_impulse / dt_ * std::max(0.0, std::max(depth_before, penetration_)));
}

void AnchorTrial::BudgetTerms(const StepRecord& s, double leg_w, double ground) {
  // The first stroke's leg work, split into start (the ramp around its start), stop (the ramp
  // around its stop, or the one step holding the impulse when ramp = 0) and rotation between.
  EnergyBudget& B = res_.budget;
  const auto& strokes = prof_.strokes();
  if (k1_ >= 0) {
    const auto& st = strokes[static_cast<std::size_t>(k1_)];
    const double lo = st.t_start - half_, hi = st.t_stop + half_;
    if (s.t >= lo - kTimeSlack && s.t < hi + dt_ - kTimeSlack) {
      stroke_leg_work_ += leg_w;
      if (s.t < st.t_start + half_ + dt_ - kTimeSlack)
        B.W_start += leg_w;
      else if (s.t >= st.t_stop - half_ - kTimeSlack)
        B.W_stop += leg_w;
      else
        B.W_rotation += leg_w;
    }
  }
  if (!e0_taken_ && s.t1 >= t_stop_wing_ - kTimeSlack) {
    e0_taken_ = true;
    // What the wing springs hold is the wings' energy too: they give it to the robot after the
    // stop (0 for the rigid drive).
    const AnchorObservation& o = engine_->observation();
    B.E_spring = 0;
    if (HasWingSpring(as_)) {
      for (const int i : {kAnchorLeftWing, kAnchorRightWing}) {
        const auto u = static_cast<std::size_t>(i);
        const double stretch = s.drive.angle_end[u] - o.joint_angle[u];
        B.E_spring += 0.5 * as_.wing_spring_stiffness * stretch * stretch;
      }
    }
    B.E0 = s.e_after + B.E_spring;
    leg_angle_at_e0_ = o.joint_angle[kAnchorLeg];
    // A bad phase: the first stroke was already running when the wings stopped.
    if (k1_ >= 0 && strokes[static_cast<std::size_t>(k1_)].t_start < prof_.t_wing_stop())
      B.W_leg_before = stroke_leg_work_;
  }
  if (s.t1 > t_stop_wing_ && s.t < t_window_end_) B.E_collision -= ground;
}

void AnchorTrial::ContactEvents(const StepRecord& s) {
  // From the engine's contacts after the step.
  const AnchorObservation& o = engine_->observation();
  const AnchorStepWork& w = engine_->last_work();
  AnchorDiagnostics& D = res_.anchor;
  for (int i = 0; i < kAnchorParts; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (o.touching[ui] == touching_[ui]) continue;
    EventRecord e;
    e.t = s.t1;
    e.step = res_.steps;
    e.kind = o.touching[ui] ? EventKind::kContactOnset : EventKind::kLiftoff;
    e.tip = PartOfAnchor(i);
    e.dE = s.e_after - s.e_before;
    e.contact_work = w.ground;
    e.motor_work = s.motor_work;
    const bool wing_tip = i == kAnchorLeftWing || i == kAnchorRightWing;
    if (o.touching[ui]) {
      ++D.contact_onsets;
      D.contact_onset_loss += w.ground;
      if (controlled_ && wing_tip && !control_seen_ && s.t1 > t_stop_wing_ &&
          prof_.waiting_for_control()) {
        // The first collision after wing stop: stroke now, or right after a running stroke.
        control_seen_ = true;
        control_start_ = s.t1 + half_;
        for (const auto& st : prof_.strokes()) {
          if (st.t_start - half_ <= s.t1 && s.t1 < st.t_stop + half_) {
            control_start_ = std::max(control_start_, st.t_stop);
            ++res_.counts["control_deferred"];
          }
        }
      }
    } else {
      ++D.liftoffs;
      if (wing_tip && s.t1 <= prof_.t_wing_stop()) ++D.wing_tip_liftoffs_before_wing_stop;
    }
    res_.events.push_back(e);
  }
}

void AnchorTrial::Diagnostics(StepRecord& s) {
  const AnchorObservation& o = engine_->observation();
  AnchorDiagnostics& D = res_.anchor;
  s.penetration = 0;
  for (int i = 0; i < kAnchorParts; ++i) {
    s.penetration = std::max(s.penetration, a_ - o.contact_centre[static_cast<std::size_t>(i)].z);
  }
  D.max_out_of_plane = std::max(D.max_out_of_plane, o.out_of_plane);
  D.max_penetration = std::max(D.max_penetration, s.penetration);
  const double w_ref = s.drive.angle_end[kAnchorLeftWing], l_ref = s.drive.angle_end[kAnchorLeg];
  D.max_tracking_error_wing_left =
      std::max(D.max_tracking_error_wing_left, std::abs(o.joint_angle[kAnchorLeftWing] - w_ref));
  D.max_tracking_error_wing_right =
      std::max(D.max_tracking_error_wing_right, std::abs(o.joint_angle[kAnchorRightWing] - w_ref));
  D.max_tracking_error_wing =
      std::max(D.max_tracking_error_wing_left, D.max_tracking_error_wing_right);
  D.max_tracking_error_leg =
      std::max(D.max_tracking_error_leg, std::abs(o.joint_angle[kAnchorLeg] - l_ref));
}

bool AnchorTrial::Judge(const StepRecord& s) {
  const AnchorObservation& o = engine_->observation();
  bool finite = std::isfinite(s.e_after);
  for (int i = 0; i < kAnchorParts; ++i) {
    const PlanarVector& p = o.contact_centre[static_cast<std::size_t>(i)];
    const PlanarVector& v = o.velocity[static_cast<std::size_t>(i)];
    finite = finite && std::isfinite(p.x) && std::isfinite(p.z) && std::isfinite(v.x) &&
             std::isfinite(v.z);
    if (std::hypot(v.x, v.z) > kRunawaySpeed) finite = false;
  }
  const auto fault = [&](const std::string& why) {
    res_.outcome = Outcome::kNumericalFault;
    res_.reason = why;
    return true;
  };
  if (!o.fault.empty()) return fault(o.fault + " at t = " + std::to_string(s.t1) + " s");
  if (!finite) return fault("non-finite or runaway state at t = " + std::to_string(s.t1) + " s");
  if (s.penetration > as_.max_penetration) {
    return fault("penetration " + std::to_string(s.penetration) +
                 " m beyond the bound at t = " + std::to_string(s.t1) + " s");
  }
  // Outcome: the CoM beyond the outer tip, staying there for success_hold.
  const double xl = o.contact_centre[kAnchorLeftWing].x, xr = o.contact_centre[kAnchorRightWing].x;
  const int side = o.com.x > xr && o.com.x > xl ? 1 : (o.com.x < xl && o.com.x < xr ? -1 : 0);
  if (side != 0 && side == cross_side_) {
    if (s.t1 - cross_start_ >= as_.success_hold - kTimeSlack) {
      res_.t_success = cross_start_;
      res_.side = Name(side > 0 ? Part::kRight : Part::kLeft);
      const WingCycle& cycle =
          prof_.cycles()[static_cast<std::size_t>(prof_.CycleAt(cross_start_))];
      res_.outcome =
          cross_start_ < cycle.t_close_start ? Outcome::kSuccess : Outcome::kSuccessWhileClosing;
      res_.reason = "CoM passed over the " + res_.side + " wing tip and stayed beyond it " +
                    std::to_string(as_.success_hold) + " s";
      res_.t_end = s.t1;
      return true;
    }
  } else {
    cross_side_ = side;
    cross_start_ = side != 0 ? s.t1 : -1;
  }
  return false;
}

void AnchorTrial::Sample(const StepRecord& s) {
  if (!trajectory_ || s.t1 < next_sample_ - kTimeSlack) return;
  const AnchorObservation& o = engine_->observation();
  next_sample_ +=
      sample_interval_ * std::max(1.0, std::floor((s.t1 - next_sample_) / sample_interval_) + 1.0);
  const std::string mode = std::string(o.touching[kAnchorLeftWing] ? "contact" : "off") + "/" +
                           (o.touching[kAnchorRightWing] ? "contact" : "off");
  trajectory_->push_back(TrajectorySample{
      s.t1, o.body.x, o.body.z - a_, o.body_roll, o.joint_angle[kAnchorRightWing],
      o.joint_angle[kAnchorLeg], o.kinetic, o.potential - pe_ref_, mode, o.velocity[kAnchorBody].x,
      o.velocity[kAnchorBody].z, (o.body_roll - s.roll_before) / dt_});
}

void AnchorTrial::Finish() {
  // Ledger: E(end) - E(0) = joint work + ground work, each measured by the engine from its own
  // forces or impulses at mean step velocities.
  Ledger& L = res_.ledger;
  AnchorDiagnostics& D = res_.anchor;
  L.E_final = Energy(engine_->observation());
  L.wing_motor_work = joint_work_[kAnchorLeftWing] + joint_work_[kAnchorRightWing];
  L.leg_motor_work = joint_work_[kAnchorLeg];
  // The ground's work in its normal and its friction parts; the residual closes on their sum as
  // the engine summed it.
  L.impact_work = ground_normal_work_;
  L.friction_work = ground_work_total_ - ground_normal_work_;
  L.residual =
      L.E_final - L.E_initial - (L.wing_motor_work + L.leg_motor_work + ground_work_total_);
  D.ground_work_peak = ground_trace_.peak();
  D.ground_work_rise = ground_trace_.rise();
  D.friction_work_rise = friction_trace_.rise();
  D.contact_store = contact_store_;
  D.wing_motor_work = L.wing_motor_work;
  D.leg_motor_work = L.leg_motor_work;
  D.max_step_residual = step_residual_max_;
  engine_->AddDiagnostics(D);
  FinishBudget();
  JudgeValidity();
}

double AnchorTrial::RestPotential(double theta_leg) const {
  const double tw = spec_.point.wing_amplitude;
  const AnchorLeg leg = AnchorLegOf(spec_.robot, spec_.anchor);
  const double M = spec_.robot.body_mass, m = leg.mass, R = spec_.robot.wing_length, r = leg.com;
  const double mw = spec_.anchor.wing_mass;
  return g_ * (M * R * std::sin(tw) + m * (R * std::sin(tw) + r * std::cos(theta_leg)) +
               2.0 * mw * 0.5 * R * std::sin(tw));
}

void AnchorTrial::JudgeValidity() {
  const EnergyBudget& B = res_.budget;
  ValidityInput in;
  in.ground = ground_trace_;
  in.friction = friction_trace_;
  in.contact_store = contact_store_;
  in.e0_taken = e0_taken_;
  in.t_wing_stop = t_stop_wing_;
  in.E0 = B.E0;
  in.E_rest = RestPotential(leg_angle_at_e0_);
  const auto& strokes = prof_.strokes();
  if (k1_ >= 0 && B.complete) {
    const auto& st = strokes[static_cast<std::size_t>(k1_)];
    in.stroke_stopped = true;
    in.t_leg_stop = st.t_stop;
    in.W_stop = B.W_stop;
    // While the stop ramp slows the leg from its stroke rate to rest it covers rate * ramp / 2;
    // over that angle the leg's weight (torque at most m g r) can do that much work against the
    // motor's braking, which the motor then returns (0 for an instantaneous stop).
    const AnchorLeg leg = AnchorLegOf(spec_.robot, spec_.anchor);
    in.W_stop_bound = leg.moment * g_ * std::abs(prof_.leg().RateBefore(st.t_stop)) * 0.5 * ramp_;
  }
  const std::string why = PhysicalValidityReason(in);
  if (why.empty() || !IsValidOutcome(res_.outcome)) return;
  res_.reason = why + " (the trial would have been " + OutcomeName(res_.outcome) + ")";
  res_.outcome = Outcome::kInvalid;
}

void AnchorTrial::FinishBudget() {
  // The budget in the template's terms (Sec. V.B), on the anchor's own mass distribution.
  EnergyBudget& B = res_.budget;
  const auto& strokes = prof_.strokes();
  if (k1_ >= 0) {
    const auto& s = strokes[static_cast<std::size_t>(k1_)];
    B.theta_L_end = prof_.leg().Angle(s.t_stop);
    B.complete = res_.t_end >= s.t_stop + half_;
  }
  const double tw = spec_.point.wing_amplitude;
  // The potential minimum at rest on both tips, of the anchor's own masses (the template's wings
  // are massless).
  B.E_min = RestPotential(B.theta_L_end);
  const AnchorBarrierSides sides = AnchorBarriers(spec_, tw, B.theta_L_end);
  B.E_barrier = std::min(sides.left, sides.right);
  B.E_barrier_left = sides.left;
  B.E_barrier_right = sides.right;
  B.W_leg = B.W_start + B.W_rotation + B.W_stop;
  if (e0_taken_) {
    B.window_start = t_stop_wing_;
    B.window_end = std::min(t_window_end_, res_.t_end);
  }
  B.W_wing = B.E0 - B.E_min - B.W_leg_before;
  B.E_cum = B.W_wing + B.W_leg - B.E_collision;
  B.margin = B.E_cum - B.E_barrier;
  res_.predicted_success = B.margin > 0;
  if (res_.t_success >= 0 && k1_ >= 0) {
    int n = 0;
    for (std::size_t i = static_cast<std::size_t>(k1_); i < strokes.size(); ++i)
      n += strokes[i].t_start <= res_.t_success;
    res_.success_stroke = n;
  }
}

}  // namespace

TrialResult RunAnchorTrial(const AnchorTrialSpec& spec, const std::string& engine_name,
                           const AnchorEngineFactory& make,
                           std::vector<TrajectorySample>* trajectory, double sample_interval) {
  return AnchorTrial(spec, engine_name, make, trajectory, sample_interval).Run();
}

}  // namespace selfright::anchor
