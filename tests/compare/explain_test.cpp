// selfright explain: landings merged and aligned, each cause decided by its rule (on trials made
// up to isolate it), and the paper grid's (72, 50, 0.25) explained from real trials.
#include "compare/explain.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/explain_stage.h"
#include "experiment/config.h"
#include "model/frames.h"

namespace selfright::compare {
namespace {

model::EventRecord Event(double t, model::EventKind kind, const std::string& tip) {
  model::EventRecord e;
  e.t = t;
  e.kind = kind;
  e.tip = *model::FindName(model::kPartNames, tip);
  return e;
}

TEST(Explain, AnAnchorsTwoTipsLandingTogetherAreOneLandingOnBoth) {
  model::TrialResult r;
  r.events = {Event(0.10, model::EventKind::kContactOnset, "left"),
              Event(0.11, model::EventKind::kContactOnset, "right"),  // 10 ms later: both
              Event(0.20, model::EventKind::kContactOnset, "left"),
              Event(0.25, model::EventKind::kContactOnset, "right"),  // 50 ms later: another
              Event(0.30, model::EventKind::kContactOnset, "body"),   // not a wing tip
              Event(0.40, model::EventKind::kLiftoff, "left")};
  const std::vector<Landing> l = LandingsOf(r, 0.0, 1.0);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].tip, model::Part::kBoth);
  EXPECT_DOUBLE_EQ(l[0].t, 0.10);
  EXPECT_EQ(l[1].tip, model::Part::kLeft);
  EXPECT_EQ(l[2].tip, model::Part::kRight);
  EXPECT_EQ(LandingsOf(r, 0.15, 1.0).size(), 2u);  // only those from `from` on
}

/// A made-up trial: outcome, margin split into its terms, landings after a wing stop at 0.4 s.
ExplainRun MadeUp(model::Engine engine, bool success, double w_wing, double e_coll, double w_leg,
                  const std::vector<std::pair<double, std::string>>& landings, int stroke = 1) {
  ExplainRun run;
  run.engine = engine;
  model::TrialResult& r = run.result;
  r.engine = model::EngineName(engine);
  r.outcome = success ? model::Outcome::kSuccess : model::Outcome::kFailure;
  r.t_success = success ? 0.9 : -1;
  r.success_stroke = success ? stroke : 0;
  r.t_end = 1.0;
  model::EnergyBudget& b = r.budget;
  b.W_wing = w_wing;
  b.E_collision = e_coll;
  b.W_leg = w_leg;
  b.W_rotation = w_leg;
  b.E_barrier = 0.005;
  b.E_cum = w_wing + w_leg - e_coll;
  b.margin = b.E_cum - b.E_barrier;
  b.window_start = 0.4;
  b.window_end = 0.8;
  const bool anchor = engine != model::Engine::kTemplate;
  for (const auto& [t, tip] : landings) {
    if (!anchor) {
      r.events.push_back(Event(t, model::EventKind::kCollision, tip));
    } else if (tip == "both") {
      r.events.push_back(Event(t, model::EventKind::kContactOnset, "left"));
      r.events.push_back(Event(t + 0.005, model::EventKind::kContactOnset, "right"));
    } else {
      r.events.push_back(Event(t, model::EventKind::kContactOnset, tip));
    }
  }
  return run;
}

std::string CauseOf(const ExplainRun& t, const ExplainRun& a) {
  const Explanation e = Explain(experiment::LoadPaperConfig(), {t, a});
  return e.json["comparisons"][0]["cause"];
}

