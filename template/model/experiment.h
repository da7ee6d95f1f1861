// Plain parameter aggregates of an experiment (robot, actuation, grid, engine settings), in SI
// units and radians, with the paper's values as defaults (Xuan & Li, Sec. III and Fig. 2).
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
/// How the Bullet anchor solves its joints and contacts each step.
enum class BulletSolver {
  kSequentialImpulse,  ///< Bullet's projected Gauss-Seidel, cut off at solver_iterations (or the
                       ///< residual threshold)
  kMlcpDantzig,        ///< btMLCPSolver + btDantzigSolver: a direct solve of the step's mixed LCP
  kMlcpCoulomb,  ///< the same, re-solved until the friction bounds match its own normal impulses
};
inline constexpr NameTable<BulletSolver, 3> kBulletSolverNames{
    {{BulletSolver::kMlcpDantzig, "mlcp_dantzig"},
     {BulletSolver::kMlcpCoulomb, "mlcp_coulomb"},
     {BulletSolver::kSequentialImpulse, "sequential_impulse"}}};
/// How the Bullet anchor represents the robot.
enum class BulletCoordinates {
  kMaximal,  ///< btRigidBody parts joined by btHingeConstraint: the joints are constraint rows of
             ///< the solve
  kReduced,  ///< one btMultiBody (Featherstone): slide x, slide z and hinge y for the body, exact
             ///< hinges; only contacts and drives are solved
};
inline constexpr NameTable<BulletCoordinates, 2> kBulletCoordinatesNames{
    {{BulletCoordinates::kMaximal, "maximal"}, {BulletCoordinates::kReduced, "reduced"}}};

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

/// How an anchor's body carries its mass M (the template's is a point).
enum class AnchorBodyShape {
  kPoint,    ///< a sphere of the tip radius (inertia 0.4 M a^2) plus robot.body_roll_inertia
  kEllipse,  ///< a uniform elliptical plate: I = M (a^2 + b^2) / 4
  kShell,    ///< a thin elliptical shell (a ring of uniform mass per length)
};
inline constexpr NameTable<AnchorBodyShape, 3> kAnchorBodyShapeNames{
    {{AnchorBodyShape::kPoint, "point"},
     {AnchorBodyShape::kEllipse, "ellipse"},
     {AnchorBodyShape::kShell, "shell"}}};
/// The paper's Chrono contact (Sec. V.C): Young's modulus (Pa) and Poisson's ratio.
inline constexpr double kChronoYoungsModulus = 1e5;
inline constexpr double kChronoPoissonRatio = 0.1;
/// An anchor's ground contact.
enum class AnchorContactModel {
  kRigid,        ///< each engine's own stiff contact (the template's rigid point contact)
  kHertz,        ///< compliant: Hertz linearised at the resting load (docs/anchor.md)
  kChronoPaper,  ///< kHertz at the paper's Chrono values (E = 1e5 Pa, nu = 0.1, Sec. V.C)
};
inline constexpr NameTable<AnchorContactModel, 3> kAnchorContactModelNames{
    {{AnchorContactModel::kRigid, "rigid"},
     {AnchorContactModel::kHertz, "hertz"},
     {AnchorContactModel::kChronoPaper, "chrono_paper"}}};

/// The "2-D" robot that every anchor engine builds (docs/anchor.md), and the rules both anchors
/// measure it by. Every value is recorded in the manifest.
struct AnchorSettings {
  double wing_mass = 0.002;    ///< kg, each wing rod (the template's wings are massless)
  double tip_radius = 0.003;   ///< m, sphere at each wing tip (and the body and leg spheres)
  double motor_ramp = 0.01;    ///< s, each motor rate change is ramped over this time (the robot's
                               ///< motors take < 0.04 s, Sec. III)
  double success_hold = 0.03;  ///< s, CoM beyond the outer tip this long = success
  double max_penetration = 0.005;  ///< m, deeper is a numerical fault
  bool start_before_ramp =
      true;  ///< the trial starts at -motor_ramp / 2, where the first ramp begins (false: at t = 0)
  long max_steps =
      2000000;  ///< cap on time steps per anchor trial (duration / dt); a config past it is refused
  double max_trial_wall_s =
      300;  ///< s, wall-clock cap per anchor trial (ends as a numerical fault)

  // Relaxations of the template's approximations (docs/anchor.md, "Relaxing the template"). Each
  // default is the robot the template describes (as closely as a rigid-body engine builds it).
  double leg_link_mass =
      0.0;  ///< kg, a uniform leg link from B to the leg's point mass (0: massless)
  AnchorBodyShape body_shape = AnchorBodyShape::kPoint;  ///< how the body's mass is distributed
  double body_half_length = 0.06;  ///< m, the ellipse's semi-axis along the wings (x in the body)
  double body_half_height = 0.02;  ///< m, its semi-axis across them (z in the body)
  /// N m / rad, a torsion spring between each wing's motor and the wing (the motor follows the
  /// profile, the wing follows the motor through the spring); infinite: the rigid drive.
  double wing_spring_stiffness = std::numeric_limits<double>::infinity();
  double wing_spring_damping = 0.0;  ///< N m s / rad, in parallel with the spring
  AnchorContactModel contact_model = AnchorContactModel::kRigid;
  double contact_youngs_modulus = 1e5;  ///< Pa, hertz / chrono_paper (Sec. V.C: 1e5)
  double contact_poisson_ratio = 0.1;   ///< hertz / chrono_paper (Sec. V.C: 0.1)
};

