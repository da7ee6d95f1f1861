// The anchors' relaxations of the template's approximations (docs/anchor.md, "Relaxing the
// template"), each checked against physics computed here independently of the code under test: a
// compliant contact rests as deep as Hertz says and takes no bounce, a wing spring sags by the
// body's weight over its stiffness, the body's mass distribution and the leg link's mass set how
// far the airborne body turns when the leg swings (angular momentum), and the rules refuse what an
// engine cannot build.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "anchor/anchor_probes.h"
#include "anchor/relaxations.h"
#include "bullet_anchor/bullet_engine.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/errors.h"
#include "model/frames.h"
#include "mujoco_anchor/mujoco_engine.h"

namespace selfright::anchor {
namespace {

using namespace model;
using namespace experiment;
using namespace bullet_anchor;
using namespace mujoco_anchor;

struct EngineOf {
  const char* name;
  AnchorEngineFactory (*make)(const AnchorTrialSpec&, const ExperimentSpec&);
};
AnchorEngineFactory Bullet(const AnchorTrialSpec& s, const ExperimentSpec& e) {
  return bullet_anchor::BulletFactory(s, e.bullet);
}
AnchorEngineFactory Mujoco(const AnchorTrialSpec& s, const ExperimentSpec& e) {
  return mujoco_anchor::MujocoFactory(s, e.mujoco);
}
const EngineOf kBoth[] = {{"bullet", &Bullet}, {"mujoco", &Mujoco}};

AnchorDrive Hold(double wing, double leg) {
  AnchorDrive d;
  d.angle = {0.0, wing, wing, leg};
  d.angle_end = d.angle;
  return d;
}

/// The engine `make` builds, resting on both tips with the wings held at `wing`, after `t` s.
std::unique_ptr<AnchorEngine> Rest(const AnchorEngineFactory& make, const ExperimentSpec& e,
                                   double wing, double t) {
  std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{wing, 0.0, 0.0}, PlanarVector{0.0, -e.robot.gravity});
  const AnchorDrive hold = Hold(wing, 0.0);
  for (long k = std::lround(t / engine->time_step()); k > 0; --k) {
    engine->Drive(hold);
    engine->Step();
  }
  return engine;
}

double MeanTipPenetration(const AnchorEngine& engine, double tip_radius) {
  const AnchorObservation& o = engine.observation();
  return tip_radius -
         0.5 * (o.contact_centre[kAnchorLeftWing].z + o.contact_centre[kAnchorRightWing].z);
}

TEST(CompliantContact, BulletRestsAsDeepAsHertzSays) {
  // Hertz: a sphere of radius a on a flat of the same material, E* = E / (2 (1 - nu^2)), carries
  // F = 4/3 E* sqrt(a) d^1.5; at rest each tip carries half the robot's weight. The anchor's
  // spring passes through that point, so the mean of the two tips' depths is Hertz's.
  for (const double E : {1e6, 1e8}) {
    ExperimentSpec e = LoadPaperConfig();
    e.anchor.contact_model = AnchorContactModel::kHertz;
    e.anchor.contact_youngs_modulus = E;
    const double nu = e.anchor.contact_poisson_ratio, a = e.anchor.tip_radius;
    const double e_star = E / (2 * (1 - nu * nu));
    const double f0 =
        0.5 * (e.robot.body_mass + e.robot.leg_mass + 2 * e.anchor.wing_mass) * e.robot.gravity;
    const double hertz = std::pow(3 * f0 / (4 * e_star * std::sqrt(a)), 2.0 / 3.0);
    const AnchorTrialSpec spec = MakeAnchorTrialSpec(e, TrialPoint{DegToRad(70), 0, 0});
    const double depth = MeanTipPenetration(*Rest(Bullet(spec, e), e, DegToRad(70), 1.0), a);
    std::printf("E = %g Pa: resting depth %.6g m, Hertz %.6g m\n", E, depth, hertz);
    EXPECT_NEAR(depth, hertz, 0.01 * hertz) << "E = " << E;
    // Restitution 0: after a 2 cm drop onto the critically damped spring the robot sinks past
    // its resting depth and comes back up to it, no higher: the CoM rises from its lowest point
    // by at most what the tips come back (a bounce would lift it above its rest).
    const SceneProbe drop = ProbeDrop(spec, Bullet(spec, e), DegToRad(70), 0.02, 0.5);
    std::printf("  drop: deepest %.6g m, CoM rise %.6g m\n", drop.max_penetration,
                drop.max_rebound);
    EXPECT_GT(drop.max_penetration, hertz) << "E = " << E;
    EXPECT_LE(drop.max_rebound, (drop.max_penetration - hertz) * 1.01 + 1e-7) << "E = " << E;
  }
  // The rigid contact rests where it touches.
  const ExperimentSpec rigid = LoadPaperConfig();
  const AnchorTrialSpec spec = MakeAnchorTrialSpec(rigid, TrialPoint{DegToRad(70), 0, 0});
  EXPECT_LT(MeanTipPenetration(*Rest(Bullet(spec, rigid), rigid, DegToRad(70), 0.2),
                               rigid.anchor.tip_radius),
            1e-6);
}

TEST(CompliantContact, TheChronoPresetIsThePapersValuesAndMujocoIsRefused) {
  const auto refused = [](const ConfigOverrides& ov, const std::string& key) {
    try {
      LoadPaperConfig(ov);
    } catch (const InputError& err) {
      return std::string(err.what()).find(key) != std::string::npos;
    }
    return false;
  };
  const ConfigOverride bullet_only{"engines.run", "[\"template\", \"bullet\"]", "--set"};
  const ConfigOverride deep{"anchor.max_penetration_m", "0.02", "--set"};
  // The paper's Chrono contact (Sec. V.C) with Chrono's 0.1 m effective radius rests 1.55 mm
  // deep: 4.977 mm, the 3 mm sphere's depth under `hertz` at the same material, times
  // (0.003 / 0.1)^(1/3).
  const ExperimentSpec chrono =
      LoadPaperConfig({bullet_only, deep, {"anchor.contact_model", "\"chrono_paper\"", "--set"}});
  const ContactSpring c = AnchorContactSpring(chrono.robot, chrono.anchor);
  EXPECT_EQ(c.radius, 0.1);
  EXPECT_NEAR(c.resting_penetration, 1.5464e-3, 1e-6);
  const ExperimentSpec sphere =
      LoadPaperConfig({bullet_only,
                       deep,
                       {"anchor.contact_model", "\"hertz\"", "--set"},
                       {"anchor.contact_youngs_modulus_pa", "1e5", "--set"},
                       {"anchor.contact_poisson_ratio", "0.1", "--set"}});
  const ContactSpring s = AnchorContactSpring(sphere.robot, sphere.anchor);
  EXPECT_EQ(s.radius, sphere.anchor.tip_radius);
  EXPECT_NEAR(s.resting_penetration, 4.977e-3, 1e-6);
  EXPECT_NEAR(c.resting_penetration / s.resting_penetration, std::cbrt(0.003 / 0.1), 1e-12);
  // Another modulus under the preset's name, MuJoCo, or a fault bound below the resting depth.
  EXPECT_TRUE(refused({bullet_only,
                       deep,
                       {"anchor.contact_model", "\"chrono_paper\"", "--set"},
                       {"anchor.contact_youngs_modulus_pa", "2e5", "--set"}},
                      "anchor.contact_youngs_modulus_pa"));
  EXPECT_TRUE(refused({deep, {"anchor.contact_model", "\"chrono_paper\"", "--set"}},
                      "MuJoCo cannot build"));
  // The fault bound must leave three resting depths: the 3 mm sphere's 5 mm needs it raised.
  EXPECT_TRUE(refused({bullet_only, {"anchor.contact_model", "\"hertz\"", "--set"}},
                      "anchor.max_penetration_m"));
}

TEST(WingSpring, TheWingsSagByTheBodysWeightOverTheStiffness) {
  // Frictionless tips (no horizontal force at either): each wing carries half the weight of
  // body, leg and the wings (less its own half-rod), N = (M + m + m_w) g / 2 at the tip, so its
  // spring holds N R cos(theta) = k (theta_motor - theta).
  for (const EngineOf& en : kBoth) {
    ExperimentSpec e = LoadPaperConfig();
    e.robot.friction = 0;
    e.anchor.wing_spring_stiffness = 10;
    e.anchor.wing_spring_damping = 0.05;
    const double motor = DegToRad(60), k = e.anchor.wing_spring_stiffness;
    const double n =
        0.5 * (e.robot.body_mass + e.robot.leg_mass + e.anchor.wing_mass) * e.robot.gravity;
    double theta = motor;
    for (int i = 0; i < 50; ++i) theta = motor - n * e.robot.wing_length * std::cos(theta) / k;
    const AnchorTrialSpec spec = MakeAnchorTrialSpec(e, TrialPoint{motor, 0, 0});
    const std::unique_ptr<AnchorEngine> engine = Rest(en.make(spec, e), e, motor, 1.0);
    for (const int w : {kAnchorLeftWing, kAnchorRightWing}) {
      const double sag = motor - engine->observation().joint_angle[static_cast<std::size_t>(w)];
      std::printf("%s %s wing sags %.5f deg (statics %.5f deg)\n", en.name, AnchorPartName(w),
                  RadToDeg(sag), RadToDeg(motor - theta));
      EXPECT_NEAR(sag, motor - theta, 0.02 * (motor - theta)) << en.name << " " << w;
    }
  }
}

TEST(WingSpring, ARigidDriveHoldsTheWingsWhereTheMotorIs) {
  for (const EngineOf& en : kBoth) {
    ExperimentSpec e = LoadPaperConfig();
    e.robot.friction = 0;
    const AnchorTrialSpec spec = MakeAnchorTrialSpec(e, TrialPoint{DegToRad(60), 0, 0});
    const std::unique_ptr<AnchorEngine> engine = Rest(en.make(spec, e), e, DegToRad(60), 0.5);
    EXPECT_NEAR(engine->observation().joint_angle[kAnchorLeftWing], DegToRad(60), DegToRad(0.01))
        << en.name;
  }
}

/// The body's roll when the airborne robot (no gravity) swings its leg from 0 to `leg` with the
/// wings held at `wing`: a smooth stroke, then a hold.
double RollAfterLegSwing(const AnchorEngineFactory& make, double wing, double leg) {
  const std::unique_ptr<AnchorEngine> engine =
      make(AnchorPose{wing, 0.0, 0.05}, PlanarVector{0.0, 0.0});
  const double dt = engine->time_step(), T = 0.2;
  const auto at = [&](double t, double* rate, double* accel) {
    const double s = std::min(t, T) / T;
    if (rate) *rate = t < T ? leg * kPi * std::sin(kPi * s) / (2 * T) : 0;
    if (accel) *accel = t < T ? leg * kPi * kPi * std::cos(kPi * s) / (2 * T * T) : 0;
    return 0.5 * leg * (1 - std::cos(kPi * s));
  };
  const double roll0 = engine->observation().body_roll;
  for (long k = 0; k < std::lround((T + 0.05) / dt); ++k) {
    AnchorDrive d = Hold(wing, 0.0);
    d.t = static_cast<double>(k) * dt;
    d.t1 = d.t + dt;
    d.angle[kAnchorLeg] = at(d.t, &d.rate[kAnchorLeg], &d.accel[kAnchorLeg]);
    d.angle_end[kAnchorLeg] = at(d.t1, nullptr, nullptr);
    d.mean_rate[kAnchorLeg] = (d.angle_end[kAnchorLeg] - d.angle[kAnchorLeg]) / dt;
    engine->Drive(d);
    engine->Step();
  }
  return engine->observation().body_roll - roll0;
}

/// The same from angular momentum (zero about the CoM throughout): the body with both wing rods
/// as one rigid base, the leg (its sphere, and its link's mass when it has one) as the other; the
/// base turns by -integral N / D over the leg angle (docs/anchor.md).
double RollFromAngularMomentum(const ExperimentSpec& e, double wing, double leg) {
  const double M = e.robot.body_mass, m = e.robot.leg_mass, mw = e.anchor.wing_mass;
  const double R = e.robot.wing_length, r = e.robot.leg_length, a = e.anchor.tip_radius;
  const double ml = e.anchor.leg_link_mass;
  const double mL = m + ml, d = (m * r + ml * 0.5 * r) / mL;  // the leg's mass and CoM from B
  const double I_leg =
      0.4 * m * a * a + m * (r - d) * (r - d) + ml * (r * r / 12 + (0.5 * r - d) * (0.5 * r - d));
  const double Mb = M + 2 * mw, mu = Mb * mL / (Mb + mL);
  const double zc = -2 * mw * 0.5 * R * std::sin(wing) / Mb;  // the base's CoM below B
  const double dx = 0.5 * R * std::cos(wing), dz = -0.5 * R * std::sin(wing) - zc;
  const double I_base = AnchorBodyInertia(e.robot, e.anchor) + M * zc * zc +
                        2 * (mw * R * R / 12 + mw * (dx * dx + dz * dz));
  double turn = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double th = leg * (i + 0.5) / n;
    const double num = I_leg + mu * (d * d - zc * d * std::cos(th));
    const double den = I_base + I_leg + mu * (d * d - 2 * d * zc * std::cos(th) + zc * zc);
    turn += num / den * leg / n;
  }
  return turn;
}

