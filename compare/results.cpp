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
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "experiment/config.h"
#include "model/engines.h"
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

nlohmann::json MakeManifest(const nlohmann::json& build_info,
                            const experiment::ExperimentSpec& spec, int threads,
                            const std::string& started, const std::string& finished,
                            std::size_t cells) {
  nlohmann::json m = build_info;
  m["experiment"] = spec.name;
  m["config_hash"] = experiment::ConfigHash(spec);
  m["effective_config_toml"] = experiment::FormatEffectiveConfig(spec);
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

std::string CsvQuote(const std::string& s) { return Quote(s); }

std::vector<double> AttemptPhases(const ResultRow& r) {
  std::vector<double> out;
  std::istringstream ps(r.attempt_phases.str());
  for (std::string v; std::getline(ps, v, ';');) out.push_back(std::stod(v));
  return out;
}
std::string CsvName(const std::string& v) { return v.empty() ? kDefaultName : v; }
std::string NameFromCsv(const std::string& f) { return f == kDefaultName ? std::string() : f; }

double EchoDeg(double rad) { return model::TrimRoundOff(model::RadToDeg(rad)); }

/// "template, bullet or mujoco": the engine column's values, from the engine list.
const char* EngineList() {
  static const std::string names = model::EngineNames(", ", " or ");
  return names.c_str();
}

const std::vector<CsvColumn>& ResultsCsvColumns() {
  static const std::vector<CsvColumn> kColumns = {
      {"cell_index", "", "integer",
       "the cell of the grid (config order: wing fastest, then leg, phase, "
       "then the [grid.sweep] keys)"},
      {"engine", "", "category", EngineList()},
      {"attempt", "", "category",
       "whole (every leg stroke), single_stroke (the leg holds after the first "
       "stroke after wing stop) or repeated (wing cycles one after another, [repeated])"},
      {"variant", "", "category",
       "default (the engine's own settings) or an anchor's numerical variant, "
       "e.g. time_step/2; variant rows only decide certainty"},
      {"replicate", "", "integer",
       "repeated attempts: which of the cell's repeated.replicates trials (from 0), each with "
       "its own noise; 0 for the single-attempt kinds"},
      {"wing_amplitude_deg", "deg", "number", "wing opening amplitude A_W, as the config gives it"},
      {"leg_amplitude_deg", "deg", "number",
       "leg oscillation amplitude A_L, as the config gives it"},
      {"phase", "", "number", "phase between wing and leg motion, dt / T_leg, in [0, 1)"},
      {"setting", "", "category",
       "the cell's [grid.sweep] values as key=value;...; default when nothing "
       "else is swept (each swept key also has its own column after this one)"},
      {"outcome", "", "category",
       "success, success_while_closing (the roll came while the wings closed: a "
       "failure for the maps), failure, or a reason the trial has no valid "
       "outcome (numerical_fault, event_cap, or invalid: an anchor trial that made energy it "
       "cannot have, its reason naming the check)"},
      {"success", "", "boolean",
       "true for outcome success (the maps' success), false for any other valid "
       "outcome, empty when the trial has no valid outcome"},
      {"reason", "", "text", "why the trial ended, in words"},
      {"side", "", "category",
       "the wing tip the robot rolled over (left or right); empty when it did not roll over"},
      {"t_success_s", "s", "number",
       "time the CoM passed over the tip; empty when it did not roll over"},
      {"success_stroke", "", "integer",
       "the leg stroke the roll came in, 1 the budget's first; empty "
       "when it did not roll over"},
      {"predicted_outcome", "", "category", "the Eq. 22 verdict: success when E_cum > E_barrier"},
      {"W_wing_J", "J", "number", "wing work, E0 - E_min - W_leg_before"},
      {"W_leg_J", "J", "number", "leg work of the first stroke, W_start + W_rotation + W_stop"},
      {"W_start_J", "J", "number", "leg motor work at the first stroke's start impulse"},
      {"W_rotation_J", "J", "number", "leg motor work during the first stroke's rotation"},
      {"W_stop_J", "J", "number", "leg motor work at the first stroke's stop impulse"},
      {"W_leg_before_J", "J", "number", "leg motor work before wing stop"},
      {"E_collision_J", "J", "number",
       "energy lost at collisions from wing stop until the next stroke "
       "starts"},
      {"E_cum_J", "J", "number", "accumulated energy, W_wing + W_leg - E_collision (Eq. 22)"},
      {"E_barrier_J", "J", "number", "potential energy barrier, the lower side"},
      {"margin_J", "J", "number", "E_cum - E_barrier"},
      {"E0_J", "J", "number", "mechanical energy at wing stop"},
      {"budget_complete", "", "boolean",
       "true, or false when the trial ended before the first stroke "
       "finished (the terms hold what had accumulated)"},
      {"ledger_residual_J", "J", "number",
       "E(end) - E(0) minus the booked work of the whole trial"},
      {"events", "", "integer",
       "events of the trial (collisions, motor starts and stops, mode changes)"},
      {"steps", "", "integer",
       "integrator steps (the template's accepted and rejected, an engine's own)"},
      {"t_end_s", "s", "number", "time the trial ended"},
      {"ambiguous_contact_mode", "", "integer",
       "count: several consistent contact modes (docs/template.md)"},
      {"no_consistent_contact_mode", "", "integer", "count: no consistent contact mode"},
      {"ambiguous_impulse", "", "integer", "count: several consistent impulses"},
      {"no_consistent_impulse", "", "integer",
       "count: no consistent impulse, Eq. 21 applied anyway"},
      {"impulse_cone_exit", "", "integer", "count: Eq. 21 rejected for leaving the friction cone"},
      {"pivot_slip", "", "integer", "count: a pivot that slid at an impulse"},
      {"airborne_leg_events", "", "integer", "count: leg starts or stops in the air"},
      {"rest_snaps", "", "integer", "count: slow impacts ended as rest on both tips"},
      {"painleve_jam", "", "integer", "count: Painleve cases resolved by a jam"},
      {"control_deferred", "", "integer", "count: controlled strokes deferred to a stroke's end"},
      {"wing_tip_liftoffs_before_wing_stop", "", "integer",
       "an anchor's count of its wing tips leaving the "
       "ground while the wings open; empty for the "
       "template"},
      {"success_attempt", "", "integer",
       "repeated attempts: the wing cycle that righted the robot (1 the first; a success while "
       "closing counts); empty when none did or the attempt kind is not repeated"},
      {"attempt_phases", "", "list",
       "repeated attempts: the leg phase each wing cycle opens at, ';'-separated, all "
       "repeated.attempts the noise draws (those after success_attempt were not run)"},
      {"attempt_E_cum_J", "J", "list",
       "repeated attempts, the template: each cycle run's E_cum (Eq. 22), ';'-separated; "
       "empty for an anchor (its budget columns are its first cycle's)"},
      {"attempt_margin_J", "J", "list",
       "repeated attempts, the template: each cycle run's E_cum - E_barrier, ';'-separated"},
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
      "(to 12 significant digits, so the round-off of the degree conversion does not show). "
      "The type says how to read a column (`selfright.load` in Python types its DataFrame by "
      "it): integer, number, boolean, category (one of a few names), text, or list (numbers "
      "separated by `;`, one per wing cycle of a repeated trial; a Python list of floats).\n\n| "
      "column | "
      "unit | type | meaning |\n| --- | --- | --- | --- |\n";
  for (const CsvColumn& c : ResultsCsvColumns()) {
    md += "| `" + std::string(c.name) + "` | " + (*c.unit ? c.unit : "-") + " | " + c.type + " | " +
          c.meaning + " |\n";
    if (std::string(c.name) == "setting")
      md +=
          "| *each [grid.sweep] key* | its unit | number (category for a key of named choices) | "
          "the cell's value of that key |\n";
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
     << at.replicate << "," << FormatDouble(EchoDeg(p.wing_amplitude)) << ","
     << FormatDouble(EchoDeg(p.leg_amplitude)) << "," << FormatDouble(p.phase) << ","
     << Quote(CsvName(at.setting));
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
  os << "," << (r.success_attempt > 0 ? std::to_string(r.success_attempt) : std::string());
  const auto list = [&](const std::vector<double>& v) {
    std::string t;
    for (std::size_t i = 0; i < v.size(); ++i) t += (i ? ";" : "") + FormatDouble(v[i]);
    return t;
  };
  std::vector<double> e_cum, margin;
  for (const model::AttemptRecord& a : r.attempts) {
    if (std::isnan(a.E_cum)) continue;
    e_cum.push_back(a.E_cum);
    margin.push_back(a.margin);
  }
  os << "," << list(at.attempt_phases) << "," << list(e_cum) << "," << list(margin) << "\n";
  return os.str();
}

namespace {

/// An anchor's diagnostics as trial JSON's `anchor` object.
nlohmann::json AnchorJson(const model::AnchorDiagnostics& d) {
  return nlohmann::json{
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
      {"ground_work_peak_J", d.ground_work_peak},
      {"ground_work_rise_J", d.ground_work_rise},
      {"friction_work_rise_J", d.friction_work_rise},
      {"contact_store_J", d.contact_store},
      {"solver_fallbacks", d.solver_fallbacks},
      {"solver_unsettled", d.solver_unsettled},
      {"solver_jams", d.solver_jams},
      {"solver_bracketed", d.solver_bracketed},
      {"impact_steps", d.impact_steps},
      {"motor_ramp_s", d.ramp}};
}

}  // namespace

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
                 {"E_barrier_left_J", b.E_barrier_left},
                 {"E_barrier_right_J", b.E_barrier_right},
                 {"margin_J", b.margin},
                 {"E0_J", b.E0},
                 {"E_spring_J", b.E_spring},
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
                  {"tip", model::Name(e.tip)},
                  {"dE_J", e.dE},
                  {"contact_work_J", e.contact_work},
                  {"motor_work_J", e.motor_work},
                  {"modes_before", e.modes_before},
                  {"modes_after", e.modes_after}});
  }
  j["events"] = ev;
  j["counts"] = r.counts;
  nlohmann::json att = nlohmann::json::array();
  for (const model::AttemptRecord& a : r.attempts) {
    att.push_back({{"phase", a.phase},
                   {"t_start_s", a.t_start},
                   {"outcome", model::OutcomeName(a.outcome)},
                   {"E_cum_J", JsonNum(a.E_cum)},
                   {"margin_J", JsonNum(a.margin)}});
  }
  j["attempts"] = att;
  j["success_attempt"] = r.success_attempt;
  if (r.anchor.present) j["anchor"] = AnchorJson(r.anchor);
  j["t_end_s"] = r.t_end;
  j["steps"] = r.steps;
  return j;
}

