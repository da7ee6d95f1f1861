// Contact problems at one instant: Coulomb sliding, symmetric opening, and the impulse resets
// (angular momentum about the contact, no energy gain, legal post-states).
#include "dynamics/contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/frames.h"
#include "tolerances.h"

namespace selfright::tmpl {
namespace {

using model::DegToRad;

/// State with both tips on level ground at wing angle tw, body level, moving as the wing
/// opening at rate ww demands (eq. 3), leg at angle tl and rate wl.
Kinematics OpeningState(const model::RobotParams& rp, double tw, double ww, double tl, double wl,
                        double vx = 0) {
  const Vec3 q(0, rp.wing_length * std::sin(tw), 0);
  const Vec3 qd(vx, ww * rp.wing_length * std::cos(tw), 0);
  return CalcKinematics(rp, q, qd, Drive{tw, ww, tl, wl});
}

TEST(ContactModes, SymmetricOpeningHasEqualNormalsAndCoulombFriction) {
  const model::RobotParams rp;
  const double tw = DegToRad(40), ww = DegToRad(300);
  const Kinematics k = OpeningState(rp, tw, ww, 0, 0);
  // Tips move inward: left slides +x, right slides -x.
  EXPECT_GT(k.tip[0].v.x(), 0);
  EXPECT_LT(k.tip[1].v.x(), 0);
  const ContactSolution s =
      SolveContactModes(rp, k, Drive{tw, ww, 0, 0}, {TipMode::kSlidePos, TipMode::kSlideNeg});
  ASSERT_TRUE(s.solved);
  EXPECT_NEAR(s.force[0].y(), s.force[1].y(), test::kAlgebraRel * s.force[0].y());
  EXPECT_NEAR(s.qdd.x(), 0, 1e-12);  // no lateral motion
  EXPECT_NEAR(s.qdd.z(), 0, 1e-12);  // no roll
  // Sliding friction: |f| / F = mu, opposite to each tip's slip.
  EXPECT_NEAR(std::abs(s.force[0].x()) / s.force[0].y(), rp.friction, test::kAlgebraRel);
  EXPECT_LT(s.force[0].x(), 0);
  EXPECT_GT(s.force[1].x(), 0);
  // z_B = R sin theta_W holds at acceleration level (eq. 4).
  EXPECT_NEAR(s.qdd.y(), -rp.wing_length * ww * ww * std::sin(tw), 1e-12);
}

TEST(ContactModes, MovingTouchingTipSlidesAlongItsMotion) {
  const model::RobotParams rp;
  const double tw = DegToRad(20);  // CoM low enough (h / half-width < 1 / mu) not to tip over
  // Wings held, whole robot sliding to +x at 0.1 m/s on both tips.
  const Kinematics k = CalcKinematics(rp, Vec3(0, rp.wing_length * std::sin(tw), 0),
                                      Vec3(0.1, 0, 0), Drive{tw, 0, 0, 0});
  const ContactTolerances tol = ContactTolerances::For(rp);
  const ModeChoice c = ChooseContactModes(rp, tol, k, Drive{tw, 0, 0, 0}, {0, 0});
  ASSERT_FALSE(c.fallback);
  EXPECT_EQ(c.modes[0], TipMode::kSlidePos);
  EXPECT_EQ(c.modes[1], TipMode::kSlidePos);
  EXPECT_LT(c.solution.force[0].x(), 0);  // friction opposes the motion on both tips
  EXPECT_LT(c.solution.force[1].x(), 0);
  EXPECT_NEAR(c.solution.qdd.x(), -rp.friction * rp.gravity, 1e-9);  // f = mu N decelerates
  EXPECT_GT(c.solution.force[1].y(), c.solution.force[0].y());       // load moves to the front tip
}

TEST(ContactModes, HighCoMSlidingIsAPainleveCase) {
  // At 60 deg the CoM is high (h / half-width ~ 2 > 1 / mu): sliding on both tips needs the back
  // tip to pull, sliding on the front tip alone too, and lifting both is not allowed either. No
  // mode is consistent; the simulator resolves it by an impulsive jam (docs/template.md).
  const model::RobotParams rp;
  const double tw = DegToRad(60);
  const Kinematics k = CalcKinematics(rp, Vec3(0, rp.wing_length * std::sin(tw), 0),
                                      Vec3(0.1, 0, 0), Drive{tw, 0, 0, 0});
  const ModeChoice c =
      ChooseContactModes(rp, ContactTolerances::For(rp), k, Drive{tw, 0, 0, 0}, {0, 0});
  EXPECT_TRUE(c.fallback);
  EXPECT_EQ(c.consistent_count, 0);
}

TEST(ContactModes, BothTipsNeverStickWhileTheWingsMove) {
  const model::RobotParams rp;
  const double tw = DegToRad(50), ww = DegToRad(300);
  const Kinematics k = OpeningState(rp, tw, ww, DegToRad(20), 5.0);
  const ContactSolution both = SolveContactModes(rp, k, Drive{tw, ww, DegToRad(20), 5.0},
                                                 {TipMode::kStick, TipMode::kStick});
  EXPECT_FALSE(both.solved);  // tip separation changes: the two stick constraints contradict
  const ModeChoice c = ChooseContactModes(rp, ContactTolerances::For(rp), k,
                                          Drive{tw, ww, DegToRad(20), 5.0}, {0, 0});
  EXPECT_FALSE(c.modes[0] == TipMode::kStick && c.modes[1] == TipMode::kStick);
}

/// Body pivoting about the right tip (leg held): a velocity field rigidly rotating about it.
Kinematics PivotState(const model::RobotParams& rp, double tw, double phi, double phid, double tl,
                      double wl) {
  // Right tip at the origin: p_B = -R (cos b, -sin b), b = phi + tw.
  const double b = phi + tw, R = rp.wing_length;
  const Vec2 pB(-R * std::cos(b), R * std::sin(b));
  // Rigid rotation about the tip: v = phid * (z, -x) of the offset (clockwise positive).
  const Vec2 vB(phid * pB.y(), -phid * pB.x());
  return CalcKinematics(rp, Vec3(pB.x(), pB.y(), phi), Vec3(vB.x(), vB.y(), phid),
                        Drive{tw, 0, tl, wl});
}

TEST(ImpulseReset, CollisionConservesAngularMomentumAboutTheNewTipAndLosesEnergy) {
  const model::RobotParams rp;
  const double tw = DegToRad(70);
  // Roll slightly counterclockwise onto the left tip, which is about to strike.
  const double phi = -1e-9, phid = -2.0;
  const Kinematics k = PivotState(rp, tw, phi, phid, DegToRad(30), 0.0);
  ASSERT_LT(k.tip[0].v.y(), 0);
  const Drive d{tw, 0, DegToRad(30), 0};
  const ImpulseResult r = SolveImpulse(rp, ContactTolerances::For(rp), k, d, d,
                                       ImpulseKind::kCollision, 0, model::AirborneLegRule::kPaper);
  const Kinematics kp = CalcKinematics(rp, k.q, r.qd_plus, d);
  EXPECT_EQ(r.modes[0], TipMode::kStick);
  EXPECT_EQ(r.modes[1], TipMode::kOff);
  const double L0 = CalcAngularMomentumAbout(rp, k, k.tip[0].p),
               L1 = CalcAngularMomentumAbout(rp, kp, k.tip[0].p);
  EXPECT_NEAR(L1, L0, test::kAlgebraRel * std::abs(L0));  // Eq. 21
  EXPECT_LT(r.dE, 0);
  EXPECT_NEAR(kp.tip[0].v.norm(), 0, 1e-12);  // the struck tip is fixed
  EXPECT_GE(kp.tip[1].v.y(), 0);              // the old pivot lifts
  EXPECT_NEAR(r.dE, r.contact_work + r.motor_work_leg + r.motor_work_wing, 1e-15);
}

TEST(ImpulseReset, LegStartAndStopConserveAngularMomentumAboutThePivot) {
  const model::RobotParams rp;
  const double tw = DegToRad(76), a = DegToRad(40), wl = 2 * a / 0.15;
  const ContactTolerances tol = ContactTolerances::For(rp);
  int fixed = 0;
  // Both stroke directions: where the pivot can stay fixed (the ground need not pull), Eq. 21
  // holds; where it would have to pull, the tip lifts instead.
  for (double sign : {1.0, -1.0}) {
    const double tl = -sign * a;
    const Kinematics k = PivotState(rp, tw, 0.05, 0.3, tl, 0.0);
    const Drive before{tw, 0, tl, 0}, after{tw, 0, tl, sign * wl};
    const ImpulseResult start = SolveImpulse(rp, tol, k, before, after, ImpulseKind::kActuation, -1,
                                             model::AirborneLegRule::kPaper);
    const Kinematics ks = CalcKinematics(rp, k.q, start.qd_plus, after);
    const double L0 = CalcAngularMomentumAbout(rp, k, k.tip[1].p);
    EXPECT_NEAR(CalcAngularMomentumAbout(rp, ks, k.tip[1].p), L0,
                1e-12 * std::max(1.0, std::abs(L0)));
    if (start.modes[1] == TipMode::kStick) {
      ++fixed;
      EXPECT_GT(start.impulse[1].y(), 0);
      EXPECT_NEAR(ks.tip[1].v.norm(), 0, 1e-12);
      EXPECT_GT(start.motor_work_leg,
                0);  // a start against a fixed pivot injects energy (Sec. V.B)
      const ImpulseResult stop = SolveImpulse(rp, tol, ks, after, before, ImpulseKind::kActuation,
                                              -1, model::AirborneLegRule::kPaper);
      const Kinematics kt = CalcKinematics(rp, k.q, stop.qd_plus, before);
      EXPECT_NEAR(CalcAngularMomentumAbout(rp, kt, k.tip[1].p), L0,
                  1e-12 * std::max(1.0, std::abs(L0)));
    } else {
      EXPECT_EQ(start.modes[1], TipMode::kOff);
      EXPECT_GE(ks.tip[1].v.y(), 0);
      // Free of the ground, momentum is conserved and two point masses with no roll inertia
      // just counter-rotate: the motor does no work.
      EXPECT_NEAR(start.motor_work_leg, 0, 1e-15);
    }
  }
  EXPECT_GE(fixed, 1);
}

TEST(ImpulseReset, PaperPivotRuleIsThePapersAtALegStopWithTheWingsHeld) {
  // Pivoting on one tip with the wings held, paper_pivot's leg stop is Eq. 21, the paper's.
  const model::RobotParams rp;
  const ContactTolerances tol = ContactTolerances::For(rp);
  const double tw = DegToRad(76), a = DegToRad(30), wl = 2 * a / 0.15;
  const Kinematics kp = PivotState(rp, tw, 0.05, 0.3, a, wl);
  const Drive before{tw, 0, a, wl}, after{tw, 0, a, 0};
  const auto solve = [&](model::PivotImpulseRule rule) {
    return SolveImpulse(rp, tol, kp, before, after, ImpulseKind::kActuation, -1,
                        model::AirborneLegRule::kPaper, rule);
  };
  const ImpulseResult paper = solve(model::PivotImpulseRule::kPaper);
  const ImpulseResult pivot = solve(model::PivotImpulseRule::kPaperPivot);
  EXPECT_EQ(paper.modes, pivot.modes);
  EXPECT_EQ(paper.qd_plus, pivot.qd_plus);
}

TEST(ImpulseReset, AirborneLegStartFollowsTheChosenRule) {
  const model::RobotParams rp;
  const double tw = DegToRad(70);
  const Kinematics k = CalcKinematics(rp, Vec3(0, 0.2, 0), Vec3(0.01, 0.5, 0), Drive{tw, 0, 0, 0});
  const Drive before{tw, 0, 0, 0}, after{tw, 0, 0, 8.0};
  const ContactTolerances tol = ContactTolerances::For(rp);
  const ImpulseResult paper = SolveImpulse(rp, tol, k, before, after, ImpulseKind::kActuation, -1,
                                           model::AirborneLegRule::kPaper);
  const Kinematics kp = CalcKinematics(rp, k.q, paper.qd_plus, after);
  EXPECT_NEAR(kp.v_C.x(), k.v_C.x(), 1e-14);  // CoM velocity kept (eq. 18)
  EXPECT_NEAR(kp.v_C.y(), k.v_C.y(), 1e-14);
  EXPECT_DOUBLE_EQ(paper.qd_plus.z(), 0.0);  // body frame does not rotate (eq. 17)
  const ImpulseResult am = SolveImpulse(rp, tol, k, before, after, ImpulseKind::kActuation, -1,
                                        model::AirborneLegRule::kAngularMomentum);
  const Kinematics ka = CalcKinematics(rp, k.q, am.qd_plus, after);
  EXPECT_NEAR(CalcAngularMomentumAbout(rp, ka, k.p_C), CalcAngularMomentumAbout(rp, k, k.p_C),
              1e-14);
  EXPECT_LT(am.qd_plus.z(), 0);  // the body counter-rotates
}

}  // namespace
}  // namespace selfright::tmpl
