// Whole trials of the template: each mode against a closed form, event times, the ledger, mirror
// symmetry, the single-stroke counterfactual against Eq. 22, and paper_euler against accurate.
#include "dynamics/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics/contact.h"
#include "dynamics/kinematics.h"
#include "dynamics/rkf78.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"
#include "model/grid.h"
#include "tolerances.h"

namespace selfright::tmpl {
namespace {

/// The template's trial of an experiment at a point (what the application's registry builds).
TrialSpec SpecOf(const experiment::ExperimentSpec& e, const model::TrialPoint& p) {
  return TrialSpec{e.robot, e.actuation, p, e.template_settings, e.control};
}

using model::DegToRad;

TrialSpec Spec(double wing_deg, double leg_deg, double phase) {
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  model::TrialPoint p{DegToRad(wing_deg), DegToRad(leg_deg), phase};
  return SpecOf(e, p);
}

double CoMz(const model::RobotParams& rp, const model::TrajectorySample& s) {
  const double M = rp.body_mass, m = rp.leg_mass;
  const double zL = s.z_B + rp.leg_length * std::cos(s.roll + s.theta_L);
  return (M * s.z_B + m * zL) / (M + m);
}

TEST(TemplateTrial, PaperPivotRuleLetsTheTipsSlideAtALegStopWhileTheWingsOpen) {
  // (70, 30, 0.5): the leg stops at t = 0.475 s while the wings open on two sliding tips. The
  // paper's Eq. 21 fixes a tip there whatever friction it takes; paper_pivot (Approximation 3)
  // lets Coulomb friction bound it, as the coulomb rule does, and the tips keep sliding.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialPoint p{DegToRad(70), DegToRad(30), 0.5};
  const auto leg_stop = [&](model::PivotImpulseRule rule) {
    e.template_settings.pivot_impulse_rule = rule;
    const model::TrialResult r = RunTemplateTrial(SpecOf(e, p));
    for (const model::EventRecord& ev : r.events) {
      if (ev.kind == model::EventKind::kLegStop && std::abs(ev.t - 0.475) < 1e-9) return ev;
    }
    ADD_FAILURE() << "no leg stop at 0.475 s";
    return model::EventRecord{};
  };
  const model::EventRecord paper = leg_stop(model::PivotImpulseRule::kPaper);
  const model::EventRecord pivot = leg_stop(model::PivotImpulseRule::kPaperPivot);
  const model::EventRecord coulomb = leg_stop(model::PivotImpulseRule::kCoulomb);
  std::printf("leg stop at 0.475 s: paper %s -> %s, %.3f mJ; paper_pivot %s -> %s, %.3f mJ\n",
              paper.modes_before.c_str(), paper.modes_after.c_str(), paper.motor_work * 1e3,
              pivot.modes_before.c_str(), pivot.modes_after.c_str(), pivot.motor_work * 1e3);
  EXPECT_EQ(paper.modes_before, "slide+/slide-");
  EXPECT_NE(paper.modes_after.find("stick"), std::string::npos);
  EXPECT_EQ(pivot.modes_after, "slide+/slide-");
  EXPECT_EQ(pivot.modes_after, coulomb.modes_after);
  EXPECT_DOUBLE_EQ(pivot.motor_work, coulomb.motor_work);
  EXPECT_LT(pivot.motor_work, paper.motor_work - 5e-3);  // 5.3 against 15.8 mJ
}

TEST(TemplateTrial, EveryImpulseKeepsBothSidesInTheTrajectory) {
  // (76, 50, 0.25) single stroke: the leg starts at 0.325 s while the wings open, and the paper
  // rule's impulse there adds 40 mJ. The raw trajectory has the state before and after each
  // event at its instant, and the energy between the two is the events' own dE there.
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  experiment::ExperimentSpec one = e;
  one.control.single_stroke = true;
  const model::TrialPoint p{DegToRad(76), DegToRad(50), 0.25};
  std::vector<model::TrajectorySample> traj;
  const model::TrialResult r = RunTemplateTrial(SpecOf(one, p), &traj);
  const auto energy = [](const model::TrajectorySample& s) { return s.kinetic + s.potential; };
  std::size_t checked = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const double t = r.events[i].t;
    if (i > 0 && r.events[i - 1].t == t) continue;  // an instant's events together
    double dE = 0;
    for (std::size_t k = i; k < r.events.size() && r.events[k].t == t; ++k) dE += r.events[k].dE;
    std::vector<const model::TrajectorySample*> at;
    for (const auto& s : traj) {
      if (s.t == t) at.push_back(&s);
    }
    if (t >= r.t_end) continue;  // the trial's last instant records no state after it
    ASSERT_GE(at.size(), 2u) << "event at t = " << t;
    EXPECT_NEAR(energy(*at.back()) - energy(*at.front()), dE, 1e-9) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 5u);
  // The leg start at 0.325 s: both rows, 40.46 mJ apart.
  std::vector<const model::TrajectorySample*> start;
  for (const auto& s : traj) {
    if (std::abs(s.t - 0.325) < 1e-12) start.push_back(&s);
  }
  ASSERT_EQ(start.size(), 2u);
  EXPECT_NEAR(energy(*start[1]) - energy(*start[0]), 0.04046, 5e-5);
}

TEST(TemplateTrial, FreeFlightIsAParabolaAndTheLegDoesNoWork) {
  const TrialSpec spec = Spec(76, 40, 0.5);
  std::vector<model::TrajectorySample> traj;
  const model::TrialResult r = RunTemplateTrial(spec, &traj);
  ASSERT_GT(r.events.size(), 5u);
  // Samples in flight (both tips off) after wing stop, 1 ms apart, leg rotating or not.
  int checked = 0;
  for (std::size_t i = 2; i < traj.size(); ++i) {
    const auto &a = traj[i - 2], &b = traj[i - 1], &c = traj[i];
    if (a.mode != "off/off" || b.mode != "off/off" || c.mode != "off/off") continue;
    const double h1 = b.t - a.t, h2 = c.t - b.t;
    if (std::abs(h1 - h2) > 1e-12 || h1 < 1e-4) continue;
    const double acc =
        (CoMz(spec.robot, c) - 2 * CoMz(spec.robot, b) + CoMz(spec.robot, a)) / (h1 * h1);
    EXPECT_NEAR(acc, -spec.robot.gravity,
                1e-5);  // second difference of a parabola, round-off / h^2
    EXPECT_NEAR(c.kinetic + c.potential, a.kinetic + a.potential, 1e-12);  // no work in the air
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(TemplateTrial, PhaseZeroIsTheLimitFromAbove) {
  // At phase 0 the wing start and the leg start fall on one instant. They are applied
  // as the limit of the wing coming just after the leg, so phase 0 gives what phase 1e-9 gives
  // (outcome, margin within 1e-9 J) and mirrors phase 0.5 (the leg at 0 moving toward +A_L as
  // the wings start, against toward -A_L): the other side, the same margin. On the Fig. 7 grid,
  // whole attempt and single stroke.
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  int cells = 0;
  for (const bool single : {false, true}) {
    for (double w : e.grid.wing_amplitude) {
      for (double l : e.grid.leg_amplitude) {
        experiment::ExperimentSpec x = e;
        x.control.single_stroke = single;
        const auto run = [&](double phase) {
          return RunTemplateTrial(SpecOf(x, model::TrialPoint{w, l, phase}));
        };
        const model::TrialResult r0 = run(0.0), r1 = run(1e-9), rh = run(0.5);
        const std::string at = std::to_string(model::RadToDeg(w)) + ", " +
                               std::to_string(model::RadToDeg(l)) + (single ? ", single" : "");
        EXPECT_EQ(r0.outcome, r1.outcome) << at;
        EXPECT_EQ(r0.side, r1.side) << at;
        EXPECT_NEAR(r0.budget.margin, r1.budget.margin, 1e-9) << at;
        EXPECT_EQ(r0.outcome, rh.outcome) << at;
        EXPECT_EQ(r0.side.empty(), rh.side.empty()) << at;
        if (!r0.side.empty()) {
          EXPECT_NE(r0.side, rh.side) << at;
        }
        EXPECT_NEAR(r0.budget.margin, rh.budget.margin, 1e-9) << at;
        ++cells;
      }
    }
  }
  EXPECT_EQ(cells, 80);
}

TEST(TemplateTrial, APhaseZeroCellWithCoincidentStartsGivesTheLimit) {
  // `trial --phase 0 --wing-amplitude-deg 74 --leg-amplitude-deg 40 --single-stroke` failed with
  // -5.36 mJ while phase 1e-9 and 0.5 succeeded with +20.14 mJ: the same now.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.control.single_stroke = true;
  const auto run = [&](double phase) {
    return RunTemplateTrial(SpecOf(e, model::TrialPoint{DegToRad(74), DegToRad(40), phase}));
  };
  const model::TrialResult r0 = run(0.0), r1 = run(1e-9);
  EXPECT_EQ(r0.outcome, r1.outcome);
  EXPECT_NEAR(r0.budget.margin, r1.budget.margin, 1e-9);
}

TEST(TemplateTrial, SymmetricOpeningHasNoLateralMotion) {
  // Leg amplitude 0: the leg never moves; during opening z_B = R sin theta_W and x_B = 0.
  const TrialSpec spec = Spec(70, 0, 0.3);
  std::vector<model::TrajectorySample> traj;
  const model::TrialResult r = RunTemplateTrial(spec, &traj);
  int checked = 0;
  for (const auto& s : traj) {
    if (s.mode.find("slide") == std::string::npos) continue;
    EXPECT_NEAR(s.x_B, 0.0, 1e-12);
    EXPECT_NEAR(s.roll, 0.0, 1e-12);
    EXPECT_NEAR(s.z_B, spec.robot.wing_length * std::sin(s.theta_W), 1e-10);
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_TRUE(r.side.empty());  // a symmetric robot does not roll over
}

TEST(TemplateTrial, BothTipsNeverStickWhileTheWingsOpen) {
  for (double leg : {20.0, 40.0, 60.0}) {
    std::vector<model::TrajectorySample> traj;
    const TrialSpec spec = Spec(74, leg, 0.25);
    RunTemplateTrial(spec, &traj);
    const model::ActuationProfile prof(spec.actuation, spec.point, false, false);
    for (const auto& s : traj) {
      if (s.t > prof.t_wing_start() && s.t < prof.t_wing_stop()) {
        EXPECT_NE(s.mode, "stick/stick") << s.t;
      }
    }
  }
}

TEST(TemplateTrial, LandingTimeOfTheWingStopHopMatchesTheClosedForm) {
  // Leg still: the body leaves with v_z = omega_W R cos(A_W) (Sec. IV.B.i) and both tips land
  // when z_B returns to R sin(A_W): t = t_stop + 2 v_z / g.
  const TrialSpec spec = Spec(76, 0, 0.5);
  const model::TrialResult r = RunTemplateTrial(spec);
  const model::ActuationProfile prof(spec.actuation, spec.point, false, false);
  const double vz = spec.actuation.wing_opening_speed * spec.robot.wing_length *
                    std::cos(spec.point.wing_amplitude);
  const double t_land = prof.t_wing_stop() + 2 * vz / spec.robot.gravity;
  double t_first = -1;
  for (const auto& e : r.events) {
    if (e.kind == model::EventKind::kCollision) {
      t_first = e.t;
      break;
    }
  }
  EXPECT_NEAR(t_first, t_land, test::kEventTimeS);
}

TEST(TemplateTrial, PivotWithLegHeldIsARigidPendulumOfTheRightPeriod) {
  // Turn gravity upward so that the robot standing on its right tip hangs below it: a compound
  // pendulum of two point masses about the tip. Small-angle period 2 pi sqrt(I_A / (W d)).
  model::RobotParams rp;
  rp.gravity = -9.81;
  const double tw = DegToRad(70), tl = DegToRad(25);
  const Drive d{tw, 0, tl, 0};
  auto pose = [&](double phi) {
    const double b = phi + tw, R = rp.wing_length;
    return Vec3(-R * std::cos(b), R * std::sin(b), phi);  // right tip at the origin
  };
  // Equilibrium: CoM straight below the tip (g points up, so "below" is +z). Find phi0.
  auto com_x = [&](double phi) { return CalcKinematics(rp, pose(phi), Vec3::Zero(), d).p_C.x(); };
  double lo = -1.5, hi = 1.5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((com_x(lo) < 0) == (com_x(mid) < 0) ? lo : hi) = mid;
  }
  const double phi0 = 0.5 * (lo + hi), amp = 1e-3;
  const Kinematics k0 = CalcKinematics(rp, pose(phi0), Vec3::Zero(), d);
  const double I_A = rp.body_mass * k0.p_B.squaredNorm() + rp.leg_mass * k0.p_L.squaredNorm();
  const double T =
      2 * model::kPi * std::sqrt(I_A / ((rp.body_mass + rp.leg_mass) * 9.81 * k0.p_C.norm()));
  // Integrate the stick mode on the right tip and time the zero crossings of phi - phi0.
  auto rhs = [&](double, const StateVec& y) {
    const Kinematics k = CalcKinematics(rp, y.segment<3>(0), y.segment<3>(3), d);
    const ContactSolution s = SolveContactModes(rp, k, d, {TipMode::kOff, TipMode::kStick});
    StateVec dy = StateVec::Zero();
    dy.segment<3>(0) = y.segment<3>(3);
    dy.segment<3>(3) = s.qdd;
    return dy;
  };
  StateVec y = StateVec::Zero();
  y.segment<3>(0) = pose(phi0 + amp);
  double t = 0, last_cross = -1, first_cross = -1;
  int crossings = 0;
  const double h = T / 2000;
  double e0 = 0;
  Rkf78 stepper;
  for (int i = 0; i < 8000; ++i) {
    StateVec y1, err;
    stepper.Step(rhs, t, y, rhs(t, y), h, &y1, &err);
    if ((y(2) - phi0) * (y1(2) - phi0) < 0) {
      const double tc = t + h * (y(2) - phi0) / (y(2) - y1(2));
      if (first_cross < 0) first_cross = tc;
      last_cross = tc;
      ++crossings;
    }
    t += h;
    y = y1;
    const Kinematics k = CalcKinematics(rp, y.segment<3>(0), y.segment<3>(3), d);
    const double e = CalcKineticEnergy(rp, k) + CalcPotentialEnergy(rp, k);
    if (i == 0) e0 = e;
    EXPECT_NEAR(e, e0, 1e-13);                   // the pivot does no work, the held leg none either
    EXPECT_NEAR((k.tip[1].p).norm(), 0, 1e-12);  // the tip stays fixed
  }
  ASSERT_GE(crossings, 6);
  const double period = 2 * (last_cross - first_cross) / (crossings - 1);
  EXPECT_NEAR(period, T, test::kSmallAnglePeriodRel * T);
}

TEST(TemplateTrial, LedgerClosesOnEveryCellOfThePaperGrid) {
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  for (std::size_t c = 0; c < model::CellCount(e.grid); ++c) {
    const model::TrialResult r = RunTemplateTrial(SpecOf(e, model::CellPoint(e.grid, c)));
    EXPECT_LT(std::abs(r.ledger.residual), test::kLedgerJ) << "cell " << c;
    EXPECT_TRUE(r.outcome == model::Outcome::kSuccess || r.outcome == model::Outcome::kFailure ||
                r.outcome == model::Outcome::kSuccessWhileClosing)
        << "cell " << c << ": " << r.reason;
    for (const auto& ev : r.events) {
      if (ev.kind == model::EventKind::kCollision) {
        EXPECT_LE(ev.contact_work, 1e-15) << "cell " << c;  // the ground only takes energy
      }
    }
  }
}

TEST(TemplateTrial, CollisionsWithMotorsHeldNeverGainEnergy) {
  // Leg amplitude 0: no motor moves after wing stop, so each collision's energy change is the
  // ground's work alone and must be <= 0.
  for (double wing : {66.0, 72.0, 80.0}) {
    const model::TrialResult r = RunTemplateTrial(Spec(wing, 0, 0.5));
    int n = 0;
    for (const auto& ev : r.events) {
      if (ev.kind != model::EventKind::kCollision) continue;
      EXPECT_LE(ev.dE, 1e-15);
      ++n;
    }
    EXPECT_GT(n, 0);
  }
}

TEST(TemplateTrial, MirroredLegProfileGivesTheMirroredSide) {
  for (double leg : {30.0, 50.0}) {
    for (double phase : {0.25, 0.5}) {
      TrialSpec a = Spec(76, leg, phase), b = a;
      b.actuation.leg_first_direction = -1;
      const model::TrialResult ra = RunTemplateTrial(a), rb = RunTemplateTrial(b);
      EXPECT_EQ(model::OutcomeName(ra.outcome), std::string(model::OutcomeName(rb.outcome)));
      if (!ra.side.empty()) {
        EXPECT_NE(ra.side, rb.side);
      }
      EXPECT_NEAR(ra.t_success, rb.t_success, 1e-9);
      EXPECT_NEAR(ra.budget.E_cum, rb.budget.E_cum, 1e-9);
    }
  }
}

TEST(TemplateTrial, SingleStrokePredictionMatchesSimulationOnThePaperGrid) {
  // Eq. 22 claims to predict exactly the single-stroke experiment; report the cells where not.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.control.single_stroke = true;
  const std::size_t n = model::CellCount(e.grid);
  std::size_t agree = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const model::TrialPoint p = model::CellPoint(e.grid, c);
    const model::TrialResult r = RunTemplateTrial(SpecOf(e, p));
    const bool sim = r.outcome == model::Outcome::kSuccess;
    if (sim == r.predicted_success) {
      ++agree;
    } else {
      std::printf("disagreement: wing %g leg %g phase %g sim %s margin %.6f J\n",
                  model::RadToDeg(p.wing_amplitude), model::RadToDeg(p.leg_amplitude), p.phase,
                  model::OutcomeName(r.outcome), r.budget.margin);
    }
  }
  // Measured: 80 of 80 (selfright run configs with single_stroke = true; docs/template.md).
  EXPECT_GE(agree, n - 2);
}

TEST(TemplateTrial, PaperEulerIsComparedNotAssumedEqual) {
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  int same = 0, cells = 0;
  for (double leg : {30.0, 50.0}) {
    for (double wing : {70.0, 76.0}) {
      TrialSpec acc = Spec(wing, leg, 0.5), eul = acc;
      eul.settings.integrator = model::Integrator::kPaperEuler;
      const model::TrialResult ra = RunTemplateTrial(acc), re = RunTemplateTrial(eul);
      std::printf(
          "wing %g leg %g: accurate %s E_cum %.6f J residual %.2e J | paper_euler %s E_cum %.6f J "
          "residual %.2e J\n",
          wing, leg, model::OutcomeName(ra.outcome), ra.budget.E_cum, ra.ledger.residual,
          model::OutcomeName(re.outcome), re.budget.E_cum, re.ledger.residual);
      // Euler's energy error is first order in dt; the accurate mode's is at round-off.
      EXPECT_GT(std::abs(re.ledger.residual), 1e3 * std::abs(ra.ledger.residual));
      EXPECT_LT(std::abs(re.budget.E_cum - ra.budget.E_cum), 0.05);  // same physics, same magnitude
      same += ra.outcome == re.outcome;
      ++cells;
    }
  }
  EXPECT_GT(cells, 0);
  std::printf("paper_euler outcome equals accurate on %d of %d cells\n", same, cells);
}

TEST(TemplateTrial, ControlStartsTheLegRightAfterTheFirstCollision) {
  TrialSpec spec = Spec(70, 40, 0.5);
  spec.control.strategy = model::ControlStrategy::kLegAfterCollision;
  const model::TrialResult r = RunTemplateTrial(spec);
  double t_stop = -1, t_coll = -1, t_leg = -1;
  for (const auto& e : r.events) {
    if (e.kind == model::EventKind::kWingStop) t_stop = e.t;
    if (t_stop >= 0 && t_coll < 0 && e.kind == model::EventKind::kCollision) t_coll = e.t;
    if (t_coll >= 0 && t_leg < 0 && e.kind == model::EventKind::kLegStart) t_leg = e.t;
  }
  ASSERT_GT(t_coll, 0);
  EXPECT_DOUBLE_EQ(t_leg, t_coll);
  EXPECT_LT(std::abs(r.ledger.residual), test::kLedgerJ);
}

TEST(TemplateTrial, LedgerClosesWithRollInertiaAndTheAngularMomentumRule) {
  // The options the paper does not take: a body roll inertia and momentum-conserving airborne
  // leg events. Every cell of a small grid must still close its ledger and end with an outcome.
  for (double leg : {30.0, 60.0}) {
    for (double phase : {0.1, 0.25, 0.5, 0.8}) {
      TrialSpec s = Spec(72, leg, phase);
      s.robot.body_roll_inertia = 2e-5;  // ~ M (1 cm)^2
      s.settings.airborne_leg_rule = model::AirborneLegRule::kAngularMomentum;
      const model::TrialResult r = RunTemplateTrial(s);
      EXPECT_LT(std::abs(r.ledger.residual), test::kLedgerJ) << leg << " " << phase;
      EXPECT_NE(r.outcome, model::Outcome::kNumericalFault) << r.reason;
      EXPECT_NE(r.outcome, model::Outcome::kEventCap);
    }
  }
}

TEST(TemplateTrial, SameTrialTwiceIsBitIdentical) {
  const TrialSpec spec = Spec(74, 40, 0.25);
  const model::TrialResult a = RunTemplateTrial(spec), b = RunTemplateTrial(spec);
  EXPECT_EQ(a.t_end, b.t_end);
  EXPECT_EQ(a.budget.E_cum, b.budget.E_cum);
  EXPECT_EQ(a.ledger.residual, b.ledger.residual);
  EXPECT_EQ(a.events.size(), b.events.size());
}

TEST(TemplateTrial, EventTimesAgreeWithATightlyConvergedRun) {
  // Event isolation ends on real steps (docs/template.md): every event of a rocking trial lands
  // within the event-time contract of the same event in a run at 100x tighter tolerances, and
  // E_cum agrees to far below a millijoule.
  TrialSpec spec = Spec(74, 40, 0.25);
  const model::TrialResult a = RunTemplateTrial(spec);
  spec.settings.relative_tolerance = 1e-13;
  spec.settings.absolute_tolerance = 1e-15;
  const model::TrialResult b = RunTemplateTrial(spec);
  ASSERT_EQ(a.events.size(), b.events.size());
  int collisions = 0;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind) << "event " << i;
    EXPECT_NEAR(a.events[i].t, b.events[i].t, test::kEventTimeS)
        << "event " << i << " " << model::EventKindName(a.events[i].kind);
    collisions += a.events[i].kind == model::EventKind::kCollision;
  }
  EXPECT_GE(collisions, 3);
  EXPECT_NEAR(a.budget.E_cum, b.budget.E_cum, test::kLedgerJ);
}

