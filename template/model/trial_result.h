// What one trial returns, shared by both runners: outcome with reason, energy budget (Sec. V),
// ledger, event log and special-case counts.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "vocabulary.h"

namespace selfright::model {

enum class Outcome {
  kSuccess,              ///< CoM passed over a contact tip before the wings started to close
  kSuccessWhileClosing,  ///< the same, but only while the wings were closing (its own outcome)
  kFailure,              ///< the attempt ended (one wing period) without rolling over
  kEventCap,             ///< more hybrid events than the cap: Zeno-like chatter
  kNumericalFault,       ///< NaN, blow-up, integrator failure: see reason
  /// The trial made energy it cannot have (an anchor's physical-validity check failed, the
  /// reason names which, when and how much): it is no outcome, never a success or a failure.
  kInvalid,
};

inline constexpr NameTable<Outcome, 6> kOutcomeNames{{
    {Outcome::kSuccess, "success"},
    {Outcome::kSuccessWhileClosing, "success_while_closing"},
    {Outcome::kFailure, "failure"},
    {Outcome::kEventCap, "event_cap"},
    {Outcome::kNumericalFault, "numerical_fault"},
    {Outcome::kInvalid, "invalid"},
}};
constexpr const char* OutcomeName(Outcome o) { return NameIn(kOutcomeNames, o); }
inline bool IsSuccess(Outcome o) { return o == Outcome::kSuccess; }
/// The robot ended right side up: a success, or a success while closing (repeated attempts count
/// both, since the robot is righted either way; the single-attempt maps count only the first).
inline bool IsRighted(Outcome o) {
  return o == Outcome::kSuccess || o == Outcome::kSuccessWhileClosing;
}
/// A success, a success while closing or a failure: the outcomes a map can hold.
inline bool IsValidOutcome(Outcome o) {
  return o == Outcome::kSuccess || o == Outcome::kSuccessWhileClosing || o == Outcome::kFailure;
}

/// The physical-validity checks of an anchor trial (docs/anchor.md, "Physical validity"): an
/// invalid trial's reason begins with the name of the check that refused it and a colon.
enum class InvalidCheck {
  kContactsMakeEnergy,   ///< the ground's work on the robot rose above what it had taken
  kFrictionMakesEnergy,  ///< friction at the tips did net positive work
  kEnergyBelowRest,      ///< E0 below the rest on both tips: a negative W_wing for opening wings
  kStoppingMotorMakesEnergy  ///< the leg motor made energy while stopping the leg (W_stop > 0)
};
inline constexpr NameTable<InvalidCheck, 4> kInvalidCheckNames{{
    {InvalidCheck::kContactsMakeEnergy, "contacts_make_energy"},
    {InvalidCheck::kFrictionMakesEnergy, "friction_makes_energy"},
    {InvalidCheck::kEnergyBelowRest, "energy_below_rest"},
    {InvalidCheck::kStoppingMotorMakesEnergy, "stopping_motor_makes_energy"},
}};
constexpr const char* InvalidCheckName(InvalidCheck c) { return NameIn(kInvalidCheckNames, c); }
/// The check named at the start of an invalid trial's reason ("" when none is).
inline std::string InvalidCheckOf(const std::string& reason) {
  const std::size_t colon = reason.find(':');
  if (colon == std::string::npos) return "";
  const std::string name = reason.substr(0, colon);
  return FindName(kInvalidCheckNames, name) ? name : "";
}

/// The paper's energy budget (Sec. V.B, Eq. 22), in J.
struct EnergyBudget {
  double W_wing = 0;  ///< E0 - E_min - W_leg_before
  double W_leg = 0;   ///< W_start + W_rotation + W_stop of the first leg stroke
  double W_start = 0;
  double W_rotation = 0;
  double W_stop = 0;
  double W_leg_before = 0;  ///< leg work of the first stroke before wing opening stopped
  double E_collision = 0;   ///< total energy lost at collisions from wing stop to the next stroke
  double E_cum = 0;         ///< W_wing + W_leg - E_collision (Eq. 22)
  double E_barrier = 0;     ///< lower of the left and right roll barriers (Fig. 4)
  double E_barrier_left = 0, E_barrier_right = 0;  ///< each side's, over that tip
  double margin = 0;                               ///< E_cum - E_barrier
  double E0 = 0;  ///< mechanical energy when wing opening stops, with what the wing springs store
  double E_spring = 0;       ///< of E0, the energy stored in an anchor's wing springs (J)
  double E_min = 0;          ///< potential energy at rest on both tips (Fig. 5 minimum)
  double theta_L_end = 0;    ///< rad, leg angle at the end of the first stroke
  int first_stroke = -1;     ///< index of the first leg stroke in the profile
  double window_start = -1;  ///< s, when E_collision's window opened (wing stop; -1: never)
  double window_end = -1;    ///< s, when it closed (or the trial ended; -1: never opened)
  bool complete = false;     ///< false when the trial ended before the budget window closed
};

/// What happened at an event. The template's guards and resets and an anchor's contact changes;
/// spelled by EventKindName only where events are written out.
enum class EventKind {
  kCollision,       ///< a tip lands (template: the collision reset)
  kLiftoff,         ///< a tip leaves the ground
  kSlip,            ///< a stuck tip starts to slide (its own cone, or both tips' total cone)
  kSlideStop,       ///< a sliding tip's velocity reaches zero
  kContactMode,     ///< the contact modes were chosen again (template)
  kPainleveJam,     ///< no consistent contact mode: the tips jammed by an impulse (template)
  kWingStart,       ///< the wing motor starts opening
  kWingStop,        ///< the wings reach full opening
  kWingCloseStart,  ///< the wings start to close
  kWingCloseStop,   ///< the wings are closed
  kLegStart,        ///< a leg stroke starts
  kLegStop,         ///< a leg stroke stops
  kContactOnset,    ///< an anchor's part starts touching the ground
};
inline constexpr NameTable<EventKind, 13> kEventKindNames{{
    {EventKind::kCollision, "collision"},
    {EventKind::kLiftoff, "liftoff"},
    {EventKind::kSlip, "slip"},
    {EventKind::kSlideStop, "slide_stop"},
    {EventKind::kContactMode, "contact_mode"},
    {EventKind::kPainleveJam, "painleve_jam"},
    {EventKind::kWingStart, "wing_start"},
    {EventKind::kWingStop, "wing_stop"},
    {EventKind::kWingCloseStart, "wing_close_start"},
    {EventKind::kWingCloseStop, "wing_close_stop"},
    {EventKind::kLegStart, "leg_start"},
    {EventKind::kLegStop, "leg_stop"},
    {EventKind::kContactOnset, "contact_onset"},
}};
constexpr const char* EventKindName(EventKind k) { return NameIn(kEventKindNames, k); }

/// One hybrid event (x- / x+ notation): time, step, kind, tip, energy change and its split.
struct EventRecord {
  double t = 0;
  /// Steps the engine had taken when the event happened: an anchor's fixed steps (the event is
  /// seen at the end of this one), the template's accepted integrator steps.
  long step = 0;
  EventKind kind = EventKind::kCollision;
  Part tip = Part::kNone;   ///< where it happened (vocabulary.h: "left", "right", "both", ...)
  double dE = 0;            ///< E+ - E-, J
  double contact_work = 0;  ///< work of the ground's impulse (<= 0), J
  double motor_work = 0;    ///< impulsive motor work, J
  std::string modes_before, modes_after;
};

/// Energy ledger over the whole trial (J): E(t_end) - E(0) = motor work + friction + impulses.
struct Ledger {
  double E_initial = 0, E_final = 0;
  double wing_motor_work = 0;  ///< continuous + impulsive
  double leg_motor_work = 0;   ///< continuous + impulsive
  double friction_work = 0;    ///< the ground's friction: continuous sliding (<= 0)
  double impact_work = 0;      ///< the ground's normal impulses (template) or forces (anchor)
  double residual = 0;         ///< E_final - E_initial - all of the above
};

/// What every anchor measures of its own trial (the anchor protocol fills it; the solver counts are
/// Bullet's, and zero in an engine without that solver).
struct AnchorDiagnostics {
  double max_tracking_error_wing = 0;  ///< rad, worst |q - q_ref| of either wing joint
  double max_tracking_error_wing_left = 0, max_tracking_error_wing_right = 0;  ///< rad, per joint
  double max_tracking_error_leg = 0;                                           ///< rad
  double max_penetration = 0;   ///< m, deepest tip sphere below the ground
  double max_out_of_plane = 0;  ///< m, worst |y| of any body
  long contact_onsets = 0, liftoffs = 0;
  /// A wing tip leaving the ground before the opening stops: sliding tips hopping (docs/anchor.md).
  long wing_tip_liftoffs_before_wing_stop = 0;
  double wing_motor_work = 0, leg_motor_work = 0;  ///< J, sum of the joints' power
  double contact_onset_loss = 0;  ///< J, energy change over the steps with a contact onset
  double ramp = 0;                ///< s, motor ramp used (0 = instantaneous)
  double max_step_residual = 0;   ///< J, worst one-step energy balance error
  double ground_work_peak = 0;    ///< J, the most the ground's work summed from the start reached
  double ground_work_rise = 0;    ///< J, that sum's largest rise over any interval
  double friction_work_rise = 0;  ///< J, the same of friction's work alone
  double contact_store = 0;   ///< J, the most energy the contacts could hold: largest normal F d
  long solver_fallbacks = 0;  ///< steps whose direct solve failed (Bullet fell back to iterating)
  long solver_unsettled =
      0;  ///< steps whose friction bounds did not settle (Bullet's Coulomb MLCP)
  long solver_jams =
      0;  ///< steps with no sliding solution, solved jammed (Painleve; Bullet's Coulomb MLCP)
  long solver_bracketed = 0;  ///< steps whose stalled friction bound was bracketed to consistency
                              ///< (Bullet's Coulomb MLCP)
  long impact_steps =
      0;  ///< steps taken in substeps because a contact landed in them (Bullet's impact_substeps)
  bool present = false;
};

/// One wing cycle of a repeated trial (attempt kind `repeated`).
struct AttemptRecord {
  double phase = 0;                     ///< the leg's phase when this cycle's wings started opening
  double t_start = 0;                   ///< s, that instant
  Outcome outcome = Outcome::kFailure;  ///< this cycle's own
  double E_cum = kNaN;   ///< J, the template's Eq. 22 budget of this cycle (NaN for an anchor)
  double margin = kNaN;  ///< J, its E_cum - E_barrier
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

struct TrialResult {
  std::string engine = "template";
  Outcome outcome = Outcome::kFailure;
  std::string reason;
  std::string side;                ///< "left", "right" or "" (no roll over)
  double t_success = -1;           ///< s, -1 when none
  int success_stroke = 0;          ///< 1 = within the first leg stroke's window, 2 = the next, ...
  bool predicted_success = false;  ///< E_cum > E_barrier (Eq. 22)
  EnergyBudget budget;
  Ledger ledger;
  std::vector<EventRecord> events;
  std::map<std::string, long> counts;  ///< special cases, see docs/template.md
  AnchorDiagnostics anchor;  ///< filled by every anchor (present = true), not the template
  double t_end = 0;          ///< s, where the simulation stopped
  long steps = 0;            ///< integrator steps taken
  /// Repeated attempts only: each wing cycle run, in order (the last is the success, if any).
  std::vector<AttemptRecord> attempts;
  int success_attempt = 0;  ///< repeated attempts: the cycle that righted the robot (1-based), 0
};

/// One trajectory sample (the --trajectory CSV row).
struct TrajectorySample {
  double t, x_B, z_B, roll, theta_W, theta_L, kinetic, potential;
  std::string mode;
  double vx_B = 0, vz_B = 0,
         roll_rate = 0;  ///< m/s, m/s, rad/s (the body's velocity and roll rate)
};

}  // namespace selfright::model
