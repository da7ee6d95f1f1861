// _selfright: the C++ the command line runs, bound for Python (the selfright package wraps it).
// Every call here is a library call of app/, experiment/ or compare/, never a subprocess,
// so a run from Python writes the folder a `selfright run` writes, row for row.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstdio>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "app/analysis_commands.h"
#include "app/engine_registry.h"
#include "app/experiments.h"
#include "app/run_job.h"
#include "app/trial_view.h"
#include "compare/results.h"
#include "experiment/config.h"
#include "model/engines.h"
#include "model/errors.h"
#include "model/grid.h"

namespace py = pybind11;
using namespace selfright;

namespace {

/// Python's settings as (dotted key, TOML value text, the argument that gave it) triples the
/// package makes from a dict and from trial's keyword arguments: the same overrides
/// `--set KEY=VALUE` and trial's flags give, named by their argument in error messages
/// ("settings['robot.friction_coefficient']", "wing_amplitude_deg").
using Settings = std::vector<std::tuple<std::string, std::string, std::string>>;

experiment::ConfigOverrides OverridesOf(const Settings& settings) {
  experiment::ConfigOverrides ov;
  for (const auto& [key, text, argument] : settings) ov.push_back({key, text, argument});
  return ov;
}

experiment::ExperimentSpec LoadSpec(const std::optional<std::string>& config,
                                    const Settings& settings) {
  const experiment::ConfigOverrides ov = OverridesOf(settings);
  return config ? experiment::LoadConfigFile(*config, ov) : experiment::LoadPaperConfig(ov);
}

/// The CLI's one-line-per-problem message of an InputError; what the CLI calls the command line
/// is here Python's arguments.
std::string MessageOf(const model::InputError& e) {
  std::string text;
  for (model::InputProblem p : e.problems()) {
    if (p.file == "<command line>") p.file = "<python>";
    text += (text.empty() ? "" : "\n") + p.Format();
  }
  return text;
}

py::dict Check(const std::optional<std::string>& config, const Settings& settings) {
  const experiment::ExperimentSpec spec = LoadSpec(config, settings);
  py::dict d;
  d["toml"] = experiment::FormatEffectiveConfig(spec);
  d["config_hash"] = experiment::ConfigHash(spec);
  d["cells"] = model::CellCount(spec.grid);
  return d;
}

/// One engine's trial at the config's [trial] point: (trial --json text, trajectory CSV text).
/// `sample_hz` given: the trajectory sampled uniformly (trial --sample-hz); else the engine's own
/// samples (trial --trajectory).
std::pair<std::string, std::string> Trial(const std::optional<std::string>& config,
                                          const Settings& settings, const std::string& engine,
                                          const std::optional<double>& sample_hz,
                                          const std::optional<long>& repeated) {
  const model::EngineInfo* info = model::FindEngine(engine);
  if (!info) {
    throw model::InputError(
        {model::InputProblem{"<python>", 0, 0, "engine", engine,
                             "unknown engine (allowed: " + model::EngineNames() + ")"}});
  }
  if (sample_hz && !(*sample_hz >= 1 && *sample_hz <= 100000)) {
    throw model::InputError(
        {model::InputProblem{"<python>", 0, 0, "sample_hz", model::FormatDouble(*sample_hz),
                             "outside the allowed range (allowed: [1, 100000])"}});
  }
  // The config's engines.run is the engine that runs, as for `selfright trial --engine`.
  Settings with_engine{
      {"engines.run", "[\"" + std::string(model::EngineName(info->engine)) + "\"]", "engine"}};
  with_engine.insert(with_engine.end(), settings.begin(), settings.end());
  experiment::ExperimentSpec spec = LoadSpec(config, with_engine);
  if (repeated) app::UseRepeatedReplicate(spec, *repeated, "<python>", "repeated");
  std::vector<model::TrajectorySample> traj;
  model::TrialResult r;
  {
    const py::gil_scoped_release release;
    r = sample_hz ? app::ViewOfTrial(info->engine, spec, *sample_hz, &traj).result
                  : app::RunEngineTrial(info->engine, spec, spec.point, &traj);
  }
  return {compare::TrialJson(spec.point, r).dump(), compare::TrajectoryCsv(traj)};
}

/// `selfright run`: returns the exit code (0, or 1 when a threshold failed) and the folder.
/// `progress(done, total)` is called with the GIL held as each trial's rows are on disk; it
/// returns False to stop. Ctrl-C (SIGINT) is noticed there too: the run then stops the same way
/// and KeyboardInterrupt is raised once the finished rows are safe.
std::pair<int, std::string> Run(const std::optional<std::string>& config, const Settings& settings,
                                const std::string& out, int threads, bool quiet, bool resume,
                                int refine, const std::vector<std::string>& set_texts,
                                const py::object& progress) {
  const experiment::ExperimentSpec spec = LoadSpec(config, settings);
  // The folder named here, so Python learns where a run without `out` went.
  app::RunOptions ro =
      app::MakeRunOptions(app::OutFolder(out, spec, compare::UtcNow()), threads, quiet, resume,
                          refine, config ? *config : "", set_texts, "python: selfright.run(...)");
  std::atomic<bool> keyboard{false};
  std::optional<py::error_already_set> raised;
  ro.on_progress = [&](std::size_t done, std::size_t total) {
    const py::gil_scoped_acquire gil;
    if (raised || keyboard) return false;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      keyboard = true;
      return false;
    }
    if (progress.is_none()) return true;
    try {
      const py::object answer = progress(done, total);
      return answer.is_none() || answer.cast<bool>();
    } catch (py::error_already_set& e) {
      // Ctrl-C while the callback ran is Ctrl-C all the same.
      if (e.matches(PyExc_KeyboardInterrupt))
        keyboard = true;
      else
        raised.emplace(std::move(e));
      return false;
    }
  };
  int rc = 0;
  try {
    const py::gil_scoped_release release;
    rc = app::RunAnalysisJob(spec, ro);
  } catch (const app::Interrupted& e) {
    if (raised) throw *raised;
    if (keyboard) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
      throw py::error_already_set();
    }
    throw;
  }
  return {rc, ro.out};
}