TEST(Explain, EachCauseFollowsItsRule) {
  using model::Engine;
  const ExplainRun tmpl = MadeUp(Engine::kTemplate, true, 0.015, 0.010, 0.004, {{0.45, "both"}});
  // Same outcome: nothing to explain.
  EXPECT_EQ(CauseOf(tmpl, MadeUp(Engine::kBullet, true, 0.015, 0.010, 0.004, {{0.45, "both"}})),
            "same_outcome");
  // The anchor rocks: four landings in the window, and what the wing phase leaves decides.
  EXPECT_EQ(
      CauseOf(tmpl, MadeUp(Engine::kBullet, false, 0.008, 0.012, 0.004,
                           {{0.45, "both"}, {0.55, "left"}, {0.65, "right"}, {0.75, "left"}})),
      "rocks_after_landing");
  // The anchor lands on one tip where the template lands on both.
  EXPECT_EQ(CauseOf(tmpl, MadeUp(Engine::kBullet, false, 0.008, 0.012, 0.004, {{0.45, "left"}})),
            "lands_on_other_tip");
  // Same landings, the anchor's tips hopped while the wings opened: evidence only where the count
  // stands out from the grid's (its top tenth), never alone.
  ExplainRun hopped = MadeUp(Engine::kBullet, false, 0.008, 0.012, 0.004, {{0.45, "both"}});
  hopped.result.anchor.wing_tip_liftoffs_before_wing_stop = 12;
  EXPECT_EQ(CauseOf(tmpl, hopped), "unexplained");  // no grid to rank it against
  const auto cause_on = [&](const LiftoffsOnGrid& grid) {
    return Explain(experiment::LoadPaperConfig(), {tmpl, hopped}, {}, grid)
        .json["comparisons"][0]["cause"]
        .get<std::string>();
  };
  std::vector<double> usual(20, 2.0);  // every trial hops twice
  EXPECT_EQ(cause_on({{"bullet", usual}}), "tips_differ_while_opening");
  std::vector<double> many(20, 12.0);  // every trial hops as often as this one
  EXPECT_EQ(cause_on({{"bullet", many}}), "unexplained");
  // The leg's work decides, at its stop impulse.
  ExplainRun stop = MadeUp(Engine::kBullet, false, 0.015, 0.010, -0.004, {{0.45, "both"}});
  stop.result.budget.W_rotation = 0.004;
  stop.result.budget.W_stop = -0.008;
  EXPECT_EQ(CauseOf(tmpl, stop), "motor_impulse_work");
  // Both margins negative, the anchor rolls over on stroke 2: decided after the window.
  const ExplainRun fails = MadeUp(Engine::kTemplate, false, 0.002, 0.010, 0.004, {{0.45, "both"}});
  EXPECT_EQ(CauseOf(fails, MadeUp(Engine::kBullet, true, 0.002, 0.010, 0.004, {{0.45, "both"}}, 2)),
            "later_stroke");
  // Both negative, yet the anchor rolls over within the window.
  EXPECT_EQ(CauseOf(fails, MadeUp(Engine::kBullet, true, 0.002, 0.010, 0.004, {{0.45, "both"}}, 1)),
            "margin_misses_outcome");
  // Both margins positive, the template fails: in its window it pivots toward the left tip, whose
  // barrier (30 mJ) is above its E_cum (9 mJ), where E_barrier counts the right tip's 5 mJ.
  ExplainRun toward = MadeUp(Engine::kTemplate, false, 0.015, 0.010, 0.004, {{0.45, "both"}});
  toward.result.budget.E_barrier_left = 0.030;
  toward.result.budget.E_barrier_right = 0.005;
  toward.result.budget.window_end = 0.8;
  model::TrajectorySample pivot{};
  pivot.t = 0.6;
  pivot.roll = model::DegToRad(-5.0);  // negative: toward the left (frames.h)
  toward.trajectory = {pivot};
  const ExplainRun rolls = MadeUp(Engine::kBullet, true, 0.015, 0.010, 0.004, {{0.45, "both"}});
  EXPECT_EQ(CauseOf(toward, rolls), "rolls_toward_higher_barrier");
  toward.result.budget.E_barrier_left = 0.008;  // below its E_cum: the roll is no reason
  EXPECT_EQ(CauseOf(toward, rolls), "margin_misses_outcome");
  // The leg's work decides, during its rotation.
  const ExplainRun rotation =
      MadeUp(Engine::kBullet, false, 0.015, 0.010, -0.004, {{0.45, "both"}});
  EXPECT_EQ(CauseOf(tmpl, rotation), "leg_rotation_work");
  // Everything the same but the barrier, which the anchor's heavier robot raises.
  ExplainRun higher = MadeUp(Engine::kMujoco, false, 0.015, 0.010, 0.004, {{0.45, "both"}});
  higher.result.budget.E_barrier = 0.012;
  higher.result.budget.margin = higher.result.budget.E_cum - higher.result.budget.E_barrier;
  EXPECT_EQ(CauseOf(tmpl, higher), "barrier_differs");
  // What the wing phase leaves decides, with the same landings and no hop while opening: no
  // rule of the vocabulary names why.
  EXPECT_EQ(CauseOf(tmpl, MadeUp(Engine::kBullet, false, 0.008, 0.012, 0.004, {{0.45, "both"}})),
            "unexplained");
  // Two anchors that differ for different reasons: the point's cause is mixed, each its own.
  const Explanation two = Explain(experiment::LoadPaperConfig(), {tmpl, rotation, higher});
  EXPECT_EQ(two.json["cause"], "mixed");
  EXPECT_EQ(two.json["comparisons"][0]["cause"], "leg_rotation_work");
  EXPECT_EQ(two.json["comparisons"][1]["cause"], "barrier_differs");
  // Two anchors that differ for the same reason: that reason.
  EXPECT_EQ(Explain(experiment::LoadPaperConfig(), {tmpl, rotation, rotation}).json["cause"],
            "leg_rotation_work");
}

