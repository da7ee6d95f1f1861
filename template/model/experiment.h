// The template's parameters, in SI units and radians, with the paper's values as defaults (Xuan &
// Li, Sec. III and Fig. 2): robot, actuation, a trial's point, the grid of points, the template
// runner's settings and the control strategy; and the engine enum. Each anchor engine's settings
// are in its folder, the whole experiment in experiment/spec.h.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "frames.h"
#include "vocabulary.h"

namespace selfright::model {

/// Mass and geometry of the template (Fig. 2A). All SI.
struct RobotParams {
  double body_mass = 0.21;         ///< M, kg, > 0, Fig. 2A
  double leg_mass = 0.05;          ///< m, kg, > 0, Fig. 2A
  double wing_length = 0.12;       ///< R, m, > 0, Fig. 2A
  double leg_length = 0.07;        ///< r, m, > 0, Fig. 2A
  double friction = 1.0;           ///< mu, wing tip on ground, >= 0, Fig. 2A
  double gravity = 9.81;           ///< g, m/s^2, > 0
  double body_roll_inertia = 0.0;  ///< I_B about B, kg m^2, >= 0; 0 in the paper (point mass)
};

/// Prescribed motor profiles (Fig. 1E, 2B). Rates in rad/s, times in s.
struct ActuationParams {
  double wing_opening_speed = DegToRad(300.0);  ///< omega_W opening, rad/s, > 0, Sec. III
  double wing_closing_speed = DegToRad(250.0);  ///< omega_W closing, rad/s, > 0, Sec. III
  double wing_hold = 1.0;             ///< s, >= 0, time held fully open (not given in the paper)
  double wing_period = 2.0;           ///< s, > 0, Sec. III; one attempt lasts one wing period
  double leg_stroke_duration = 0.15;  ///< s, > 0, Sec. III (constant, so omega_L = 2 A_L / 0.15 s)
  double leg_hold = 0.25;             ///< s, >= 0, held at each extreme, Sec. V.B
  double leg_period = 0.8;            ///< s, = 2 (stroke + hold), Sec. III
  double leg_first_direction = 1.0;   ///< +1: first stroke toward +theta_L (Fig. 1E); -1 mirrors it
};

/// One point of the swept space: what a single trial needs beyond the robot and profiles.
struct TrialPoint {
  double wing_amplitude = DegToRad(76.0);  ///< A_W, rad, in (0, 90 deg), Fig. 1F
  double leg_amplitude = DegToRad(40.0);   ///< A_L, rad, in [0, 180 deg)
  double phase = 0.5;                      ///< phi = dt / T_leg, dimensionless, in [0, 1), Fig. 1E
};

/// The grid axes of a sweep; the cell index -> point mapping is in grid.h. Defaults: the
/// paper's Fig. 7 grid (Sec. III) at the example bad and good phases of Fig. 1F.
struct GridSpec {
  std::vector<double> wing_amplitude{DegToRad(66.0), DegToRad(68.0), DegToRad(70.0),
                                     DegToRad(72.0), DegToRad(74.0), DegToRad(76.0),
                                     DegToRad(78.0), DegToRad(80.0)};  ///< rad
  std::vector<double> leg_amplitude{DegToRad(20.0), DegToRad(30.0), DegToRad(40.0), DegToRad(50.0),
                                    DegToRad(60.0)};  ///< rad
  std::vector<double> phase{0.25, 0.5};               ///< dimensionless
  /// Further swept parameters ([grid.sweep]): any numeric config key outside [trial] and
  /// [grid], with values in the key's file units, or a key with named choices (e.g.
  /// "control.strategy"). They vary slowest in the cell index.
  struct Swept {
    std::string key;                   ///< dotted config key, e.g. "robot.friction_coefficient"
    std::vector<double> values;        ///< as written in the file (degrees for _deg keys); for a
                                       ///< choice key, 0, 1, ... indexing `choices`
    std::vector<std::string> choices;  ///< a choice key's values as written; empty for numbers
  };
  std::vector<Swept> sweep;
  /// Cap on the number of cells (axes x sweep values), checked before anything runs.
  long max_cells = 1000000;
};

enum class Integrator { kAccurate, kPaperEuler };
inline constexpr NameTable<Integrator, 2> kIntegratorNames{
    {{Integrator::kAccurate, "accurate"}, {Integrator::kPaperEuler, "paper_euler"}}};
/// What a leg motor start or stop does while no tip touches the ground (Eq. 17 is silent).
enum class AirborneLegRule {
  kPaper,            ///< body frame keeps its rotation rate, CoM velocity unchanged (Eq. 17)
  kAngularMomentum,  ///< angular momentum about the CoM conserved (no external impulse)
};
inline constexpr NameTable<AirborneLegRule, 2> kAirborneLegRuleNames{
    {{AirborneLegRule::kPaper, "paper"}, {AirborneLegRule::kAngularMomentum, "angular_momentum"}}};
/// What a motor start or stop does to a tip touching the ground (Eq. 21 vs Coulomb).
enum class PivotImpulseRule {
  kCoulomb,  ///< the touching tips stay fixed only within the friction cone (mu); else they slide
             ///< or lift off
  kPaper,  ///< Eq. 21: the touching tips stay fixed whatever friction that takes; a tip that would
           ///< pull lifts off
  kPaperPivot,  ///< Eq. 21 at every motor event but a leg start or stop while the wings open,
                ///< where the tips slide (the paper's Approximation 3) and Coulomb friction
                ///< bounds the impulse as kCoulomb does
};
inline constexpr NameTable<PivotImpulseRule, 3> kPivotImpulseRuleNames{
    {{PivotImpulseRule::kPaper, "paper"},
     {PivotImpulseRule::kCoulomb, "coulomb"},
     {PivotImpulseRule::kPaperPivot, "paper_pivot"}}};
enum class ControlStrategy { kNone, kLegAfterCollision };
inline constexpr NameTable<ControlStrategy, 2> kControlStrategyNames{
    {{ControlStrategy::kNone, "none"},
     {ControlStrategy::kLegAfterCollision, "leg_after_collision"}}};
enum class Engine { kTemplate, kBullet, kMujoco };

/// Numerical settings of the template runner. Every tolerance has its reason in docs/template.md.
struct TemplateSettings {
  Integrator integrator = Integrator::kAccurate;
  double relative_tolerance = 1e-11;  ///< Runge-Kutta-Fehlberg 7(8) local error, relative
  double absolute_tolerance =
      1e-13;  ///< Runge-Kutta-Fehlberg 7(8) local error, absolute (m, m/s, J)
  double event_time_tolerance = 1e-12;  ///< s, width of the bracket each guard root is refined to
  double euler_time_step = 1e-4;        ///< s, paper_euler step, Sec. IV (as the paper did)
  AirborneLegRule airborne_leg_rule = AirborneLegRule::kPaper;
  PivotImpulseRule pivot_impulse_rule = PivotImpulseRule::kPaper;
  long max_events = 20000;    ///< cap on hybrid events per trial (ends with kEventCap)
  long max_steps = 10000000;  ///< cap on integrator steps per trial (ends as a numerical fault)
  double max_trial_wall_s =
      300;  ///< s, wall-clock cap per trial: a safety valve, the one machine-dependent rule
  double rest_speed = 1e-4;  ///< rest threshold on impact speed, in units of sqrt(g R)
};

struct ControlSettings {
  ControlStrategy strategy = ControlStrategy::kNone;  ///< Sec. VI
  bool single_stroke =
      false;  ///< leg holds after the first stroke after wing stop (Eq. 22's claim)
  /// Repeated attempts (model/repeated.h): the periods of the wing cycles before attempts 2, 3,
  /// ..., in s; empty for one attempt. The leg oscillates through them all.
  std::vector<double> wing_cycle_periods;
};

inline const char* IntegratorName(Integrator i) { return NameIn(kIntegratorNames, i); }
const char* EngineName(Engine e);

}  // namespace selfright::model
