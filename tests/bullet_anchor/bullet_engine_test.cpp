// What only the Bullet anchor shows: its solvers (the legacy iterative one's rebound, the MLCP's
// planarity and fallbacks, the Coulomb solve against the converged iterative one). What every
// anchor shows is in tests/anchor/anchor_protocol_test.cpp.
#include "bullet_anchor/bullet_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "anchor/anchor_probes.h"
#include "bullet_anchor/scene_parts.h"
#include "dynamics/simulator.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::bullet_anchor {
namespace {

using model::DegToRad;

model::TrialPoint Point(double wing_deg, double leg_deg, double phase) {
  return model::TrialPoint{DegToRad(wing_deg), DegToRad(leg_deg), phase};
}

struct Scene {
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  anchor::AnchorTrialSpec spec = anchor::MakeAnchorTrialSpec(e, Point(70, 0, 0));
  anchor::AnchorEngineFactory make() const { return BulletFactory(spec, e.bullet); }
};

TEST(BulletScene, LegacySequentialImpulseSolverReboundsFromTheDrop) {
  // The legacy solver (sequential impulse cut off at 100 iterations): it does not
  // converge the momentum transfer and the stretched hinges push the body back up. Kept
  // selectable so its numbers reproduce; measured effective restitution 0.13 (every step
  // whole).
  Scene s;
  s.e.bullet.solver = bullet_anchor::BulletSolver::kSequentialImpulse;
  s.e.bullet.solver_iterations = 100;
  s.e.bullet.solver_residual_threshold = 0;
  s.e.bullet.split_impulse = true;
  s.e.bullet.cfm = 0;
  s.e.bullet.impact_substeps = 1;  // and every step whole, as then
  const anchor::SceneProbe p = anchor::ProbeDrop(s.spec, s.make(), DegToRad(70), 0.02, 0.5);
  std::printf("drop, sequential impulse: restitution %.3g\n", p.restitution);
  EXPECT_GT(p.restitution, 0.1);
}

TEST(BulletTrial, MotionStaysInThePlaneUnderTheMlcpSolvers) {
  // btMLCPSolver builds its matrix without the bodies' linear and angular factors, so the
  // planarity comes only from the isotropic inertias and in-plane forces: measured drift 0.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  for (const auto solver :
       {bullet_anchor::BulletSolver::kMlcpCoulomb, bullet_anchor::BulletSolver::kMlcpDantzig}) {
    e.bullet.solver = solver;
    const model::TrialResult r = RunBulletTrial(e, Point(76, 60, 0.25));
    EXPECT_LT(r.anchor.max_out_of_plane, 1e-12) << bullet_anchor::BulletSolverName(solver);
  }
}

TEST(BulletTrial, CoulombSolverMatchesTheConvergedIterativeSolver) {
  // The Coulomb-consistent MLCP (friction bounds at mu |lambda_n| of its own solution) and the
  // sequential-impulse solver iterated to a residual of 1e-9 solve the same discrete problem:
  // the same energy at wing stop, margin and success time. Bullet's own Dantzig bounds (mu times
  // the frictionless normals) dissipate less while the tips slide: 9 mJ more at wing stop.
  // A short attempt (phase 0, 0.1 s hold) at dt 4e-4 keeps the iterative solver to seconds (at
  // the default dt it takes 40 s for this cell; the same agreement: docs/anchor.md).
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.actuation.wing_hold = 0.1;
  e.bullet.time_step = 4e-4;
  e.bullet.solver_residual_threshold = 1e-9;
  const model::TrialResult coulomb = RunBulletTrial(e, Point(76, 40, 0.0));
  e.bullet.solver = bullet_anchor::BulletSolver::kSequentialImpulse;
  const model::TrialResult si = RunBulletTrial(e, Point(76, 40, 0.0));
  e.bullet.solver = bullet_anchor::BulletSolver::kMlcpDantzig;
  const model::TrialResult dantzig = RunBulletTrial(e, Point(76, 40, 0.0));
  std::printf(
      "E0: coulomb %.5f J, sequential impulse %.5f J, dantzig %.5f J; unsettled steps %ld\n",
      coulomb.budget.E0, si.budget.E0, dantzig.budget.E0, coulomb.anchor.solver_unsettled);
  EXPECT_NEAR(coulomb.budget.E0, si.budget.E0, 1e-5);
  EXPECT_NEAR(coulomb.budget.margin, si.budget.margin, 1e-5);
  EXPECT_NEAR(coulomb.t_success, si.t_success, 1e-9);
  EXPECT_GT(dantzig.budget.E0 - si.budget.E0, 5e-3);
  EXPECT_EQ(coulomb.anchor.solver_unsettled, 0);
}

