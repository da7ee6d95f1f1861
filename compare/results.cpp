// Results folders: atomic files, manifest, CSV and JSON records of trials.
#include "results.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "experiment/config.h"
#include "model/frames.h"
#include "model/grid.h"

namespace selfright::compare {

using model::FormatDouble;

void WriteFileAtomic(const std::string& path, const std::string& content) {
  WriteFileAtomicWith(path, [&](std::ostream& out) { out << content; });
}

void WriteFileAtomicWith(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  const auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());  // nothing left behind
    return std::runtime_error(what + " " + path + ": " + std::strerror(err ? err : EIO));
  };
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw fail("cannot write", errno);
    fill(out);
    out.flush();
    if (!out) throw fail("cannot write", errno);
    out.close();
    if (!out) throw fail("cannot write", errno);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw fail("cannot replace", errno);
}

void CreateFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + dir + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot use " + dir + " as a folder: it is a file");
}

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json MakeManifest(const nlohmann::json& build_info, const model::ExperimentSpec& spec,
                            int threads, const std::string& started, const std::string& finished,
                            std::size_t cells) {
  nlohmann::json m = build_info;
  m["experiment"] = spec.name;
  m["config_hash"] = model::ConfigHash(spec);
  m["effective_config_toml"] = model::FormatEffectiveConfig(spec);
  m["threads"] = threads;
  m["cells"] = cells;
  m["started_utc"] = started;
  m["finished_utc"] = finished;
  m["files"] = {
      {"results.csv",
       "one row per cell, engine, attempt and variant, keyed by cell_index; every column, its "
       "unit and meaning: selfright check --columns"},
      {"agreement.json", "per map (phase) and pairing: counts, agreement, kappa, boundary offsets"},
      {"report.md", "the same in words, with the figures"},
      {"energy_comparison.csv", "W_wing, W_leg, E_collision of both engines per cell"},
      {"figures/", "SVG overlays per map and attempt, with PNG and PDF copies"}};
  return m;
}

