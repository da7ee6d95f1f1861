// Experiment configs: TOML (read with toml++) -> validated ExperimentSpec, and back to text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "experiment/spec.h"
#include "model/number_format.h"

namespace selfright::experiment {

/// A value given on the command line that overrides a config key; validated exactly like a file
/// value and reported as "<command line>: --flag (key) = value: ...".
struct ConfigOverride {
  std::string key;   ///< dotted key, e.g. "trial.wing_amplitude_deg"
  std::string text;  ///< the value as typed (parsed as a TOML value, else taken as a string)
  std::string flag;  ///< e.g. "--wing-amplitude-deg"
};
using ConfigOverrides = std::vector<ConfigOverride>;

/// One `--set TABLE.KEY=VALUE` as typed: split at the first '='; throws InputError naming --set
/// when there is no '=' or the key is not dotted. The value is checked when the config loads.
ConfigOverride ParseSetOverride(const std::string& text);

/// Parses and validates a config file. Throws InputError listing every problem (unknown keys with
/// a hint, wrong types, ranges, cross-field rules), each as FILE:LINE:COL: key = value: message.
ExperimentSpec LoadConfigFile(const std::string& path, const ConfigOverrides& overrides = {});

/// Same, from text; `source_name` is used in messages.
ExperimentSpec LoadConfigText(const std::string& text, const std::string& source_name,
                              const ConfigOverrides& overrides = {});

/// The embedded default experiment (configs/paper.toml, compiled in).
ExperimentSpec LoadPaperConfig(const ConfigOverrides& overrides = {});
/// The embedded text itself.
const char* PaperConfigText();

/// The effective config as TOML with every key present (units in the key names, degrees at
/// this boundary only). Loading this text gives back the same spec.
std::string FormatEffectiveConfig(const ExperimentSpec& spec);
/// Every key with what it accepts (range, choices) and why (`selfright check --ranges`).
std::string FormatKeyRanges();
/// docs/reference.md: every key as a markdown table row, its value in `defaults`, what it accepts
/// and why.
std::string FormatReference(const ExperimentSpec& defaults);

/// The experiment as it applies to one cell: [grid.sweep] values set on their keys.
ExperimentSpec SpecForCell(const ExperimentSpec& spec, std::size_t cell);
/// Sets one key a [grid.sweep] could vary to `text`, as a config file spells its value (a number
/// in the key's unit, or one of its named choices), as [grid.sweep] sets its values: for a
/// program's own changes (explain's counterfactuals), so a key or value it cannot take is a bug
/// (SELFRIGHT_DEMAND), not an input error.
void SetKeyText(ExperimentSpec& spec, const std::string& key, const std::string& text);
/// analysis.kind = "validity": [grid.sweep] key i alone, with the value the key has in the config
/// itself among its values (added in order when the list leaves it out): the base its shifts are
/// measured from, at `base` in `sweep.values`.
struct OneKey {
  model::GridSpec::Swept sweep;
  std::size_t base = 0;
};
OneKey OneAtATime(const ExperimentSpec& spec, std::size_t i);
/// The experiment validity runs for [grid.sweep] key i: that key alone (OneAtATime), as a sweep.
ExperimentSpec ValiditySpec(const ExperimentSpec& spec, std::size_t i);
/// "key=value;key=value" of the cell's [grid.sweep] values ("" when nothing else is swept).
std::string CellSetting(const ExperimentSpec& spec, std::size_t cell);

/// FNV-1a 64-bit hash of the effective config text, as 16 hex digits.
std::string ConfigHash(const ExperimentSpec& spec);

/// The toml++ version this was built with, e.g. "3.3.0".
std::string TomlppVersion();

}  // namespace selfright::experiment