TEST(BulletTrial, CoulombSolverHoldsThePivotWhereTheConvergedIterativeSolverDoes) {
  // At (70, 40, 0.5) the leg stops (t = 0.875 s) while the robot pivots on one tip. The MLCP
  // with friction has two solutions there: the pivot held by friction (its normal force rising),
  // and the pivot lifting off with no friction at all, which is also a fixed point of the
  // Coulomb bounds (b = 0). Started from Bullet's frictionless normals the Coulomb MLCP found the
  // lift-off and the stroke failed (margin -11 mJ); started from the previous step's normals it
  // follows the held pivot, as the sequential-impulse solver iterated to convergence does.
  // dt 2e-4 and residual 1e-9 keep the iterative solver to ~35 s (at the default dt: 71 s, the
  // same agreement, docs/anchor.md). Bounds from measurement: success times 0.4 ms apart (two
  // steps; 1 ms allowed), E_cum 0.05 mJ apart (0.2 allowed).
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.bullet.time_step = 2e-4;
  e.bullet.solver_residual_threshold = 1e-9;
  e.control.single_stroke = true;
  const model::TrialPoint p = Point(70, 40, 0.5);
  ASSERT_TRUE(e.bullet.coulomb_warm_bounds);  // the default
  const model::TrialResult warm = RunBulletTrial(e, p);
  e.bullet.coulomb_warm_bounds = false;
  const model::TrialResult cold = RunBulletTrial(e, p);
  e.bullet.solver = bullet_anchor::BulletSolver::kSequentialImpulse;
  const model::TrialResult si = RunBulletTrial(e, p);
  std::printf(
      "(70, 40, 0.5) single stroke: warm %s t %.4f E_cum %.3f mJ; cold %s E_cum %.3f mJ; "
      "sequential impulse %s t %.4f E_cum %.3f mJ\n",
      model::OutcomeName(warm.outcome), warm.t_success, warm.budget.E_cum * 1e3,
      model::OutcomeName(cold.outcome), cold.budget.E_cum * 1e3, model::OutcomeName(si.outcome),
      si.t_success, si.budget.E_cum * 1e3);
  ASSERT_EQ(si.outcome, model::Outcome::kSuccess);
  EXPECT_EQ(warm.outcome, model::Outcome::kSuccess);
  EXPECT_NEAR(warm.t_success, si.t_success, 1e-3);
  EXPECT_NEAR(warm.budget.E_cum, si.budget.E_cum, 2e-4);
  EXPECT_EQ(cold.outcome, model::Outcome::kFailure);  // the other solution, kept reproducible
}

TEST(BulletTrial, CoulombSolverSettlesStepsWhoseFrictionBoundStalls) {
  // (66, 20, 0.5) fails and runs the whole attempt; while a tip is loaded by its hinge the
  // fixed-point passes stall at a zero friction bound (the bound's consequence grows faster than
  // the bound, g(b) = c + 1.8 b measured) and the stuck solution is outside the cone. The
  // consistent bound between is bracketed (`solver_bracketed`: 12 steps with two friction rows and
  // the landings in substeps, docs/anchor.md); without the bracketing, 299 stalled steps go to the
  // iterative solver at 10000 iterations
  // (`solver_unsettled`, `solver_fallbacks`) and cost 1.6x a legacy trial. The bracketed solution
  // is the one the iterative solver reached: on the default job's 320 Bullet trials no outcome
  // changed and no energy moved by more than 6e-8 J (docs/anchor.md).
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialResult r = RunBulletTrial(e, Point(66, 20, 0.5));
  std::printf("(66, 20, 0.5): bracketed %ld, jammed %ld, unsettled %ld, fallbacks %ld steps\n",
              r.anchor.solver_bracketed, r.anchor.solver_jams, r.anchor.solver_unsettled,
              r.anchor.solver_fallbacks);
  EXPECT_GT(r.anchor.solver_bracketed, 0);  // the stall happens here, so the test tests it
  EXPECT_EQ(r.anchor.solver_unsettled, 0);
  EXPECT_EQ(r.anchor.solver_fallbacks, 0);
  EXPECT_EQ(r.outcome, model::Outcome::kFailure);
}

