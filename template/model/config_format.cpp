// The effective config as TOML text (every key, defaults filled in), its hash, and the names of
// the enum-valued settings.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "config.h"
#include "config_schema.h"

namespace selfright::model {

using namespace config_detail;

std::string FormatDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // TOML needs a digit after the point or an exponent for floats; integers print as integers,
  // which TOML reads back as the same number.
  if (s == "inf") return "inf";
  return s;
}

std::string FormatKeyRanges() {
  std::ostringstream os;
  os << "# Every config key: what it accepts (file units: SI, degrees in _deg keys) and why.\n";
  std::string table;
  for (const KeySpec& k : Schema()) {
    if (k.table != table) {
      table = k.table;
      os << "\n[" << table << "]\n";
    }
    std::string allowed;
    switch (k.kind) {
      case Kind::kDouble:
      case Kind::kInt:
        allowed = k.range.Text() + (k.kind == Kind::kInt ? ", an integer" : "");
        break;
      case Kind::kAxis:
        allowed = "values in " + k.range.Text() + ": a list, or {start, stop, step}";
        break;
      case Kind::kBool:
        allowed = "true or false";
        break;
      case Kind::kString:
        if (k.choices.empty()) allowed = "text";
        for (const auto& c : k.choices) allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
        break;
      default:
        for (const auto& c : k.choices) allowed += (allowed.empty() ? "list of \"" : ", \"") + c + "\"";
        if (allowed.empty()) allowed = "a list";
        break;
    }
    os << k.name << ": " << allowed;
    if (!k.reason.empty()) os << "  # " << k.reason;
    os << "\n";
  }
  return os.str();
}

std::string FormatEffectiveConfig(const ExperimentSpec& spec_in) {
  ExperimentSpec spec = spec_in;
  std::ostringstream os;
  os << "# selfright effective config: every key, defaults filled in. SI units except _deg keys.\n";
  std::string table;
  for (const KeySpec& k : Schema()) {
    if (k.table != table) {
      table = k.table;
      os << (os.tellp() > 0 ? "\n" : "") << "[" << table << "]\n";
    }
    os << k.name << " = ";
    switch (k.kind) {
      case Kind::kDouble: {
        double v = k.num(spec) / k.scale;
        // Degrees round-trip through the scale; print the shortest text of the degree value.
        if (k.scale != 1.0) v = std::round(v * 1e9) / 1e9;
        os << FormatDouble(v);
        break;
      }
      case Kind::kInt:
        os << k.get_int(spec);
        break;
      case Kind::kBool:
        os << (k.flag(spec) ? "true" : "false");
        break;
      case Kind::kString:
        os << "\"" << k.get_text(spec) << "\"";
        break;
      case Kind::kAxis: {
        os << "[";
        const auto& vals = k.axis(spec);
        for (std::size_t i = 0; i < vals.size(); ++i) {
          double v = vals[i] / k.scale;
          if (k.scale != 1.0) v = std::round(v * 1e9) / 1e9;
          os << (i ? ", " : "") << FormatDouble(v);
        }
        os << "]";
        break;
      }
      case Kind::kEngines: {
        os << "[";
        for (std::size_t i = 0; i < spec.engines.size(); ++i) os << (i ? ", " : "") << "\"" << EngineName(spec.engines[i]) << "\"";
        os << "]";
        break;
      }
      case Kind::kAttempts: {
        os << "[";
        for (std::size_t i = 0; i < spec.attempts.size(); ++i) os << (i ? ", " : "") << "\"" << spec.attempts[i] << "\"";
        os << "]";
        break;
      }
      case Kind::kFormats: {
        os << "[";
        for (std::size_t i = 0; i < spec.output.figure_formats.size(); ++i) os << (i ? ", " : "") << "\"" << spec.output.figure_formats[i] << "\"";
        os << "]";
        break;
      }
      case Kind::kVariants: {
        os << "[";
        for (std::size_t i = 0; i < spec.anchor_variants.size(); ++i) os << (i ? ", " : "") << "\"" << spec.anchor_variants[i] << "\"";
        os << "]";
        break;
      }
    }
    os << "\n";
  }
  if (!spec.grid.sweep.empty()) {
    os << "\n[grid.sweep]\n";
    for (const auto& s : spec.grid.sweep) {
      os << "\"" << s.key << "\" = [";
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        os << (i ? ", " : "") << (s.choices.empty() ? FormatDouble(s.values[i]) : "\"" + s.choices[i] + "\"");
      }
      os << "]\n";
    }
  }
  return os.str();
}

std::string ConfigHash(const ExperimentSpec& spec) {
  const std::string text = FormatEffectiveConfig(spec);
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

const char* AnalysisKindName(AnalysisKind k) {
  switch (k) {
    case AnalysisKind::kSweep: return "sweep";
    case AnalysisKind::kBarrierMap: return "barrier_map";
    case AnalysisKind::kEnergyLandscape: return "energy_landscape";
    case AnalysisKind::kDesign: return "design";
  }
  return "?";
}

const char* IntegratorName(Integrator i) {
  switch (i) {
    case Integrator::kAccurate: return "accurate";
    case Integrator::kPaperEuler: return "paper_euler";
  }
  return "?";
}
const char* EngineName(Engine e) {
  switch (e) {
    case Engine::kTemplate: return "template";
    case Engine::kBullet: return "bullet";
    case Engine::kMujoco: return "mujoco";
  }
  return "?";
}
const char* BulletSolverName(BulletSolver s) {
  switch (s) {
    case BulletSolver::kMlcpDantzig: return "mlcp_dantzig";
    case BulletSolver::kMlcpCoulomb: return "mlcp_coulomb";
    case BulletSolver::kSequentialImpulse: return "sequential_impulse";
  }
  return "?";
}
const char* BulletCoordinatesName(BulletCoordinates c) {
  switch (c) {
    case BulletCoordinates::kMaximal: return "maximal";
    case BulletCoordinates::kReduced: return "reduced";
  }
  return "?";
}

}  // namespace selfright::model