/// The Bullet anchor's numerical settings. Every value is recorded in the manifest.
struct BulletSettings {
  double time_step = 1e-4;  ///< s, fixed step: stepSimulation(dt, 0, dt)
  BulletSolver solver = BulletSolver::kMlcpCoulomb;
  BulletCoordinates coordinates = BulletCoordinates::kMaximal;
  int solver_iterations =
      10000;  ///< sequential impulse iteration cap (also the MLCPs' fallback), [1, 100000]
  double solver_residual_threshold = 1e-12;  ///< sequential impulse: stop below this least-squares
                                             ///< residual (0 = run every iteration)
  bool split_impulse = false;                ///< penetration recovery by a separate position solve
  /// mlcp_coulomb: start the friction-bound fixed point from the previous step's normal impulses
  /// (the solution branch the motion is on) rather than from Bullet's frictionless-normal bounds,
  /// which can land on a lift-off solution at a pivot (docs/anchor.md, "Which Coulomb solution").
  bool coulomb_warm_bounds = true;
  double erp = 0.2;                          ///< error reduction parameter (joints and contacts)
  double cfm = 1e-10;                        ///< constraint force mixing (regularizes the MLCP)
  double split_penetration_threshold = 0.0;  ///< m; Bullet's default -0.04 adds energy
  double ground_margin = 0.0;                ///< m, collision margin of the ground plane
  /// N m, each joint motor (impulse cap = torque * dt). Unbounded by default: the template's
  /// profiles are prescribed whatever torque they take, and a finite cap binds at impacts once
  /// the step is small enough (50 N m yielded 0.07 deg at dt 2.5e-5), so a time-step variant
  /// would change the robot, not only the numerics (docs/anchor.md).
  double motor_torque_cap = std::numeric_limits<double>::infinity();
  double motor_position_gain =
      1.0;  ///< fraction of a joint's position error corrected per step, (0, 1]
  /// Substeps of a step in which a contact sphere lands (reaches the ground, or is still
  /// approaching it): Bullet resolves an impact within the step it happens in, with that whole
  /// step's gravity and drive impulses mixed in, so a landing's outcome carried an error of the
  /// order of the step (docs/anchor.md, "Impacts in substeps"). 1: every step whole.
  int impact_substeps = 8;
};

/// The MuJoCo anchor's numerical settings. Every value is recorded in the manifest.
enum class MujocoIntegrator { kEuler, kImplicit };
enum class MujocoCone { kPyramidal, kElliptic };
enum class MujocoSolver { kNewton, kCG, kPGS };
inline constexpr NameTable<MujocoIntegrator, 2> kMujocoIntegratorNames{
    {{MujocoIntegrator::kImplicit, "implicit"}, {MujocoIntegrator::kEuler, "euler"}}};
inline constexpr NameTable<MujocoCone, 2> kMujocoConeNames{
    {{MujocoCone::kElliptic, "elliptic"}, {MujocoCone::kPyramidal, "pyramidal"}}};
inline constexpr NameTable<MujocoSolver, 3> kMujocoSolverNames{
    {{MujocoSolver::kNewton, "newton"}, {MujocoSolver::kCG, "cg"}, {MujocoSolver::kPGS, "pgs"}}};
struct MujocoSettings {
  double time_step = 5e-5;  ///< s
  MujocoIntegrator integrator = MujocoIntegrator::kImplicit;
  MujocoCone cone = MujocoCone::kElliptic;
  MujocoSolver solver = MujocoSolver::kNewton;
  double tolerance = 1e-12;   ///< solver tolerance
  int iterations = 100;       ///< solver iteration cap
  double impratio = 10.0;     ///< ratio of friction to normal impedance (MuJoCo's impratio)
  int noslip_iterations = 0;  ///< MuJoCo's no-slip post-pass on friction (0: off)
  double contact_time_constant = 4e-4;  ///< s, solref[0] of the wing-ground contacts (8 dt)
  double contact_damping_ratio = 5.0;   ///< solref[1]
  double contact_impedance_min = 0.99, contact_impedance_max = 0.999;  ///< solimp[0], solimp[1]
  double contact_impedance_width = 0.001;                              ///< m, solimp[2]
  double drive_time_constant = 2e-4;  ///< s, solref[0] of the joint drives (equality constraints)
  double drive_impedance = 0.9999;    ///< solimp[0] = solimp[1] of the joint drives
};