const std::vector<JsonField>& TrialJsonSchema() {
  static const std::vector<JsonField> kFields = {
      {"engine", "string", "", EngineList()},
      {"wing_amplitude_deg", "number", "deg", "wing opening amplitude A_W, as given"},
      {"leg_amplitude_deg", "number", "deg", "leg oscillation amplitude A_L, as given"},
      {"phase", "number", "", "phase between wing and leg motion, dt / T_leg"},
      {"outcome", "string", "", "as results.csv's outcome"},
      {"reason", "string", "", "why the trial ended, in words"},
      {"side", "string|null", "", "the tip rolled over (left, right); null without a roll-over"},
      {"t_success_s", "number|null", "s", "time the CoM passed over the tip; null without one"},
      {"success_stroke", "integer", "",
       "the leg stroke of the roll-over, 1 the budget's first; 0 "
       "without one"},
      {"predicted_outcome", "string", "", "the Eq. 22 verdict: success when E_cum > E_barrier"},
      {"energy", "object", "", "the Sec. V energy budget (results.csv's columns of the same name)"},
      {"energy.W_wing_J", "number", "J", "wing work, E0 - E_min - W_leg_before"},
      {"energy.W_leg_J", "number", "J", "leg work of the first stroke"},
      {"energy.W_start_J", "number", "J", "leg motor work at the first stroke's start impulse"},
      {"energy.W_rotation_J", "number", "J", "leg motor work during the first stroke's rotation"},
      {"energy.W_stop_J", "number", "J", "leg motor work at the first stroke's stop impulse"},
      {"energy.W_leg_before_J", "number", "J", "leg motor work before wing stop"},
      {"energy.E_collision_J", "number", "J",
       "energy lost at collisions from wing stop until the "
       "next stroke starts"},
      {"energy.E_cum_J", "number", "J", "accumulated energy, W_wing + W_leg - E_collision"},
      {"energy.E_barrier_J", "number", "J", "potential energy barrier, the lower side"},
      {"energy.E_barrier_left_J", "number", "J", "the barrier of a roll over the left tip"},
      {"energy.E_barrier_right_J", "number", "J", "the barrier of a roll over the right tip"},
      {"energy.margin_J", "number", "J", "E_cum - E_barrier"},
      {"energy.E0_J", "number", "J", "mechanical energy at wing stop, with E_spring"},
      {"energy.E_spring_J", "number", "J", "of E0, what an anchor's wing springs store"},
      {"energy.E_min_J", "number", "J", "potential energy at rest on both tips (Fig. 5 minimum)"},
      {"energy.theta_L_end_deg", "number", "deg", "leg angle at the end of the first stroke"},
      {"energy.budget_complete", "boolean", "",
       "false when the trial ended before the first "
       "stroke finished"},
      {"energy.ledger_residual_J", "number", "J", "as ledger.residual_J"},
      {"ledger", "object", "", "the energy ledger of the whole trial"},
      {"ledger.E_initial_J", "number", "J", "mechanical energy at the start"},
      {"ledger.E_final_J", "number", "J", "mechanical energy at the end"},
      {"ledger.wing_motor_work_J", "number", "J", "work of the wing motor"},
      {"ledger.leg_motor_work_J", "number", "J", "work of the leg motor"},
      {"ledger.friction_work_J", "number", "J", "work of the ground's friction at the tips (<= 0)"},
      {"ledger.impact_work_J", "number", "J",
       "work of the ground's normal impulses (template) or forces (anchor)"},
      {"ledger.residual_J", "number", "J", "E_final - E_initial minus the booked work"},
      {"events", "array", "", "the trial's events in time order"},
      {"events[].t_s", "number", "s", "time of the event"},
      {"events[].step", "integer", "", "the step it fell in"},
      {"events[].kind", "string", "",
       "collision, liftoff, slip, slide_stop, contact_mode, "
       "painleve_jam, wing_start, wing_stop, ..., leg_start, "
       "leg_stop, ..."},
      {"events[].tip", "string", "", "left, right, both, or empty"},
      {"events[].dE_J", "number", "J", "mechanical energy change across it"},
      {"events[].contact_work_J", "number", "J", "the contact impulses' share of dE"},
      {"events[].motor_work_J", "number", "J", "the motors' share of dE"},
      {"events[].modes_before", "string", "", "both tips' contact modes before"},
      {"events[].modes_after", "string", "", "both tips' contact modes after"},
      {"attempts", "array", "",
       "repeated attempts (trial --repeated): each wing cycle run, in order; empty for one "
       "attempt"},
      {"attempts[].phase", "number", "", "the leg phase its wings opened at"},
      {"attempts[].t_start_s", "number", "s", "when they started opening"},
      {"attempts[].outcome", "string", "", "this cycle's outcome"},
      {"attempts[].E_cum_J", "number|null", "J",
       "its Eq. 22 budget (template; null for an anchor)"},
      {"attempts[].margin_J", "number|null", "J", "its E_cum - E_barrier (template)"},
      {"success_attempt", "integer", "",
       "repeated attempts: the cycle that righted the robot (1 the first), 0 when none did"},
      {"counts", "object", "", "special cases met (results.csv's count columns)"},
      {"counts.*", "integer", "", "one special case's count, by its name"},
      {"anchor", "object", "", "an anchor engine's diagnostics (absent for the template)"},
      {"anchor.max_tracking_error_wing_deg", "number", "deg", "worst wing joint tracking error"},
      {"anchor.max_tracking_error_wing_left_deg", "number", "deg", "the same, left wing"},
      {"anchor.max_tracking_error_wing_right_deg", "number", "deg", "the same, right wing"},
      {"anchor.max_tracking_error_leg_deg", "number", "deg", "worst leg joint tracking error"},
      {"anchor.max_penetration_m", "number", "m", "deepest tip below the ground"},
      {"anchor.max_out_of_plane_m", "number", "m", "largest drift out of the x-z plane"},
      {"anchor.contact_onsets", "integer", "", "tip contacts made"},
      {"anchor.liftoffs", "integer", "", "tip contacts lost"},
      {"anchor.wing_tip_liftoffs_before_wing_stop", "integer", "",
       "wing tips leaving the ground while the wings open"},
      {"anchor.wing_motor_work_J", "number", "J", "wing motor work measured from joint torques"},
      {"anchor.leg_motor_work_J", "number", "J", "leg motor work measured from joint torques"},
      {"anchor.contact_onset_loss_J", "number", "J", "energy lost on contact-onset steps"},
      {"anchor.max_step_energy_residual_J", "number", "J", "worst one-step energy residual"},
      {"anchor.ground_work_peak_J", "number", "J",
       "the most the ground's work summed from the start reached"},
      {"anchor.ground_work_rise_J", "number", "J", "that sum's largest rise over any interval"},
      {"anchor.friction_work_rise_J", "number", "J", "the same of friction's work alone"},
      {"anchor.contact_store_J", "number", "J",
       "the most the contacts could store: largest normal force times depth"},
      {"anchor.solver_fallbacks", "integer", "", "steps the contact solver fell back"},
      {"anchor.solver_unsettled", "integer", "", "steps the contact solver did not settle"},
      {"anchor.solver_jams", "integer", "", "steps the contact solver jammed"},
      {"anchor.solver_bracketed", "integer", "", "steps solved by bracketing"},
      {"anchor.impact_steps", "integer", "", "steps with an impact"},
      {"anchor.motor_ramp_s", "number", "s", "the motors' start ramp"},
      {"t_end_s", "number", "s", "time the trial ended"},
      {"steps", "integer", "", "integrator steps"},
  };
  return kFields;
}

