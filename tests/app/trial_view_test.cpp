// The trial view in a real browser: runs Debian's chromium headless when it is installed and is
// skipped, saying so, when not.
#include "app/trial_view.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "compare/view.h"
#include "dynamics/kinematics.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"

namespace selfright {
namespace {

std::string FindBrowser() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return "";
}

std::string Capture(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p.get())) > 0) out.append(buf, n);
  return out;
}

/// The page rendered by a headless browser at "#t=T": its probe, parsed (discarded JSON when the
/// page held none).
nlohmann::json ProbeInBrowser(const std::string& browser, const std::string& html, double t) {
  const std::string tag = std::to_string(::getpid());
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("selfright_view_test_" + tag + ".html");
  std::ofstream(file) << html;
  // A profile folder of its own: a second chromium on the default profile (another test running
  // at the same time) hands its URL to the first one and dumps nothing.
  const std::filesystem::path profile =
      std::filesystem::temp_directory_path() / ("selfright_view_profile_" + tag);
  const std::string dom = Capture(
      browser +
      " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --virtual-time-budget=5000 "
      "--user-data-dir='" +
      profile.string() + "' --dump-dom 'file://" + file.string() + "#t=" + std::to_string(t) +
      "' 2>/dev/null");
  std::filesystem::remove(file);
  std::filesystem::remove_all(profile);
  const std::size_t a = dom.find("<pre id=\"probe\">"), b = dom.find("</pre>", a);
  if (a == std::string::npos) return nlohmann::json::value_t::discarded;
  return nlohmann::json::parse(dom.substr(a + 16, b - a - 16), nullptr, false);
}

TEST(TrialView, DrawnPositionsMatchTheTrajectoryInARealBrowser) {
  const std::string browser = FindBrowser();
  if (browser.empty())
    GTEST_SKIP() << "no chromium installed: the browser test of the trial view is skipped (apt-get "
                    "install chromium)";
  experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  spec.point = model::TrialPoint{model::DegToRad(76), model::DegToRad(40), 0.5};
  compare::ViewInput in;
  in.title = "test";
  in.sample_hz = 1000;
  std::vector<std::vector<model::TrajectorySample>> samples;
  for (const model::Engine e :
       {model::Engine::kTemplate, model::Engine::kBullet, model::Engine::kMujoco}) {
    samples.emplace_back();
    in.engines.push_back(app::ViewOfTrial(e, spec, in.sample_hz, &samples.back()));
    // The budget window the page shades is the engine's own: it opens at wing stop (an anchor's
    // half a ramp later) and closes after it.
    const model::ActuationProfile prof(spec.actuation, spec.point, false, false);
    const double half = e == model::Engine::kTemplate ? 0.0 : 0.5 * spec.anchor.motor_ramp;
    EXPECT_NEAR(in.engines.back().window_start, prof.t_wing_stop() + half, 1e-3)
        << in.engines.back().name;
    EXPECT_GT(in.engines.back().window_end, in.engines.back().window_start)
        << in.engines.back().name;
  }
  const std::string html = compare::TrialViewHtml(in);
  // Self-contained: nothing fetched from anywhere.
  for (const char* ref :
       {"src=\"http", "href=\"http", "@import", "url(http", "<link", "<script src"}) {
    EXPECT_EQ(html.find(ref), std::string::npos) << ref;
  }
  for (const double t : {0.2, 0.45, 0.7}) {  // before the first roll-over (0.767 s) ends a trial
    const nlohmann::json probe = ProbeInBrowser(browser, html, t);
    ASSERT_FALSE(probe.is_discarded()) << "no probe in the page the browser rendered";
    EXPECT_TRUE(probe["errors"].empty()) << probe["errors"].dump();
    ASSERT_EQ(probe["engines"].size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      const nlohmann::json& p = probe["engines"][i];
      const auto k = p["sample"].get<std::size_t>();
      ASSERT_LT(k, samples[i].size());
      const model::TrajectorySample& s = samples[i][k];
      EXPECT_NEAR(s.t, t, 1.5e-3) << p["name"];  // the sample drawn is the one at t (1 kHz)
      const tmpl::Kinematics kin =
          tmpl::CalcKinematics(spec.robot, tmpl::Vec3(s.x_B, s.z_B, s.roll), tmpl::Vec3::Zero(),
                               tmpl::Drive{s.theta_W, 0, s.theta_L, 0});
      const auto near = [&](const char* part, const tmpl::Vec2& want) {
        EXPECT_NEAR(p[part][0].get<double>(), want.x(), 1e-4)
            << p["name"] << " " << part << " at t = " << t;
        EXPECT_NEAR(p[part][1].get<double>(), want.y(), 1e-4)
            << p["name"] << " " << part << " at t = " << t;
      };
      near("body", kin.p_B);
      near("left_tip", kin.tip[0].p);
      near("right_tip", kin.tip[1].p);
      near("leg_tip", kin.p_L);
    }
  }
}