TEST(Explain, TheVocabularyListsEveryCauseOnceInTheEnumsOrder) {
  const std::vector<CauseInfo>& all = ExplainCauses();
  ASSERT_EQ(all.size(), static_cast<std::size_t>(Cause::kMixed) + 1);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(all[i].cause), i);
    EXPECT_EQ(std::string(CauseName(all[i].cause)), all[i].name);
    for (std::size_t j = 0; j < i; ++j) EXPECT_STRNE(all[i].name, all[j].name);
  }
  EXPECT_STREQ(CauseName(Cause::kMixed), "mixed");
  EXPECT_NE(ExplainCausesMarkdown().find("| `mixed` |"), std::string::npos);
}

model::EventRecord Modes(double t, model::EventKind kind, const std::string& after) {
  model::EventRecord e = Event(t, kind, "");
  e.modes_after = after;
  return e;
}

TEST(Explain, TheFirstDivergenceIsWhereTheTipsContactsPartForLongerThanARamp) {
  // The template: airborne from the wing stop, lands on both tips at 0.48 s and keeps both down
  // through its leg stop at 0.875 s. The anchor: the same, its landings a few ms apart (a ramp's
  // smear, not a divergence), then its right tip lifts at 0.871 s, at the leg stop.
  model::TrialResult t;
  t.engine = model::kTemplateName;
  t.events = {Modes(0.44, model::EventKind::kWingStop, "off/off"),
              Modes(0.48, model::EventKind::kCollision, "stick/stick"),
              Modes(0.875, model::EventKind::kLegStop, "stick/stick")};
  model::TrialResult a;
  a.engine = model::EngineName(model::Engine::kBullet);
  a.events = {Event(0.445, model::EventKind::kLiftoff, "left"),
              Event(0.446, model::EventKind::kLiftoff, "right"),
              Event(0.470, model::EventKind::kContactOnset, "left"),
              Event(0.482, model::EventKind::kContactOnset, "right"),
              Event(0.871, model::EventKind::kLiftoff, "right")};
  const std::vector<TipContact> ct = TipContactsOf(t), ca = TipContactsOf(a);
  ASSERT_EQ(ct.size(), 3u);  // on both from the start, off at 0.44 s, both again at 0.48 s
  EXPECT_FALSE(ct[1].left || ct[1].right);
  EXPECT_NEAR(FirstContactDivergence(ct, ca, 1.0), 0.871, 1e-12);
  // A difference shorter than kLandingToleranceS at the end of the trial is none.
  EXPECT_LT(FirstContactDivergence(ct, ca, 0.88), 0.0);

  ExplainRun rt = MadeUp(model::Engine::kTemplate, true, 0.015, 0.010, 0.004, {});
  ExplainRun ra = MadeUp(model::Engine::kBullet, false, 0.008, 0.012, 0.004, {});
  rt.result.events = t.events;
  ra.result.events = a.events;
  const Explanation e = Explain(experiment::LoadPaperConfig(), {rt, ra});
  const nlohmann::json& d = e.json["comparisons"][0]["divergence"];
  ASSERT_FALSE(d.is_null());
  EXPECT_NEAR(d["t_s"].get<double>(), 0.871, 1e-12);
  EXPECT_NE(d["what"].get<std::string>().find("template contact/contact, bullet contact/off"),
            std::string::npos)
      << d["what"];
  EXPECT_NE(d["what"].get<std::string>().find("leg_stop at 0.875 s"), std::string::npos);
  EXPECT_NE(e.text.find("first divergence at 0.871 s"), std::string::npos) << e.text;
}