struct ControlSettings {
  ControlStrategy strategy = ControlStrategy::kNone;  ///< Sec. VI
  bool single_stroke =
      false;  ///< leg holds after the first stroke after wing stop (Eq. 22's claim)
};

struct OutputSettings {
  bool trajectories = false;     ///< write a trajectory CSV per cell (large)
  double figure_width_in = 7.0;  ///< in: 3.5 a single column, 7 a double
  double figure_font_pt = 9.0;   ///< pt, the figures' text at that width
  std::vector<std::string> figure_formats{
      "svg", "png", "pdf"};  ///< svg always; png and pdf rendered by librsvg + cairo
};

/// Pass/fail thresholds `selfright run` checks after the comparison (CI agreement tests); the
/// defaults never fail.
struct AgreementThresholds {
  Pairing pairing = Pairing::kWholeAttempt;  ///< template against each anchor
  bool certain_cells_only = true;            ///< judge agreement on the certain cells, else on all
  double min_agreement = 0.0;                ///< per map, fraction of agreeing cells
  double max_mean_abs_offset_deg = 180.0;    ///< per map, mean |boundary offset|, deg
};

/// Degrees start, start + step, ..., stop (from an integer count, as config ranges are read),
/// in radians.
inline std::vector<double> DegRange(double start, double stop, double step) {
  std::vector<double> v;
  const long n = std::lround((stop - start) / step);
  for (long i = 0; i <= n; ++i)
    v.push_back(DegToRad(i == n ? stop : start + static_cast<double>(i) * step));
  return v;
}

/// What `selfright run` does with a config (one config file per paper analysis).
enum class AnalysisKind {
  kSweep,            ///< engines x attempts over the grid, then the comparison (Figs. 1F, 6-9)
  kBarrierMap,       ///< E_barrier over wing angle x leg angle (Fig. 4B); no trials
  kEnergyLandscape,  ///< energy over the potential landscape vs body roll, per phase (Fig. 5)
  kDesign,           ///< Sec. VII sign verdicts, and finite-difference sensitivity of E_cum
  kValidity,         ///< each [grid.sweep] key swept alone from the config's value: the anchor
                     ///< maps' shifts and the template's agreement per assumption
};
inline constexpr NameTable<AnalysisKind, 5> kAnalysisKindNames{
    {{AnalysisKind::kSweep, "sweep"},
     {AnalysisKind::kBarrierMap, "barrier_map"},
     {AnalysisKind::kEnergyLandscape, "energy_landscape"},
     {AnalysisKind::kDesign, "design"},
     {AnalysisKind::kValidity, "validity"}}};
struct AnalysisSettings {
  AnalysisKind kind = AnalysisKind::kSweep;
  bool energy_figures = false;  ///< sweep: a heatmap of every budget term per engine and phase
  std::vector<double> barrier_wing_angle = DegRange(5.0, 85.0, 5.0);    ///< rad (Fig. 4B axes)
  std::vector<double> barrier_leg_angle = DegRange(-90.0, 90.0, 10.0);  ///< rad
  std::vector<double> landscape_phases{0.25, 0.5};  ///< Fig. 5 trials at [trial]'s amplitudes
  long design_samples = 2000;                       ///< Sec. VII random designs
  long design_seed = 1;
  double design_relative_step = 0.01;  ///< central differences at p (1 +- h) for dE_cum/dp
};

/// A whole experiment: what a config file describes once validated.
struct ExperimentSpec {
  std::string name = "paper";
  RobotParams robot;
  ActuationParams actuation;
  TrialPoint point;
  GridSpec grid;
  TemplateSettings template_settings;
  AnchorSettings anchor;
  BulletSettings bullet;
  MujocoSettings mujoco;
  ControlSettings control;
  std::vector<Engine> engines{Engine::kTemplate, Engine::kBullet, Engine::kMujoco};
  /// What `selfright run` sweeps per engine: the whole attempt and/or the single stroke.
  std::vector<Attempt> attempts{Attempt::kWhole, Attempt::kSingleStroke};
  /// Numerical variants `selfright run` adds for every anchor, to tell certain cells from
  /// uncertain ones: "time_step/2", "time_step/4", "solver".
  std::vector<std::string> anchor_variants{"time_step/2"};
  OutputSettings output;
  AgreementThresholds thresholds;
  AnalysisSettings analysis;
};

inline const char* IntegratorName(Integrator i) { return NameIn(kIntegratorNames, i); }
inline const char* AnalysisKindName(AnalysisKind k) { return NameIn(kAnalysisKindNames, k); }
const char* EngineName(Engine e);
inline const char* BulletSolverName(BulletSolver s) { return NameIn(kBulletSolverNames, s); }
inline const char* BulletCoordinatesName(BulletCoordinates c) {
  return NameIn(kBulletCoordinatesNames, c);
}

}  // namespace selfright::model
