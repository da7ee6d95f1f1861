// What every anchor engine measures the same way: the "2-D" robot's trial
// protocol. An engine supplies its scene and its step behind AnchorEngine; this unit drives the
// joints on the ramped profiles, logs contact events, judges the outcome, splits the energy
// budget into the template's terms (Sec. V.B) and fills the diagnostics and trajectory samples.
// It depends on no engine, so the anchors cannot drift apart in what they report.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "anchor/relaxations.h"
#include "experiment/spec.h"
#include "model/actuation.h"
#include "model/trial_result.h"

namespace selfright::anchor {

/// The parts of the "2-D" robot, in the order every anchor uses (docs/anchor.md).
enum AnchorPart : int {
  kAnchorBody = 0,
  kAnchorLeftWing = 1,
  kAnchorRightWing = 2,
  kAnchorLeg = 3
};
inline constexpr int kAnchorParts = 4;
/// A part whose contact sphere is this close to the ground touches it (m): a hundredth of the 3 mm
/// tip radius, one rule for every engine's contact events (Bullet's manifold points, MuJoCo's
/// listed contacts). A resting tip is below the ground (penetration 6e-14 m in Bullet, 6.7e-6 m in
/// MuJoCo's soft contact, AnchorConformance.RestsOnBothTipsWithoutDrift), so it touches in both.
inline constexpr double kAnchorTouchDistance = 1e-5;
/// The part indices and the touch rule under the short names each engine's scene uses, written
/// once here (`using namespace anchor::anchor_names;` inside an engine's own file).
namespace anchor_names {
inline constexpr int kBody = kAnchorBody, kLeftWing = kAnchorLeftWing,
                     kRightWing = kAnchorRightWing, kLeg = kAnchorLeg, kParts = kAnchorParts;
inline constexpr double kTouchDistance = kAnchorTouchDistance;
}  // namespace anchor_names
/// The part of the robot an anchor part index is (the event log's `tip`), and its name.
model::Part PartOfAnchor(int part);
const char* AnchorPartName(int part);

/// A vector in the x-z plane (frames.h), SI units.
struct PlanarVector {
  double x = 0, z = 0;
};

/// The robot's pose when a scene is built: joints at these angles (template convention), the
/// wing tips on the ground unless lifted by `lift` (m).
struct AnchorPose {
  double wing_angle = 0, leg_angle = 0, lift = 0;
};

/// What an engine reports of its robot after each step (and after it is built).
struct AnchorObservation {
  std::array<PlanarVector, kAnchorParts>
      contact_centre{};                               ///< m, centre of each part's contact sphere
  std::array<PlanarVector, kAnchorParts> velocity{};  ///< m/s, of each part's centre of mass
  std::array<bool, kAnchorParts> touching{};          ///< in contact with the ground
  std::array<double, kAnchorParts>
      joint_angle{};          ///< rad, template convention; [kAnchorBody] unused
  PlanarVector body;          ///< m, the body's centre (B)
  PlanarVector com;           ///< m, centre of mass of the whole robot
  PlanarVector com_velocity;  ///< m/s
  double body_roll = 0;       ///< rad, unwrapped, positive clockwise (frames.h)
  double kinetic = 0;         ///< J
  double potential = 0;       ///< J, sum of m g . p over the parts (zero at the origin)
  double out_of_plane = 0;    ///< m, worst |y| of any part (0 for planar coordinates)
  std::string fault;          ///< non-empty when the engine itself reports numerical trouble
};

/// Work done on the robot over the last step, J.
struct AnchorStepWork {
  std::array<double, kAnchorParts> joint{};  ///< each joint drive ([kAnchorBody] unused)
  double ground = 0;                         ///< the ground's contact forces or impulses, in all
  double ground_normal = 0;          ///< of that, their normal components; the rest is friction's
  double ground_normal_impulse = 0;  ///< N s, the ground's normal impulse on the robot in the step
};

/// The joint references of one step from t to t1 (template convention), on the ramped profiles.
/// Each engine takes what its drive needs.
struct AnchorDrive {
  double t = 0, t1 = 0;
  std::array<double, kAnchorParts> angle{};      ///< rad, at t
  std::array<double, kAnchorParts> rate{};       ///< rad/s, at t
  std::array<double, kAnchorParts> accel{};      ///< rad/s^2, at t
  std::array<double, kAnchorParts> angle_end{};  ///< rad, at t1
  std::array<double, kAnchorParts> mean_rate{};  ///< rad/s, (angle_end - angle) / (t1 - t)
};

/// One engine's scene and step.
class AnchorEngine {
 public:
  virtual ~AnchorEngine() = default;
  /// The fixed step, s.
  virtual double time_step() const = 0;
  /// Sets the joint drives for the next step.
  virtual void Drive(const AnchorDrive& drive) = 0;
  /// Advances one step; observation() and last_work() then describe its end.
  virtual void Step() = 0;
  virtual const AnchorObservation& observation() const = 0;
  virtual const AnchorStepWork& last_work() const = 0;
  /// Engine-specific diagnostics after a trial (e.g. solver fallbacks).
  virtual void AddDiagnostics(model::AnchorDiagnostics& d) const { (void)d; }
};

/// Builds a fresh engine (a new world) with the robot in `pose` under `gravity` (m/s^2).
using AnchorEngineFactory =
    std::function<std::unique_ptr<AnchorEngine>(const AnchorPose& pose, PlanarVector gravity)>;

/// Everything a trial needs beyond the engine.
struct AnchorTrialSpec {
  model::RobotParams robot;
  model::ActuationParams actuation;
  model::TrialPoint point;
  AnchorSettings anchor;
  model::ControlSettings control;
};
AnchorTrialSpec MakeAnchorTrialSpec(const experiment::ExperimentSpec& e,
                                    const model::TrialPoint& point);

/// Runs one trial on a fresh engine from `make`. Numerical trouble is an outcome, not a crash.
/// `trajectory` receives a sample every `sample_interval` s (at the first step at or after each
/// multiple of it).
model::TrialResult RunAnchorTrial(const AnchorTrialSpec& spec, const std::string& engine_name,
                                  const AnchorEngineFactory& make,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  double sample_interval = 1e-3);

/// The barrier of the anchor's own mass distribution (wing rods included): the CoM rising from
/// rest on both tips to straight above the lower-barrier tip (Fig. 4A), tip-sphere centres as
/// pivots.
double AnchorBarrier(const AnchorTrialSpec& s, double theta_w, double theta_l);
/// Each side's barrier of the same (the CoM over the left tip, over the right); AnchorBarrier is
/// the lower.
struct AnchorBarrierSides {
  double left = 0, right = 0;
};
AnchorBarrierSides AnchorBarriers(const AnchorTrialSpec& s, double theta_w, double theta_l);

/// The joint drive of the ramped profiles over the step [t, t1]: references at t and t1, the
/// mean rate over the step exact for the ramped profile.
AnchorDrive DriveFor(const model::ActuationProfile& prof, double t, double t1, double ramp);
/// A drive that holds the joints at fixed angles.
AnchorDrive HoldDrive(double wing_angle, double leg_angle);

}  // namespace selfright::anchor