// The "Why they differ" section at the paper grid's later-stroke cell: the budget bars hold each
// engine's W_wing, W_leg and -E_collision in a waterfall to their sum, E_cum beside it, E_barrier
// across; the time plots mark each roll-over, each anchor's first divergence and the leg strokes;
// the cause is explain's, the same JSON `selfright explain --json` prints.
TEST(TrialView, WhyTheyDifferDrawsTheBudgetsStrokesSuccessAndDivergence) {
  const std::string browser = FindBrowser();
  if (browser.empty())
    GTEST_SKIP() << "no chromium installed: the browser test of the trial view is skipped (apt-get "
                    "install chromium)";
  experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  spec.point = model::TrialPoint{model::DegToRad(72), model::DegToRad(50), 0.25};
  compare::ViewInput in;
  in.title = "test";
  in.sample_hz = 1000;
  std::vector<compare::ExplainRun> runs;
  for (const model::Engine e :
       {model::Engine::kTemplate, model::Engine::kBullet, model::Engine::kMujoco}) {
    runs.push_back({e, {}, {}});
    in.engines.push_back(app::ViewOfTrial(e, spec, in.sample_hz, nullptr, &runs.back().trajectory));
    runs.back().result = in.engines.back().result;
  }
  in.strokes = app::ViewStrokes(spec);
  in.why = app::ViewExplanation(spec, runs);
  EXPECT_EQ(in.why, app::ExplainPoint(spec, {model::Engine::kBullet, model::Engine::kMujoco}).json);
  ASSERT_EQ(in.why["cause"], "pivot_rule_while_opening");
  const std::string html = compare::TrialViewHtml(in);
  EXPECT_NE(html.find("deciding term: stroke 2 itself"), std::string::npos);
  EXPECT_NE(html.find("Confirmed by: with template.pivot_impulse_rule = paper_pivot"),
            std::string::npos);

  const nlohmann::json probe = ProbeInBrowser(browser, html, 0.5);
  ASSERT_FALSE(probe.is_discarded()) << "no probe in the page the browser rendered";
  EXPECT_TRUE(probe["errors"].empty()) << probe["errors"].dump();
  constexpr double kDrawnJ = 1e-9;  // the drawing's coordinates are doubles: read back exactly
  ASSERT_EQ(probe["bars"].size(), 12u);
  for (std::size_t i = 0; i < 3; ++i) {
    const model::EnergyBudget& b = in.engines[i].result.budget;
    const double expect[4][2] = {{0, b.W_wing},
                                 {b.W_wing, b.W_wing + b.W_leg},
                                 {b.W_wing + b.W_leg, b.W_wing + b.W_leg - b.E_collision},
                                 {0, b.E_cum}};
    for (std::size_t k = 0; k < 4; ++k) {
      const nlohmann::json& bar = probe["bars"][4 * i + k];
      EXPECT_EQ(bar["engine"], in.engines[i].name);
      EXPECT_NEAR(bar["from"].get<double>(), expect[k][0], kDrawnJ) << bar.dump();
      EXPECT_NEAR(bar["to"].get<double>(), expect[k][1], kDrawnJ) << bar.dump();
    }
    EXPECT_NEAR(probe["barriers"][i]["E_barrier"].get<double>(), b.E_barrier, kDrawnJ);
  }
  // Roll-overs: both anchors (Bullet on stroke 2, MuJoCo on 3), none for the template.
  std::vector<std::string> success, divergence;
  for (const nlohmann::json& m : probe["marks"]) {
    const std::string name = m["engine"].get<std::string>();
    const auto e = std::find_if(in.engines.begin(), in.engines.end(),
                                [&](const compare::ViewEngine& v) { return v.name == name; });
    ASSERT_NE(e, in.engines.end()) << name;
    if (m["kind"] == "success") {
      success.push_back(name);
      EXPECT_NEAR(m["t"].get<double>(), e->result.t_success, 1e-9) << name;
    } else {
      ASSERT_EQ(m["kind"], "divergence");
      divergence.push_back(name);
      const auto c = std::find_if(in.why["comparisons"].begin(), in.why["comparisons"].end(),
                                  [&](const nlohmann::json& j) { return j["anchor"] == name; });
      EXPECT_NEAR(m["t"].get<double>(), (*c)["divergence"]["t_s"].get<double>(), 1e-9) << name;
    }
  }
  EXPECT_EQ(success, (std::vector<std::string>{"bullet", "mujoco"}));
  EXPECT_EQ(divergence, (std::vector<std::string>{"bullet", "mujoco"}));
  // Strokes: those of the profile that start before the page's last sample, clipped to it.
  double t_max = 0;  // the page's time axis ends with the trial that runs longest
  for (const compare::ViewEngine& e : in.engines) t_max = std::max(t_max, e.samples.back().t);
  std::size_t drawn = 0;
  for (const compare::ViewStroke& st : in.strokes) {
    if (st.t_start >= t_max) continue;
    ASSERT_LT(drawn, probe["strokes"].size());
    const nlohmann::json& p = probe["strokes"][drawn++];
    EXPECT_EQ(p["number"].get<int>(), st.number);
    EXPECT_NEAR(p["t_start"].get<double>(), st.t_start, 1e-9);
    EXPECT_NEAR(p["t_end"].get<double>(), std::min(st.t_end, t_max), 1e-9);
  }
  EXPECT_EQ(drawn, probe["strokes"].size());
  // The budget's first stroke is the one running at the wing stop: stroke 2 starts after it.
  EXPECT_EQ(std::count_if(in.strokes.begin(), in.strokes.end(),
                          [](const compare::ViewStroke& st) { return st.number == 1; }),
            1);
}

// A page with no template and anchor to hold against each other says so and names no cause.
TEST(TrialView, APageWithOneEngineNamesNoCause) {
  experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  spec.point = model::TrialPoint{model::DegToRad(72), model::DegToRad(50), 0.25};
  compare::ViewInput in;
  in.title = "test";
  in.sample_hz = 200;
  std::vector<compare::ExplainRun> runs(1);
  in.engines.push_back(app::ViewOfTrial(model::Engine::kTemplate, spec, in.sample_hz));
  runs[0].result = in.engines[0].result;
  in.why = app::ViewExplanation(spec, runs);
  EXPECT_TRUE(in.why.is_null());
  const std::string html = compare::TrialViewHtml(in);
  EXPECT_NE(html.find("No cause named"), std::string::npos);
  EXPECT_EQ(html.find("<ul id=\"why\">"), std::string::npos);
}

}  // namespace
}  // namespace selfright