TEST(Explain, ACauseIsConfirmedOnlyByARerunThatReachesTheOtherSidesOutcome) {
  using model::Engine;
  // Margins -2 and +6 mJ: W_leg's rotation decides (the pattern: leg_rotation_work).
  const ExplainRun tmpl = MadeUp(Engine::kTemplate, false, 0.010, 0.009, 0.002, {});
  const ExplainRun anchor = MadeUp(Engine::kBullet, true, 0.010, 0.009, 0.010, {});
  const experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  const std::vector<Counterfactual> cf = CounterfactualsFor(spec, {tmpl, anchor});
  // The template under the two other pivot rules, the anchor with a shorter ramp and more friction.
  ASSERT_EQ(cf.size(), 4u);
  EXPECT_EQ(cf[0].engine, Engine::kTemplate);
  EXPECT_EQ(cf[0].value, "paper_pivot");
  EXPECT_EQ(cf[2].key, "anchor.motor_ramp_s");
  EXPECT_EQ(cf[3].key, "robot.friction_coefficient");
  EXPECT_TRUE(CounterfactualsFor(spec, {tmpl, tmpl}).empty());  // nothing differs
  const auto rerun = [](const Counterfactual& c, bool success) {
    CounterfactualRun r{c, {}};
    r.result.outcome = success ? model::Outcome::kSuccess : model::Outcome::kFailure;
    return r;
  };
  // None reaches the other side: the pattern's cause stands, unconfirmed.
  Explanation e =
      Explain(spec, {tmpl, anchor},
              {rerun(cf[0], false), rerun(cf[1], false), rerun(cf[2], true), rerun(cf[3], true)});
  EXPECT_EQ(e.json["comparisons"][0]["cause"], "leg_rotation_work");
  EXPECT_TRUE(e.json["comparisons"][0]["confirmed_by"].is_null());
  EXPECT_NE(e.text.find("confirmed by: none"), std::string::npos) << e.text;
  // The shorter ramp makes the anchor fail like the template: it tests motor_impulse_work.
  e = Explain(spec, {tmpl, anchor},
              {rerun(cf[0], false), rerun(cf[1], false), rerun(cf[2], false), rerun(cf[3], true)});
  EXPECT_EQ(e.json["comparisons"][0]["cause"], "motor_impulse_work");
  EXPECT_EQ(e.json["comparisons"][0]["pattern_cause"], "leg_rotation_work");
  EXPECT_EQ(e.json["comparisons"][0]["confirmed_by"],
            "with anchor.motor_ramp_s = 0.001 bullet fails like the template");
  // A rerun with no valid outcome confirms nothing.
  CounterfactualRun invalid = rerun(cf[0], true);
  invalid.result.outcome = model::Outcome::kInvalid;
  e = Explain(spec, {tmpl, anchor}, {invalid});
  EXPECT_TRUE(e.json["comparisons"][0]["confirmed_by"].is_null());
}

TEST(Explain, ThePaperGridsLaterStrokeCellIsConfirmedByThePivotRuleCounterfactual) {
  // (72, 50, 0.25), whole attempt: the template fails, both anchors roll over on a later stroke
  // with margins of the template's sign (the pattern: later_stroke). The root cause is upstream:
  // at the 0.325 s leg start while the wings open, Eq. 21 sticks a tip; under paper_pivot the
  // template succeeds like both anchors.
  experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  spec.point = {model::DegToRad(72), model::DegToRad(50), 0.25};
  const Explanation e = app::ExplainPoint(spec, {model::Engine::kBullet, model::Engine::kMujoco});
  EXPECT_EQ(e.json["cause"], "pivot_rule_while_opening") << e.text;
  ASSERT_EQ(e.json["comparisons"].size(), 2u);
  for (const auto& c : e.json["comparisons"]) {
    EXPECT_TRUE(c["differs"].get<bool>());
    EXPECT_EQ(c["template_outcome"], "failure");
    EXPECT_EQ(c["anchor_outcome"], "success");
    EXPECT_EQ(c["pattern_cause"], "later_stroke");
    EXPECT_NE(c["deciding_term"].get<std::string>().find("stroke"), std::string::npos);
    EXPECT_EQ(c["confirmed_by"],
              "with template.pivot_impulse_rule = paper_pivot the template "
              "succeeds like " +
                  c["anchor"].get<std::string>());
  }
  EXPECT_NE(e.text.find("confirmed by: with template.pivot_impulse_rule = paper_pivot"),
            std::string::npos);
  // Energies at the later stroke's start are read before the anchors' ramp: Bullet enters
  // stroke 2 with less than the template (1.29 against 2.53 mJ).
  EXPECT_NE(e.text.find("bullet 1.29 mJ, template 2.53 mJ"), std::string::npos) << e.text;
}

}  // namespace
}  // namespace selfright::compare