namespace {
const char* kCountColumns[] = {"ambiguous_contact_mode", "no_consistent_contact_mode",
                               "ambiguous_impulse",      "no_consistent_impulse",
                               "impulse_cone_exit",      "pivot_slip",
                               "airborne_leg_events",    "rest_snaps",
                               "painleve_jam",           "control_deferred"};
long CountOf(const model::TrialResult& r, const char* k) {
  auto it = r.counts.find(k);
  return it == r.counts.end() ? 0 : it->second;
}
std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

std::string CsvName(const std::string& v) { return v.empty() ? kDefaultName : v; }
std::string NameFromCsv(const std::string& f) { return f == kDefaultName ? std::string() : f; }

double EchoDeg(double rad) { return model::TrimRoundOff(model::RadToDeg(rad)); }

const std::vector<CsvColumn>& ResultsCsvColumns() {
  static const std::vector<CsvColumn> kColumns = {
      {"cell_index", "",
       "the cell of the grid (config order: wing fastest, then leg, phase, "
       "then the [grid.sweep] keys)"},
      {"engine", "", "template, bullet or mujoco"},
      {"attempt", "",
       "whole (every leg stroke) or single_stroke (the leg holds after the first "
       "stroke after wing stop)"},
      {"variant", "",
       "default (the engine's own settings) or an anchor's numerical variant, "
       "e.g. time_step/2; variant rows only decide certainty"},
      {"wing_amplitude_deg", "deg", "wing opening amplitude A_W, as the config gives it"},
      {"leg_amplitude_deg", "deg", "leg oscillation amplitude A_L, as the config gives it"},
      {"phase", "", "phase between wing and leg motion, dt / T_leg, in [0, 1)"},
      {"setting", "",
       "the cell's [grid.sweep] values as key=value;...; default when nothing "
       "else is swept (each swept key also has its own column after this one)"},
      {"outcome", "",
       "success, success_while_closing (the roll came while the wings closed: a "
       "failure for the maps), failure, or a reason the trial has no valid "
       "outcome (numerical_fault, event_cap, ...)"},
      {"success", "",
       "true for outcome success (the maps' success), false for any other valid "
       "outcome, empty when the trial has no valid outcome"},
      {"reason", "", "why the trial ended, in words"},
      {"side", "",
       "the wing tip the robot rolled over (left or right); empty when it did not roll over"},
      {"t_success_s", "s", "time the CoM passed over the tip; empty when it did not roll over"},
      {"success_stroke", "",
       "the leg stroke the roll came in, 1 the budget's first; empty "
       "when it did not roll over"},
      {"predicted_outcome", "", "the Eq. 22 verdict: success when E_cum > E_barrier"},
      {"W_wing_J", "J", "wing work, E0 - E_min - W_leg_before"},
      {"W_leg_J", "J", "leg work of the first stroke, W_start + W_rotation + W_stop"},
      {"W_start_J", "J", "leg motor work at the first stroke's start impulse"},
      {"W_rotation_J", "J", "leg motor work during the first stroke's rotation"},
      {"W_stop_J", "J", "leg motor work at the first stroke's stop impulse"},
      {"W_leg_before_J", "J", "leg motor work before wing stop"},
      {"E_collision_J", "J",
       "energy lost at collisions from wing stop until the next stroke "
       "starts"},
      {"E_cum_J", "J", "accumulated energy, W_wing + W_leg - E_collision (Eq. 22)"},
      {"E_barrier_J", "J", "potential energy barrier, the lower side"},
      {"margin_J", "J", "E_cum - E_barrier"},
      {"E0_J", "J", "mechanical energy at wing stop"},
      {"budget_complete", "",
       "true, or false when the trial ended before the first stroke "
       "finished (the terms hold what had accumulated)"},
      {"ledger_residual_J", "J", "E(end) - E(0) minus the booked work of the whole trial"},
      {"events", "", "events of the trial (collisions, motor starts and stops, mode changes)"},
      {"steps", "", "integrator steps (the template's accepted and rejected, an engine's own)"},
      {"t_end_s", "s", "time the trial ended"},
      {"ambiguous_contact_mode", "", "count: several consistent contact modes (docs/template.md)"},
      {"no_consistent_contact_mode", "", "count: no consistent contact mode"},
      {"ambiguous_impulse", "", "count: several consistent impulses"},
      {"no_consistent_impulse", "", "count: no consistent impulse, Eq. 21 applied anyway"},
      {"impulse_cone_exit", "", "count: Eq. 21 rejected for leaving the friction cone"},
      {"pivot_slip", "", "count: a pivot that slid at an impulse"},
      {"airborne_leg_events", "", "count: leg starts or stops in the air"},
      {"rest_snaps", "", "count: slow impacts ended as rest on both tips"},
      {"painleve_jam", "", "count: Painleve cases resolved by a jam"},
      {"control_deferred", "", "count: controlled strokes deferred to a stroke's end"},
      {"wing_tip_liftoffs_before_wing_stop", "",
       "an anchor's count of its wing tips leaving the "
       "ground while the wings open; empty for the "
       "template"},
  };
  return kColumns;
}

std::string ResultsCsvColumnsMarkdown() {
  std::string md =
      "# results.csv columns\n\nGenerated by `selfright check --columns`; a test keeps this "
      "page equal to its output.\n\nOne row per cell, engine, attempt and variant, in cell "
      "order. Units: SI inside, in the column name's suffix (`_J` joules, `_s` seconds, `_deg` "
      "degrees, the one unit that is not SI, at the I/O boundary only); a column without a "
      "suffix has no unit. report.md and report.html show energies in mJ; results.csv, "
      "agreement.json and `trial --json` keep J. An empty field is a missing value (pandas "
      "reads NaN); `true` and `false` are booleans. Angles are echoed as the config gives them "
      "(rounded to 1e-9 deg).\n\n| column | unit | meaning |\n| --- | --- | --- |\n";
  for (const CsvColumn& c : ResultsCsvColumns()) {
    md += "| `" + std::string(c.name) + "` | " + (*c.unit ? c.unit : "-") + " | " + c.meaning +
          " |\n";
    if (std::string(c.name) == "setting")
      md += "| *each [grid.sweep] key* | its unit | the cell's value of that key |\n";
  }
  return md;
}

std::string ResultsCsvHeader(const std::vector<std::string>& swept_keys) {
  std::string h;
  for (const CsvColumn& c : ResultsCsvColumns()) {
    h += (h.empty() ? "" : ",") + std::string(c.name);
    if (std::string(c.name) == "setting") {
      for (const std::string& k : swept_keys) h += "," + Quote(k);
    }
  }
  return h + "\n";
}

std::string ResultsCsvRow(const RowContext& at, const model::TrialResult& r) {
  const model::EnergyBudget& b = r.budget;
  const model::TrialPoint& p = at.point;
  const bool success = r.outcome == model::Outcome::kSuccess;
  const bool failed = r.t_success < 0;
  std::ostringstream os;
  os << at.cell << "," << r.engine << "," << at.attempt << "," << Quote(CsvName(at.variant)) << ","
     << FormatDouble(EchoDeg(p.wing_amplitude)) << "," << FormatDouble(EchoDeg(p.leg_amplitude))
     << "," << FormatDouble(p.phase) << "," << Quote(CsvName(at.setting));
  for (const std::string& v : at.swept_values) os << "," << Quote(v);
  os << "," << model::OutcomeName(r.outcome) << ","
     << (model::IsValidOutcome(r.outcome) ? (success ? "true" : "false") : "") << ","
     << Quote(r.reason) << "," << r.side << ","
     << (failed ? std::string() : FormatDouble(r.t_success)) << ","
     << (failed ? std::string() : std::to_string(r.success_stroke)) << ","
     << (r.predicted_success ? "success" : "failure");
  for (double v : {b.W_wing, b.W_leg, b.W_start, b.W_rotation, b.W_stop, b.W_leg_before,
                   b.E_collision, b.E_cum, b.E_barrier, b.margin, b.E0}) {
    os << "," << FormatDouble(v);
  }
  os << "," << (b.complete ? "true" : "false") << "," << FormatDouble(r.ledger.residual) << ","
     << r.events.size() << "," << r.steps << "," << FormatDouble(r.t_end);
  for (const char* c : kCountColumns) os << "," << CountOf(r, c);
  os << ",";
  if (r.anchor.present)
    os << r.anchor.wing_tip_liftoffs_before_wing_stop;  // an anchor's diagnostic: blank for the
                                                        // template
  os << "\n";
  return os.str();
}

nlohmann::json TrialJson(const model::TrialPoint& p, const model::TrialResult& r) {
  const model::EnergyBudget& b = r.budget;
  nlohmann::json j;
  j["engine"] = r.engine;
  j["wing_amplitude_deg"] = EchoDeg(p.wing_amplitude);
  j["leg_amplitude_deg"] = EchoDeg(p.leg_amplitude);
  j["phase"] = p.phase;
  j["outcome"] = model::OutcomeName(r.outcome);
  j["reason"] = r.reason;
  j["side"] = r.side.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.side);
  j["t_success_s"] = r.t_success >= 0 ? nlohmann::json(r.t_success) : nlohmann::json(nullptr);
  j["success_stroke"] = r.success_stroke;
  j["predicted_outcome"] = r.predicted_success ? "success" : "failure";
  j["energy"] = {{"W_wing_J", b.W_wing},
                 {"W_leg_J", b.W_leg},
                 {"W_start_J", b.W_start},
                 {"W_rotation_J", b.W_rotation},
                 {"W_stop_J", b.W_stop},
                 {"W_leg_before_J", b.W_leg_before},
                 {"E_collision_J", b.E_collision},
                 {"E_cum_J", b.E_cum},
                 {"E_barrier_J", b.E_barrier},
                 {"margin_J", b.margin},
                 {"E0_J", b.E0},
                 {"E_min_J", b.E_min},
                 {"theta_L_end_deg", model::RadToDeg(b.theta_L_end)},
                 {"budget_complete", b.complete},
                 {"ledger_residual_J", r.ledger.residual}};
  j["ledger"] = {{"E_initial_J", r.ledger.E_initial},
                 {"E_final_J", r.ledger.E_final},
                 {"wing_motor_work_J", r.ledger.wing_motor_work},
                 {"leg_motor_work_J", r.ledger.leg_motor_work},
                 {"friction_work_J", r.ledger.friction_work},
                 {"impact_work_J", r.ledger.impact_work},
                 {"residual_J", r.ledger.residual}};
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : r.events) {
    ev.push_back({{"t_s", e.t},
                  {"step", e.step},
                  {"kind", model::EventKindName(e.kind)},
                  {"tip", e.tip},
                  {"dE_J", e.dE},
                  {"contact_work_J", e.contact_work},
                  {"motor_work_J", e.motor_work},
                  {"modes_before", e.modes_before},
                  {"modes_after", e.modes_after}});
  }
  j["events"] = ev;
  j["counts"] = r.counts;
  if (r.anchor.present) {
    const auto& d = r.anchor;
    j["anchor"] = {
        {"max_tracking_error_wing_deg", model::RadToDeg(d.max_tracking_error_wing)},
        {"max_tracking_error_wing_left_deg", model::RadToDeg(d.max_tracking_error_wing_left)},
        {"max_tracking_error_wing_right_deg", model::RadToDeg(d.max_tracking_error_wing_right)},
        {"max_tracking_error_leg_deg", model::RadToDeg(d.max_tracking_error_leg)},
        {"max_penetration_m", d.max_penetration},
        {"max_out_of_plane_m", d.max_out_of_plane},
        {"contact_onsets", d.contact_onsets},
        {"liftoffs", d.liftoffs},
        {"wing_tip_liftoffs_before_wing_stop", d.wing_tip_liftoffs_before_wing_stop},
        {"wing_motor_work_J", d.wing_motor_work},
        {"leg_motor_work_J", d.leg_motor_work},
        {"contact_onset_loss_J", d.contact_onset_loss},
        {"max_step_energy_residual_J", d.max_step_residual},
        {"solver_fallbacks", d.solver_fallbacks},
        {"solver_unsettled", d.solver_unsettled},
        {"solver_jams", d.solver_jams},
        {"solver_bracketed", d.solver_bracketed},
        {"impact_steps", d.impact_steps},
        {"motor_ramp_s", d.ramp}};
  }
  j["t_end_s"] = r.t_end;
  j["steps"] = r.steps;
  return j;
}

