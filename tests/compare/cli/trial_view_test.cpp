// The trial view in a real browser: runs Debian's chromium headless when it is installed and is
// skipped, saying so, when not.
#include "cli/trial_view.h"

#include <gtest/gtest.h>
#include <unistd.h>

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

TEST(TrialView, DrawnPositionsMatchTheTrajectoryInARealBrowser) {
  const std::string browser = FindBrowser();
  if (browser.empty())
    GTEST_SKIP() << "no chromium installed: the browser test of the trial view is skipped (apt-get "
                    "install chromium)";
  model::ExperimentSpec spec = model::LoadPaperConfig();
  spec.point = model::TrialPoint{model::DegToRad(76), model::DegToRad(40), 0.5};
  compare::ViewInput in;
  in.title = "test";
  in.sample_hz = 1000;
  std::vector<std::vector<model::TrajectorySample>> samples;
  for (const model::Engine e :
       {model::Engine::kTemplate, model::Engine::kBullet, model::Engine::kMujoco}) {
    samples.emplace_back();
    in.engines.push_back(cli::ViewOfTrial(e, spec, in.sample_hz, &samples.back()));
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
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("selfright_view_test_" + std::to_string(::getpid()) + ".html");
  std::ofstream(file) << html;
  // A profile folder of its own: a second chromium on the default profile (another test running
  // at the same time) hands its URL to the first one and dumps nothing.
  const std::filesystem::path profile = std::filesystem::temp_directory_path() /
                                        ("selfright_view_profile_" + std::to_string(::getpid()));
  for (const double t : {0.2, 0.45, 0.7}) {  // before the first roll-over (0.767 s) ends a trial
    const std::string dom = Capture(
        browser +
        " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --virtual-time-budget=5000 "
        "--user-data-dir='" +
        profile.string() + "' --dump-dom 'file://" + file.string() + "#t=" + std::to_string(t) +
        "' 2>/dev/null");
    const std::size_t a = dom.find("<pre id=\"probe\">"), b = dom.find("</pre>", a);
    ASSERT_NE(a, std::string::npos) << "no probe in the page the browser rendered";
    const std::string text = dom.substr(a + 16, b - a - 16);
    const nlohmann::json probe = nlohmann::json::parse(text, nullptr, false);
    ASSERT_FALSE(probe.is_discarded()) << text.substr(0, 200);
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
  std::filesystem::remove(file);
  std::filesystem::remove_all(profile);
}

}  // namespace
}  // namespace selfright
