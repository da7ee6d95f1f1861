// A trial as one self-contained HTML page: the robot of each engine drawn to scale and
// animated, time plots with every event and the budget window, and the energy path on the
// potential energy landscape. Pure: the caller runs the trials and computes the positions.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "model/trial_result.h"

namespace selfright::compare {

/// One uniform sample of one engine's trial, in SI units and radians, positions in the world
/// frame (x right, z up; frames.h).
struct ViewSample {
  double t = 0;
  std::array<double, 2> body{}, left_tip{}, right_tip{}, leg_tip{}, com{};  ///< (x, z), m
  double roll = 0, theta_W = 0, theta_L = 0;                                ///< rad, as simulated
  double wing_reference = 0, leg_reference = 0;  ///< rad, the profiles the motors follow
  double kinetic = 0, potential = 0;             ///< J
  std::string left_mode, right_mode;             ///< "stick", "slide", "off"
};

struct ViewEngine {
  std::string name;                         ///< the engine's name (model/engines.h)
  model::TrialResult result;                ///< outcome, budget, events
  std::vector<ViewSample> samples;          ///< uniform in time
  double window_start = 0, window_end = 0;  ///< s, the energy budget's window (E_collision's)
  std::vector<std::pair<double, double>>
      landscape;           ///< (roll rad, potential J) at theta_W = A_W, theta_L = theta_L_end
  double barrier_top = 0;  ///< J, E_min + E_barrier: the landscape's crest on the easier side
};

/// A leg stroke of the prescribed profile, numbered as the budget counts them: 1 is the budget's
/// first stroke (the one running at the wing stop, else the next), 2 the next; the strokes
/// before it are numbered 0, -1, ...
struct ViewStroke {
  double t_start = 0, t_end = 0;  ///< s
  int number = 0;
};

struct ViewInput {
  std::string title;    ///< e.g. "wing 76 deg, leg 40 deg, phase 0.5"
  std::string command;  ///< the command that made the page
  double sample_hz = 0;
  std::vector<ViewEngine> engines;
  std::vector<ViewStroke> strokes;
  /// `selfright explain --json` for these trials (the template against the anchors), or null when
  /// the page has no template and anchor to hold against each other: the "Why they differ"
  /// section's cause and deciding term, and the first divergence marked on the time plots.
  nlohmann::json why;
};

/// The page: HTML with inline styles, script and data; no external URL. Opening it with
/// "#t=SECONDS" shows that instant and writes, into the element #probe, what was drawn read back
/// from the drawing (for tests): the robots' positions, the budget bars' values and the marks on
/// the time plots; script errors are listed in #errors.
std::string TrialViewHtml(const ViewInput& in);

}  // namespace selfright::compare