std::pair<std::string, std::string> Compare(const std::string& a, const std::string& b,
                                            const std::string& engine_a,
                                            const std::string& engine_b, const std::string& attempt,
                                            const std::string& attempt_b,
                                            const std::vector<double>& phases) {
  app::CompareOptions opt;
  opt.dir_a = a;
  opt.dir_b = b;
  opt.engine_a = engine_a;
  opt.engine_b = engine_b;
  opt.attempt = attempt;
  opt.attempt_b = attempt_b;
  opt.phases = phases;
  const app::CompareResult r = app::CompareFolders(opt);
  return {r.json.dump(), r.text};
}

py::list Columns() {
  py::list out;
  for (const compare::CsvColumn& c : compare::ResultsCsvColumns())
    out.append(py::make_tuple(c.name, c.unit, c.type, c.meaning));
  return out;
}

py::list TrialSchema() {
  py::list out;
  for (const compare::JsonField& f : compare::TrialJsonSchema())
    out.append(py::make_tuple(f.path, f.type, f.unit, f.meaning));
  return out;
}

}  // namespace

PYBIND11_MODULE(_selfright, m) {
  m.doc() = "selfright's C++ library (use the selfright package)";
  static py::exception<model::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<app::Interrupted> stopped(m, "RunStopped", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const model::InputError& e) {
      input_error(MessageOf(e).c_str());
    } catch (const app::Interrupted& e) {
      stopped(e.what());
    }
  });
  m.def("check", &Check, py::arg("config"), py::arg("settings"));
  m.def("trial", &Trial, py::arg("config"), py::arg("settings"), py::arg("engine"),
        py::arg("sample_hz"), py::arg("repeated"));
  m.def("run", &Run, py::arg("config"), py::arg("settings"), py::arg("out"), py::arg("threads"),
        py::arg("quiet"), py::arg("resume"), py::arg("refine"), py::arg("set_texts"),
        py::arg("progress"));
  m.def("compare", &Compare, py::arg("a"), py::arg("b"), py::arg("engine_a"), py::arg("engine_b"),
        py::arg("attempt"), py::arg("attempt_b"), py::arg("phases"));
  m.def("columns", &Columns);
  m.def("trial_schema", &TrialSchema);
  m.def("engines", []() {
    py::list out;
    for (const model::EngineInfo& i : model::kEngines) out.append(i.name);
    return out;
  });
}