/// In both engines: the body's turn under `set` (the 40 deg swing with the wings at 70 deg) is
/// the angular momentum's to 1 %.
void ExpectTurnAsAngularMomentumSays(const std::string& what,
                                     const std::function<void(ExperimentSpec&)>& set) {
  for (const EngineOf& en : kBoth) {
    ExperimentSpec e = LoadPaperConfig();
    set(e);
    const double wing = DegToRad(70), leg = DegToRad(40);
    const AnchorTrialSpec spec = MakeAnchorTrialSpec(e, TrialPoint{wing, leg, 0});
    const double roll = RollAfterLegSwing(en.make(spec, e), wing, leg);
    const double expect = RollFromAngularMomentum(e, wing, leg);
    std::printf("%s %s: body turns %.5f deg (angular momentum: %.5f deg)\n", en.name, what.c_str(),
                RadToDeg(roll), RadToDeg(expect));
    EXPECT_NEAR(std::abs(roll), expect, 0.01 * expect) << en.name << " " << what;
  }
}

TEST(LegLink, TheAirborneBodyTurnsAsTheLinksMassSays) {
  for (const double link : {0.0, 0.01, 0.05}) {
    ExpectTurnAsAngularMomentumSays("leg link " + std::to_string(link) + " kg",
                                    [&](ExperimentSpec& e) { e.anchor.leg_link_mass = link; });
  }
}