std::string TrialJsonSchemaMarkdown() {
  std::string md =
      "# `selfright trial --json`\n\nGenerated by `selfright check --trial-schema`; tests keep "
      "this page equal to its output and to what `trial --json` writes (every field listed, "
      "nothing unlisted). `selfright.trial(...).json` in Python is the same object.\n\nOne "
      "object per engine (an array of them for `--engine all`). Units: SI, in the key's suffix "
      "(`_J` joules, `_s` seconds, `_m` metres, `_deg` degrees at the I/O boundary only). "
      "`a.b` is key `b` of object `a`; `a[].b` key `b` of each element of array `a`; `a.*` "
      "every key of `a`.\n\n| field | type | unit | meaning |\n| --- | --- | --- | --- |\n";
  for (const JsonField& f : TrialJsonSchema()) {
    md += "| `" + std::string(f.path) + "` | " + f.type + " | " + (*f.unit ? f.unit : "-") + " | " +
          f.meaning + " |\n";
  }
  return md;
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
  std::size_t j = 0;     // the segment [in[j], in[j + 1]] holding t
  std::size_t jump = 0;  // the next record that may start a jump (records at one instant)
  // Every jump up to `t` (or before it, strictly), each record of it at its instant, in order.
  const auto jumps_until = [&](double t, bool including) {
    bool at_t = false;
    for (; jump + 1 < in.size() && (in[jump].t < t || (including && in[jump].t == t)); ++jump) {
      if (in[jump + 1].t != in[jump].t) continue;
      at_t = at_t || in[jump].t == t;
      out.push_back(in[jump]);
      while (jump + 1 < in.size() && in[jump + 1].t == in[jump].t) out.push_back(in[++jump]);
    }
    return at_t;
  };
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) / hz;
    // An impulse is kept as both its records at its own instant, never interpolated across.
    if (jumps_until(t, true)) continue;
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
  jumps_until(t1, true);  // an impulse after the last uniform sample
  return out;
}

namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

std::vector<ResultRow> ParseResultsCsv(const std::string& text) {
  // Lines taken from `text` one at a time (an istringstream would copy the whole table first).
  std::size_t pos = 0;
  return ParseResultsLines([&](std::string& line) {
    if (pos >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    line.assign(text, pos, end - pos);
    pos = end + 1;
    return true;
  });
}

std::vector<ResultRow> ParseResultsCsvFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return ParseResultsLines([&](std::string& line) { return bool(std::getline(in, line)); });
}

std::vector<ResultRow> ParseResultsLines(const std::function<bool(std::string&)>& next) {
  std::string line;
  const auto next_line = [&]() { return next(line); };
  if (!next_line()) throw std::runtime_error("results table is empty");
  const auto head = SplitCsvLine(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  const char* need[] = {"cell_index",        "engine",   "attempt",  "wing_amplitude_deg",
                        "leg_amplitude_deg", "phase",    "setting",  "outcome",
                        "predicted_outcome", "margin_J", "W_wing_J", "W_leg_J",
                        "E_collision_J"};
  for (const char* n : need) {
    if (!col.count(n)) throw std::runtime_error(std::string("results table has no column ") + n);
  }
  std::vector<ResultRow> rows;
  long number = 1;
  while (next_line()) {
    ++number;
    if (line.empty()) continue;
    const auto f = SplitCsvLine(line);
    if (f.size() != head.size()) {
      throw std::runtime_error("results table line " + std::to_string(number) + " has " +
                               std::to_string(f.size()) + " fields, not " +
                               std::to_string(head.size()));
    }
    try {
      ResultRow r;
      r.cell = std::stoul(f[col["cell_index"]]);
      r.engine = f[col["engine"]];
      r.attempt = f[col["attempt"]];
      r.variant = col.count("variant") ? NameFromCsv(f[col["variant"]]) : "";
      r.wing_deg = std::stod(f[col["wing_amplitude_deg"]]);
      r.leg_deg = std::stod(f[col["leg_amplitude_deg"]]);
      r.phase = std::stod(f[col["phase"]]);
      r.setting = NameFromCsv(f[col["setting"]]);
      r.outcome = f[col["outcome"]];
      if (r.outcome == model::OutcomeName(model::Outcome::kInvalid) && col.count("reason"))
        r.invalid_check = model::InvalidCheckOf(f[col["reason"]]);
      r.predicted = f[col["predicted_outcome"]];
      r.margin_J = std::stod(f[col["margin_J"]]);
      r.W_wing_J = std::stod(f[col["W_wing_J"]]);
      r.W_leg_J = std::stod(f[col["W_leg_J"]]);
      r.E_collision_J = std::stod(f[col["E_collision_J"]]);
      const auto opt = [&](const char* name) {
        return col.count(name) ? std::stod(f[col[name]]) : kNaN;
      };
      r.W_start_J = opt("W_start_J");
      r.W_rotation_J = opt("W_rotation_J");
      r.W_stop_J = opt("W_stop_J");
      r.E_cum_J = opt("E_cum_J");
      r.E_barrier_J = opt("E_barrier_J");
      // Blank for the template's rows; a table without the column reads NaN.
      const auto tips = col.find("wing_tip_liftoffs_before_wing_stop");
      r.tip_liftoffs =
          tips != col.end() && !f[tips->second].empty() ? std::stod(f[tips->second]) : kNaN;
      // Repeated attempts (absent from an older table: one attempt per row).
      if (const auto it = col.find("replicate"); it != col.end())
        r.replicate = std::stoi(f[it->second]);
      if (const auto it = col.find("success_attempt"); it != col.end() && !f[it->second].empty())
        r.success_attempt = std::stoi(f[it->second]);
      if (const auto it = col.find("attempt_phases"); it != col.end()) {
        r.attempt_phases = f[it->second];
        (void)AttemptPhases(r);  // a malformed list is a malformed number of this line
      }
      rows.push_back(r);
    } catch (const std::logic_error&) {
      throw std::runtime_error("results table line " + std::to_string(number) +
                               " has a malformed number");
    }
  }
  return rows;
}

}  // namespace selfright::compare