TEST(TemplateTrial, EveryCollisionIsIsolatedAtTheGround) {
  // The state a collision is applied to comes from real steps refined to the event-time
  // tolerance: the striking tip lies at the guard (just below the ground), on every single-tip
  // collision of the paper grid.
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  int collisions = 0;
  for (std::size_t c = 0; c < model::CellCount(e.grid); ++c) {
    const TrialSpec spec = SpecOf(e, model::CellPoint(e.grid, c));
    std::vector<model::TrajectorySample> traj;
    const model::TrialResult r = RunTemplateTrial(spec, &traj);
    for (const auto& ev : r.events) {
      if (ev.kind != model::EventKind::kCollision || ev.tip == model::Part::kBoth) continue;
      const std::size_t tip = ev.tip == model::Part::kLeft ? 0 : 1;
      for (const auto& s : traj) {
        if (s.t != ev.t) continue;
        const Kinematics k = CalcKinematics(spec.robot, Vec3(s.x_B, s.z_B, s.roll), Vec3::Zero(),
                                            Drive{s.theta_W, 0.0, s.theta_L, 0.0});
        EXPECT_LE(k.tip[tip].p.y(), 0.0) << "cell " << c << " t " << ev.t;
        EXPECT_GT(k.tip[tip].p.y(), -test::kCollisionDepthM) << "cell " << c << " t " << ev.t;
        ++collisions;
        break;
      }
    }
  }
  EXPECT_GT(collisions, 500);
}

TEST(TemplateTrial, SlidingPhaseAfterALegStopDoesNotJumpIntoItsPole) {
  // The leg stop at 1.275 s leaves the right tip sliding for 0.8 ms; a first step carried over
  // from the pivot phase (17 ms) jumped past the slide stop into the sliding mode's Painleve pole
  // and passed Fehlberg's error estimate (blow-up at rtol 1e-10). Sliding phases start from the
  // starting-step estimate instead.
  for (const double rtol : {1e-11, 1e-10, 1e-9}) {
    TrialSpec spec = Spec(80, 30, 0.25);
    spec.settings.relative_tolerance = rtol;
    spec.settings.absolute_tolerance = rtol * 1e-2;
    const model::TrialResult r = RunTemplateTrial(spec);
    EXPECT_NE(r.outcome, model::Outcome::kNumericalFault) << "rtol " << rtol << ": " << r.reason;
    EXPECT_LT(std::abs(r.ledger.residual), test::kLedgerJ) << "rtol " << rtol;
  }
}

}  // namespace
}  // namespace selfright::tmpl