TEST(WingMass, TheAirborneBodyTurnsAsTheWingRodsSay) {
  for (const double mw : {0.0005, 0.008}) {
    ExpectTurnAsAngularMomentumSays("wing rods " + std::to_string(mw) + " kg",
                                    [&](ExperimentSpec& e) { e.anchor.wing_mass = mw; });
  }
}

TEST(MotorRamp, TheWingsStopOverTheRamp) {
  // Each motor rate change is a centred box of the ramp's width: at the profile's instant wing
  // stop the wings turn at half the opening speed, the ramp's half-width before it at the full
  // speed and after it not at all.
  for (const auto& [name, run] : {std::pair{"bullet", &bullet_anchor::RunBulletTrial},
                                  std::pair{"mujoco", &mujoco_anchor::RunMujocoTrial}}) {
    for (const double ramp : {0.002, 0.02}) {
      ExperimentSpec e = LoadPaperConfig();
      e.anchor.motor_ramp = ramp;
      const TrialPoint p{DegToRad(76), DegToRad(40), 0.5};
      std::vector<TrajectorySample> traj;
      run(e, p, &traj, 1e-4);
      const double t_stop = ActuationProfile(e.actuation, p, false, false).t_wing_stop();
      const auto rate = [&](double t) {  // central difference over the nearest samples
        std::size_t k = 1;
        while (k + 1 < traj.size() && traj[k].t < t) ++k;
        return (traj[k + 1].theta_W - traj[k - 1].theta_W) / (traj[k + 1].t - traj[k - 1].t);
      };
      const double w = e.actuation.wing_opening_speed;
      std::printf("%s ramp %g s: wing rate %.4f / %.4f / %.4f of the opening speed\n", name, ramp,
                  rate(t_stop - 0.5 * ramp - 2e-4) / w, rate(t_stop) / w,
                  rate(t_stop + 0.5 * ramp + 2e-4) / w);
      EXPECT_NEAR(rate(t_stop - 0.5 * ramp - 2e-4) / w, 1.0, 0.02) << name << " " << ramp;
      EXPECT_NEAR(rate(t_stop) / w, 0.5, 0.05) << name << " " << ramp;
      EXPECT_NEAR(rate(t_stop + 0.5 * ramp + 2e-4) / w, 0.0, 0.02) << name << " " << ramp;
    }
  }
}