TEST(BulletTrial, DrivesDoNotYieldAtTheFinestTimeStepVariant) {
  // The template's profiles are prescribed whatever torque they take; so are MuJoCo's equality
  // drives. Bullet's motors are capped per step at torque * dt, so a finite cap that holds at the
  // default step binds at impacts once the step is small: with 50 N m this single stroke at
  // dt 2.5e-5 (the default's dt/4 variant) let the wings yield 0.07 deg, and the whole-attempt map
  // at phase 0.25 moved by 7 of 40 cells between dt 5e-5 and 1.25e-5 (docs/anchor.md). The default
  // drive is unbounded.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  EXPECT_TRUE(std::isinf(e.bullet.motor_torque_cap));
  e.bullet.time_step = e.bullet.time_step / 4;
  const model::TrialPoint p = Point(80, 20, 0.25);
  e.control.single_stroke = true;
  const model::TrialResult ideal = RunBulletTrial(e, p);
  e.bullet.motor_torque_cap = 50;
  const model::TrialResult capped = RunBulletTrial(e, p);
  std::printf("wing tracking at dt %g: unbounded drive %.3g deg, 50 N m cap %.3g deg\n",
              e.bullet.time_step, model::RadToDeg(ideal.anchor.max_tracking_error_wing),
              model::RadToDeg(capped.anchor.max_tracking_error_wing));
  // 1e-9 deg: the direct solve tracks to round-off (~1e-11 deg,
  // AnchorConformance.JointsTrackTheProfiles).
  EXPECT_LT(ideal.anchor.max_tracking_error_wing, DegToRad(1e-9));
  EXPECT_LT(ideal.anchor.max_tracking_error_leg, DegToRad(1e-9));
  EXPECT_GT(capped.anchor.max_tracking_error_wing,
            DegToRad(1e-3));  // the cap binds here, so the test tests it
}

TEST(BulletTrial, RocksTipToTipAfterTheLandingWhereTheTemplateLandsFlat) {
  // Why the phase-0.25 whole attempt's flipping cells flip (docs/anchor.md, "Numerical
  // uncertainty"): at (70, 40, 0.25) the template lands on both tips at once after the wing stop,
  // while Bullet's robot lands on one tip, then rocks from tip to tip until the second leg stroke
  // (0.725 s). Through that rocking the energy is converged (316.39 mJ at dt 1e-4 against 316.41
  // at dt / 4, measured at 0.72 s, with the landings in substeps; 316.29 in whole steps) but the
  // roll left when the stroke starts is a few hundredths of a degree (+0.021 and +0.091 deg), and
  // the later strokes start from it.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialPoint p = Point(70, 40, 0.25);
  const model::ActuationProfile prof(e.actuation, p, false, false);
  const double t_probe = 0.72;  // s, before the second leg stroke starts (0.725 s)
  const model::TrialResult tmpl_result = tmpl::RunTemplateTrial(
      tmpl::TrialSpec{e.robot, e.actuation, p, e.template_settings, e.control});
  int flat_landings = 0;
  for (const auto& ev : tmpl_result.events) {
    if (ev.kind == model::EventKind::kCollision && ev.t > prof.t_wing_stop() && ev.t < t_probe)
      flat_landings += ev.tip == model::Part::kBoth;
  }
  EXPECT_EQ(flat_landings, 1);
  double energy[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    if (k == 1) e.bullet.time_step /= 4;
    std::vector<model::TrajectorySample> traj;
    const model::TrialResult r = RunBulletTrial(e, p, &traj, e.bullet.time_step);
    int onsets = 0;
    for (const auto& ev : r.events) {
      const bool wing_tip = model::IsWingTip(ev.tip);
      if (ev.kind == model::EventKind::kContactOnset && wing_tip && ev.t > prof.t_wing_stop() &&
          ev.t < t_probe)
        ++onsets;
    }
    const auto at = std::min_element(traj.begin(), traj.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.t - t_probe) < std::abs(b.t - t_probe);
    });
    energy[k] = at->kinetic + at->potential;
    std::printf("dt %g: %d tip landings before %.2f s, E %.5f J, roll %.3f deg\n",
                e.bullet.time_step, onsets, t_probe, energy[k], model::RadToDeg(at->roll));
    EXPECT_GE(onsets, 3);                          // measured 7 and 6: rocking, not one landing
    EXPECT_LT(std::abs(at->roll), DegToRad(0.5));  // nearly flat: the rocking has died down
  }
  EXPECT_NEAR(energy[0], energy[1], 0.06e-3);  // measured 0.02 mJ apart (0.12 in whole steps)
}

