// Wing-tip contact: the continuous contact problem of a given mode (Eqs. 9-16, 19-20) and the
// impulsive one at collisions and motor starts/stops (Eq. 21), by enumeration of tip modes.
#pragma once

#include <array>
#include <string>

#include "kinematics.h"
#include "model/vocabulary.h"

namespace selfright::tmpl {

/// Contact mode of one wing tip (Sec. IV: no contact, fixed contact, sliding contact).
enum class TipMode { kOff, kStick, kSlideNeg, kSlidePos };
using TipModes = std::array<TipMode, 2>;  ///< indexed by model::Tip (left, right)

inline constexpr model::NameTable<TipMode, 4> kTipModeNames{{
    {TipMode::kOff, "off"},
    {TipMode::kStick, "stick"},
    {TipMode::kSlideNeg, "slide-"},
    {TipMode::kSlidePos, "slide+"},
}};
constexpr const char* TipModeName(TipMode m) { return model::NameIn(kTipModeNames, m); }
std::string ModesName(const TipModes& modes);  ///< "left/right", e.g. "stick/off"
inline double SlideSign(TipMode m) { return m == TipMode::kSlidePos ? 1.0 : -1.0; }
inline bool IsSliding(TipMode m) { return m == TipMode::kSlidePos || m == TipMode::kSlideNeg; }
inline bool InContact(TipMode m) { return m != TipMode::kOff; }

/// Named tolerances of the contact problem, all scaled by the robot (reasons in docs/template.md).
struct ContactTolerances {
  double force;    ///< N: 1e-9 of the weight, far below any force that matters
  double accel;    ///< m/s^2: 1e-9 g
  double speed;    ///< m/s: 1e-9 sqrt(g R), slip below this is "not sliding"
  double height;   ///< m: 1e-9 R, a tip this close to the ground touches it
  double impulse;  ///< N s: 1e-12 (M + m) sqrt(g R)
  static ContactTolerances For(const model::RobotParams& robot);
};

/// Solution of the continuous problem for fixed tip modes.
struct ContactSolution {
  bool solved = false;  ///< linear system consistent
  Vec3 qdd = Vec3::Zero();
  std::array<Vec2, 2> force{Vec2::Zero(), Vec2::Zero()};  ///< (f, F) ground force on each tip
  std::array<Vec2, 2> tip_accel{Vec2::Zero(), Vec2::Zero()};
  double leg_torque = 0;      ///< N m, motor torque on the leg about B
  double wing_power = 0;      ///< W, both wing motors
  double leg_power = 0;       ///< W
  double friction_power = 0;  ///< W (<= 0)
};

ContactSolution SolveContactModes(const model::RobotParams& robot, const Kinematics& k,
                                  const Drive& drive, const TipModes& modes);

/// Checks that a solution obeys the unilateral and Coulomb conditions of its modes.
/// `violation` returns how far it is off (0 when consistent).
bool IsConsistent(const model::RobotParams& robot, const ContactTolerances& tol,
                  const Kinematics& k, const TipModes& modes, const ContactSolution& sol,
                  double* violation);

/// A tip touches the ground: at (or below) it and not separating.
bool Touching(const ContactTolerances& tol, const TipKinematics& t);

/// Result of choosing the tip modes for continuous motion.
struct ModeChoice {
  TipModes modes{TipMode::kOff, TipMode::kOff};
  ContactSolution solution;
  int consistent_count = 0;  ///< > 1: the contact problem had several solutions (counted)
  bool fallback = false;     ///< none was consistent; the least violating one was taken
};

/// Enumerates the modes of touching tips in a fixed priority (stick, slide-, slide+, off) and
/// returns the first consistent one. `exclude` (per tip) removes a mode whose guard just fired,
/// so the same guard does not fire again at once (the latch of STYLE.md section 5).
ModeChoice ChooseContactModes(const model::RobotParams& robot, const ContactTolerances& tol,
                              const Kinematics& k, const Drive& drive,
                              const std::array<int, 2>& exclude_mask);

/// What an impulsive event is, for the order in which its candidate tip modes are tried.
enum class ImpulseKind {
  kCollision,        ///< one tip strikes; the other, if on the ground, is the old pivot
  kDoubleCollision,  ///< both tips arrive together (e.g. a symmetric landing)
  kActuation,        ///< a motor starts or stops, or a Painleve jam
  kRest,             ///< an impact below the rest speed with the other tip down: both fixed
};

struct ImpulseResult {
  Vec3 qd_plus = Vec3::Zero();
  TipModes modes{TipMode::kOff, TipMode::kOff};
  std::array<Vec2, 2> impulse{Vec2::Zero(), Vec2::Zero()};  ///< ground impulse on each tip
  double dE = 0;
  double contact_work = 0;
  double motor_work_wing = 0, motor_work_leg = 0;
  int consistent_count = 0;
  bool fallback = false;        ///< no consistent solution: the paper's Eq. 21 was applied
  bool cone_exit = false;       ///< the fixed-tip (Eq. 21) impulse would have left the cone
  bool paper_airborne = false;  ///< the paper's airborne leg rule was applied
  bool rest_forced = false;     ///< a rest snap fixed both tips against a (tiny) pulling impulse
};

/// Solves an impulsive event at configuration k (pre-event velocities, pre-event rates in
/// `before`) with post-event rates `after`: p+ = p- + sum J^T Lambda, tip conditions per mode.
/// `collider` is the tip that strikes (collision) or -1.
/// `pivot_rule` decides a motor start or stop (kActuation) with tips on the ground: kPaper fixes
/// them whatever friction that takes (Eq. 21; a tip that would pull still lifts off), kCoulomb
/// keeps them fixed only inside the cone.
ImpulseResult SolveImpulse(const model::RobotParams& robot, const ContactTolerances& tol,
                           const Kinematics& k, const Drive& before, const Drive& after,
                           ImpulseKind kind, int collider, model::AirborneLegRule airborne_rule,
                           model::PivotImpulseRule pivot_rule = model::PivotImpulseRule::kCoulomb);

}  // namespace selfright::tmpl
