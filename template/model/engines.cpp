#include "engines.h"

#include <cstdlib>

#include "anchor_relaxations.h"

namespace selfright::model {

const EngineInfo& InfoOf(Engine e) {
  for (const EngineInfo& i : kEngines) {
    if (i.engine == e) return i;
  }
  std::abort();  // every enum value has a row above
}

const EngineInfo* FindEngine(const std::string& name) {
  for (const EngineInfo& i : kEngines) {
    if (name == i.name) return &i;
  }
  return nullptr;
}

const char* EngineName(Engine e) { return InfoOf(e).name; }

bool IsAnchorName(const std::string& name) {
  const EngineInfo* i = FindEngine(name);
  return i && i->anchor;
}

namespace {

std::string JoinNames(bool anchors_only, const char* separator, const char* last) {
  std::vector<const char*> names;
  for (const EngineInfo& i : kEngines) {
    if (!anchors_only || i.anchor) names.push_back(i.name);
  }
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) s += (last && k + 1 == names.size()) ? last : separator;
    s += names[k];
  }
  return s;
}

}  // namespace

std::string EngineNames(const char* separator, const char* last) {
  return JoinNames(false, separator, last);
}

std::string AnchorNames(const char* separator, const char* last) {
  return JoinNames(true, separator, last);
}

std::vector<EngineRefusal> BulletRefusals(const ExperimentSpec& e) {
  const AnchorSettings& an = e.anchor;
  const bool relaxed =
      HasWingSpring(an) || AnchorContactSpring(e.robot, an).stiffness > 0 || an.leg_link_mass > 0;
  if (!relaxed || e.bullet.coordinates != BulletCoordinates::kReduced) return {};
  return {{EngineName(Engine::kBullet), "coordinates", "reduced",
           "the btMultiBody anchor builds no wing springs, compliant contact or leg link mass "
           "(allowed: \"maximal\" with those, or the template's rigid drive, contact and "
           "massless leg link)"}};
}

std::vector<EngineRefusal> MujocoRefusals(const ExperimentSpec& e) {
  const AnchorSettings& an = e.anchor;
  if (AnchorContactSpring(e.robot, an).stiffness <= 0) return {};
  // MuJoCo's soft contact is a spring in acceleration, its regulariser scaled by the contact's
  // own inverse inertia (a wing tip's: the 2 g rod's), not a force per depth (docs/anchor.md).
  return {{"anchor", "contact_model",
           an.contact_model == AnchorContactModel::kHertz ? "hertz" : "chrono_paper",
           "MuJoCo cannot build a force-per-depth contact spring (its soft contact scales with "
           "the tip's own inertia; docs/anchor.md), so engines.run must leave \"" +
               std::string(EngineName(Engine::kMujoco)) +
               "\" out (allowed: contact_model = \"rigid\" with MuJoCo)"}};
}

}  // namespace selfright::model