/// Largest slide (m) of either wing tip while the robot stands on both tips with the wings held at
/// 70 deg and the leg swings 30 deg and back by a smooth (raised-cosine) profile over 0.6 s.
double TipSlideUnderASwingingLeg(const experiment::ExperimentSpec& e, bool* stayed_on_both_tips) {
  const anchor::AnchorTrialSpec spec = anchor::MakeAnchorTrialSpec(e, Point(70, 30, 0));
  const auto engine = BulletFactory(spec, e.bullet)(anchor::AnchorPose{DegToRad(70), 0, 0},
                                                    anchor::PlanarVector{0, -e.robot.gravity});
  const double dt = engine->time_step(), A = DegToRad(30), T = 0.6, kPi = std::acos(-1.0);
  const auto leg = [&](double t) { return 0.5 * A * (1 - std::cos(2 * kPi * std::min(t, T) / T)); };
  const auto leg_rate = [&](double t) {
    return t < T ? 0.5 * A * 2 * kPi / T * std::sin(2 * kPi * t / T) : 0.0;
  };
  std::array<double, 2> x0{};
  for (int k = 0; k < 2; ++k)
    x0[static_cast<std::size_t>(k)] =
        engine->observation().contact_centre[static_cast<std::size_t>(1 + k)].x;
  double slide = 0;
  *stayed_on_both_tips = true;
  for (long n = 0; static_cast<double>(n) * dt < T + 0.1; ++n) {
    anchor::AnchorDrive d;
    d.t = static_cast<double>(n) * dt;
    d.t1 = d.t + dt;
    d.angle = {0.0, DegToRad(70), DegToRad(70), leg(d.t)};
    d.rate = {0.0, 0.0, 0.0, leg_rate(d.t)};
    d.angle_end = {0.0, DegToRad(70), DegToRad(70), leg(d.t1)};
    for (std::size_t j = 1; j < 4; ++j) d.mean_rate[j] = (d.angle_end[j] - d.angle[j]) / dt;
    engine->Drive(d);
    engine->Step();
    const anchor::AnchorObservation& o = engine->observation();
    for (int k = 0; k < 2; ++k) {
      slide = std::max(slide, std::abs(o.contact_centre[static_cast<std::size_t>(1 + k)].x -
                                       x0[static_cast<std::size_t>(k)]));
      *stayed_on_both_tips = *stayed_on_both_tips && o.touching[static_cast<std::size_t>(1 + k)];
    }
  }
  return slide;
}

