// The engines selfright runs: the one list of their names, roles and how figures draw them.
// Everything that names an engine (config reader, command line, report, figures) asks here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiment.h"

namespace selfright::model {

/// A setting an engine cannot build: the config key it refuses, its value and why.
struct EngineRefusal {
  const char* table;
  const char* key;
  std::string value, reason;
};

/// One engine: its enum, the name files and options spell (also its settings table's), whether it
/// is an anchor (a rigid-body engine with ramped motors and a time step) and how every figure
/// draws it. What the config's rules need to know of it is experiment/engine_rules.h; what the
/// application runs for it, its entry in app/engine_registry.h.
struct EngineInfo {
  Engine engine;
  const char* name;
  bool anchor;
  const char* colour;  ///< SVG colour of its boundary lines
  const char* marker;  ///< SVG marker shape of its outcomes: "circle", "square", "diamond"
};

/// The template's name: the engine every pairing compares the anchors against.
inline constexpr const char* kTemplateName = "template";

/// Every engine, in the order tables and figures list them.
inline constexpr std::array<EngineInfo, 3> kEngines{{
    {Engine::kTemplate, kTemplateName, false, "black", "diamond"},
    {Engine::kBullet, "bullet", true, "#e08000", "circle"},
    {Engine::kMujoco, "mujoco", true, "#2a7f3f", "square"},
}};

/// The first anchor: what `selfright compare` sets beside the template when not told.
inline constexpr const char* kFirstAnchorName = kEngines[1].name;

const EngineInfo& InfoOf(Engine e);
/// The engine spelled `name`, or nullptr when no engine has that name.
const EngineInfo* FindEngine(const std::string& name);
const char* EngineName(Engine e);
inline bool IsAnchor(Engine e) { return InfoOf(e).anchor; }
/// Whether `name` is an anchor's name (false for the template and for unknown names).
bool IsAnchorName(const std::string& name);
/// The names joined by `separator`: "template, bullet, mujoco"; with `last`, the last two joined
/// by it instead ("template, bullet or mujoco").
std::string EngineNames(const char* separator = ", ", const char* last = nullptr);
/// The anchors' names the same way ("bullet and/or mujoco").
std::string AnchorNames(const char* separator, const char* last = nullptr);

}  // namespace selfright::model