std::string TrajectoryCsv(const std::vector<model::TrajectorySample>& samples) {
  std::ostringstream os;
  os << "t_s,mode,x_B_m,z_B_m,roll_deg,theta_W_deg,theta_L_deg,kinetic_J,potential_J,total_J,vx_B_"
        "m_per_s,vz_B_m_per_s,"
        "roll_rate_deg_per_s\n";
  for (const auto& s : samples) {
    os << FormatDouble(s.t) << "," << s.mode << "," << FormatDouble(s.x_B) << ","
       << FormatDouble(s.z_B) << "," << FormatDouble(model::RadToDeg(s.roll)) << ","
       << FormatDouble(model::RadToDeg(s.theta_W)) << ","
       << FormatDouble(model::RadToDeg(s.theta_L)) << "," << FormatDouble(s.kinetic) << ","
       << FormatDouble(s.potential) << "," << FormatDouble(s.kinetic + s.potential) << ","
       << FormatDouble(s.vx_B) << "," << FormatDouble(s.vz_B) << ","
       << FormatDouble(model::RadToDeg(s.roll_rate)) << "\n";
  }
  return os.str();
}

std::vector<model::TrajectorySample> ResampleUniform(const std::vector<model::TrajectorySample>& in,
                                                     double hz) {
  std::vector<model::TrajectorySample> out;
  if (in.empty() || !(hz > 0)) return out;
  const double t0 = in.front().t, t1 = in.back().t;
  const auto n = static_cast<long>(std::floor((t1 - t0) * hz + 1e-9));
  std::size_t j = 0;  // the segment [in[j], in[j + 1]] holding t
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) / hz;
    // The last record at or before t, then the next one strictly after it (an impulse records
    // the same instant twice: before and after; the later record is the state from then on).
    while (j + 1 < in.size() && in[j + 1].t <= t) ++j;
    const model::TrajectorySample& a = in[j];
    if (j + 1 >= in.size() || t <= a.t) {
      model::TrajectorySample s = a;
      s.t = t;
      out.push_back(s);
      continue;
    }
    const model::TrajectorySample& b = in[j + 1];
    const double h = b.t - a.t, u = (t - a.t) / h;
    // Cubic Hermite for the positions (their velocities are the derivatives), linear for the rest.
    const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u),
                 h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
    const auto hermite = [&](double pa, double va, double pb, double vb) {
      return h00 * pa + h10 * h * va + h01 * pb + h11 * h * vb;
    };
    const auto lerp = [&](double x, double y) { return x + u * (y - x); };
    model::TrajectorySample s = a;
    s.t = t;
    s.x_B = hermite(a.x_B, a.vx_B, b.x_B, b.vx_B);
    s.z_B = hermite(a.z_B, a.vz_B, b.z_B, b.vz_B);
    s.roll = hermite(a.roll, a.roll_rate, b.roll, b.roll_rate);
    s.theta_W = lerp(a.theta_W, b.theta_W);
    s.theta_L = lerp(a.theta_L, b.theta_L);
    s.kinetic = lerp(a.kinetic, b.kinetic);
    s.potential = lerp(a.potential, b.potential);
    s.vx_B = lerp(a.vx_B, b.vx_B);
    s.vz_B = lerp(a.vz_B, b.vz_B);
    s.roll_rate = lerp(a.roll_rate, b.roll_rate);
    out.push_back(s);
  }
  return out;
}

}  // namespace selfright::compare