TEST(BulletScene, TipsHeldByFrictionDoNotSlideUnderASwingingLeg) {
  // The swinging leg pushes the stance sideways with at most ~0.1 N against ~2.6 N of normal
  // force: with friction 1 both tips stick. Bullet aims a contact's one friction row along the
  // tip's slip before the solve and, where the tip does not slip (< 1.5e-8 m/s: every stuck
  // tip), along a fixed tangent that is y, out of the plane, on the ground: the tip then had no
  // in-plane friction on that step and slid (measured before the fix: 9298 of 22118 contact
  // steps of the (70, 40, 0.5) single stroke, 2116 of them sliding faster than 1 um/s). Both
  // scenes ask for the second friction direction, so a stuck tip is held in x on every step.
  for (const auto coordinates :
       {bullet_anchor::BulletCoordinates::kMaximal, bullet_anchor::BulletCoordinates::kReduced}) {
    experiment::ExperimentSpec e = experiment::LoadPaperConfig();
    e.bullet.coordinates = coordinates;
    bool on_both = false;
    const double slide = TipSlideUnderASwingingLeg(e, &on_both);
    std::printf("%s coordinates: tips slide %.3g m under the swinging leg\n",
                bullet_anchor::BulletCoordinatesName(coordinates), slide);
    EXPECT_TRUE(on_both);
    EXPECT_LT(slide, 1e-9) << bullet_anchor::BulletCoordinatesName(coordinates);
  }
}

TEST(BulletTrial, ReducedCoordinatesHoldThePivotAsTheMaximalSceneDoes) {
  // The third candidate: the robot as one btMultiBody. Bullet does not warm-start
  // multibody contacts, so the Coulomb bounds' previous-step normals are read from the contact
  // points; started cold instead, this scene took the lift-off solution at the leg stop of
  // (70, 40, 0.5) and the stroke failed (margin -11.0 mJ). Measured with the warm normals: success
  // at 1.1811 s in both scenes, E_cum 0.013 mJ apart (bounds: 1 ms, 0.2 mJ).
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.control.single_stroke = true;
  const model::TrialPoint p = Point(70, 40, 0.5);
  const model::TrialResult maximal = RunBulletTrial(e, p);
  e.bullet.coordinates = bullet_anchor::BulletCoordinates::kReduced;
  const model::TrialResult reduced = RunBulletTrial(e, p);
  std::printf(
      "(70, 40, 0.5) single stroke: maximal %s t %.4f E_cum %.3f mJ; reduced %s t %.4f E_cum %.3f "
      "mJ\n",
      model::OutcomeName(maximal.outcome), maximal.t_success, maximal.budget.E_cum * 1e3,
      model::OutcomeName(reduced.outcome), reduced.t_success, reduced.budget.E_cum * 1e3);
  ASSERT_EQ(maximal.outcome, model::Outcome::kSuccess);
  EXPECT_EQ(reduced.outcome, model::Outcome::kSuccess);
  EXPECT_NEAR(reduced.t_success, maximal.t_success, 1e-3);
  EXPECT_NEAR(reduced.budget.E_cum, maximal.budget.E_cum, 2e-4);
  EXPECT_EQ(reduced.anchor.solver_unsettled, 0);
}

TEST(BulletScene, StepsAreSubsteppedWhereAContactLandsAndNowhereElse) {
  // The rule of ImpactSubsteps (scene_parts.h), part by part, at dt 1e-4 and g 9.81 (g dt ~ 1e-3
  // m/s).
  const double dt = 1e-4, g = 9.81;
  const auto substeps = [&](ContactApproach p) {
    std::array<ContactApproach, anchor::kAnchorParts> parts{};
    for (auto& q : parts) q = {1.0, 0.0, false};  // every other part a metre up and still
    parts[anchor::kAnchorLeftWing] = p;
    return ImpactSubsteps(parts, dt, g, 8);
  };
  EXPECT_EQ(substeps({0.0, 0.0, true}), 1);      // resting or sliding on the ground
  EXPECT_EQ(substeps({0.0, -0.5e-3, true}), 1);  // touching, approaching slower than g dt
  EXPECT_EQ(substeps({5e-6, -2e-3, true}),
            8);  // touching, still approaching: an impact in progress
  EXPECT_EQ(substeps({25e-6, -0.1, false}),
            8);  // 5 um up after two steps at 0.1 m/s: within the 10 um touch distance
  EXPECT_EQ(substeps({35e-6, -0.1, false}), 1);  // 15 um up after two steps: still outside it
  EXPECT_EQ(substeps({1e-3, -1.0, false}), 1);   // far up: lands in 10 steps, not in this one
  std::array<ContactApproach, anchor::kAnchorParts> landing{};
  for (auto& q : landing) q = {0.0, -1.0, true};
  EXPECT_EQ(ImpactSubsteps(landing, dt, g, 1), 1);  // impact_substeps = 1: every step whole
  // Substep targets: linear between the step's ends, exactly the end at the last substep.
  anchor::AnchorDrive d;
  d.angle = {0.0, 0.1, 0.2, 0.3};
  d.angle_end = {0.0, 0.5, 0.6, 0.7};
  EXPECT_DOUBLE_EQ(SubstepTarget(d, 2, 8)[anchor::kAnchorLeg], 0.3 + 0.25 * 0.4);
  EXPECT_EQ(SubstepTarget(d, 8, 8), d.angle_end);
  EXPECT_EQ(SubstepTarget(d, 1, 1), d.angle_end);
}

