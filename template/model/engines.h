// The engines selfright runs: the one list of their names, roles and how figures draw them.
// Everything that names an engine (config reader, command line, report, figures) asks here.
#pragma once

#include <array>
#include <string>

#include "experiment.h"

namespace selfright::model {

/// One engine: its enum, the name files and options spell, whether it is an anchor (a rigid-body
/// engine with ramped motors and a time step) and how every figure draws it.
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

const EngineInfo& InfoOf(Engine e);
/// The engine spelled `name`, or nullptr when no engine has that name.
const EngineInfo* FindEngine(const std::string& name);
const char* EngineName(Engine e);
inline bool IsAnchor(Engine e) { return InfoOf(e).anchor; }
/// Whether `name` is an anchor's name (false for the template and for unknown names).
bool IsAnchorName(const std::string& name);
/// The names joined by `separator`: "template, bullet, mujoco".
std::string EngineNames(const char* separator = ", ");

}  // namespace selfright::model
