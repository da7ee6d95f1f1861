#include "engines.h"

#include <cstdlib>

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

}  // namespace selfright::model