TEST(BulletTrial, LandingsInSubstepsLoseWhatAFineStepLoses) {
  // Bullet resolves an impact inside the step it happens in, with that whole step's gravity and
  // drive impulses mixed into it, so a landing's outcome is off by the order of the step. At
  // (80, 20, 0.5), single stroke, the collision loss at dt 1e-4 in whole steps was 1.442 mJ
  // against 0.517-0.518 mJ at dt 1.25e-5 and 3.125e-6 (converged); with the landing steps taken
  // in 8 substeps (the default) 0.507 mJ, in both scenes (docs/anchor.md,
  // "Impacts in substeps"). Bounds: 0.05 mJ, five times the substepped error; 0.5 mJ, half the
  // whole steps' error.
  for (const auto coordinates :
       {bullet_anchor::BulletCoordinates::kMaximal, bullet_anchor::BulletCoordinates::kReduced}) {
    experiment::ExperimentSpec e = experiment::LoadPaperConfig();
    e.bullet.coordinates = coordinates;
    e.control.single_stroke = true;
    const model::TrialPoint p = Point(80, 20, 0.5);
    ASSERT_GT(e.bullet.impact_substeps, 1);
    const model::TrialResult substepped = RunBulletTrial(e, p);
    experiment::ExperimentSpec whole = e;
    whole.bullet.impact_substeps = 1;
    const model::TrialResult whole_steps = RunBulletTrial(whole, p);
    experiment::ExperimentSpec fine = whole;
    fine.bullet.time_step = e.bullet.time_step / 8;
    const model::TrialResult reference = RunBulletTrial(fine, p);
    std::printf(
        "%s: E_collision %.4f mJ in %d substeps (%ld steps substepped), %.4f in whole steps, %.4f "
        "at dt %g\n",
        bullet_anchor::BulletCoordinatesName(coordinates), substepped.budget.E_collision * 1e3,
        e.bullet.impact_substeps, substepped.anchor.impact_steps,
        whole_steps.budget.E_collision * 1e3, reference.budget.E_collision * 1e3,
        fine.bullet.time_step);
    EXPECT_GT(substepped.anchor.impact_steps, 0);
    EXPECT_EQ(whole_steps.anchor.impact_steps, 0);
    EXPECT_NEAR(substepped.budget.E_collision, reference.budget.E_collision, 0.05e-3);
    EXPECT_GT(std::abs(whole_steps.budget.E_collision - reference.budget.E_collision),
              0.5e-3);  // the test tests it
  }
}

TEST(BulletTrial, SolverFallbacksAreCounted) {
  // At cfm 0 the LCP is singular on some steps and Bullet silently falls back to the iterative
  // solver; the count is reported. At the default cfm (1e-10) there is none on this cell.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialResult ok = RunBulletTrial(e, Point(76, 40, 0.5));
  EXPECT_EQ(ok.anchor.solver_fallbacks, 0);
  e.bullet.cfm = 0;
  const model::TrialResult singular = RunBulletTrial(e, Point(76, 40, 0.5));
  std::printf("fallbacks at cfm 0: %ld of %ld steps\n", singular.anchor.solver_fallbacks,
              singular.steps);
  EXPECT_GT(singular.anchor.solver_fallbacks, 0);
}

}  // namespace
}  // namespace selfright::bullet_anchor