TEST(BodyShape, TheAirborneBodyTurnsAsItsInertiaSays) {
  for (const auto& [name, shape] : {std::pair{"point", AnchorBodyShape::kPoint},
                                    std::pair{"ellipse", AnchorBodyShape::kEllipse},
                                    std::pair{"shell", AnchorBodyShape::kShell}}) {
    ExpectTurnAsAngularMomentumSays(std::string("body ") + name,
                                    [&](ExperimentSpec& e) { e.anchor.body_shape = shape; });
  }
}

TEST(BodyShape, InertiaOfEachDistribution) {
  ExperimentSpec e = LoadPaperConfig();
  const double M = e.robot.body_mass, a = 0.06, b = 0.02;
  EXPECT_DOUBLE_EQ(AnchorBodyInertia(e.robot, e.anchor), 0.4 * M * 0.003 * 0.003);
  e.robot.body_roll_inertia = 1e-4;  // the template's I_B, read by the anchors too
  EXPECT_DOUBLE_EQ(AnchorBodyInertia(e.robot, e.anchor), 0.4 * M * 0.003 * 0.003 + 1e-4);
  e.robot.body_roll_inertia = 0;
  e.anchor.body_shape = AnchorBodyShape::kEllipse;
  EXPECT_DOUBLE_EQ(AnchorBodyInertia(e.robot, e.anchor), M * (a * a + b * b) / 4);
  e.anchor.body_shape = AnchorBodyShape::kShell;
  // A ring's mean r^2 along its length: a^2 for a circle; 0.454458851 a^2 at b = a / 3 (an
  // independent 200,000-point sum).
  EXPECT_NEAR(AnchorBodyInertia(e.robot, e.anchor), M * 0.45445885138768 * a * a, 1e-12);
  e.anchor.body_half_height = a;
  EXPECT_NEAR(AnchorBodyInertia(e.robot, e.anchor), M * a * a, 1e-15);
}

}  // namespace
}  // namespace selfright::anchor
