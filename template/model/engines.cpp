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

std::string EngineNames(const char* separator) {
  std::string s;
  for (const EngineInfo& i : kEngines) s += (s.empty() ? "" : separator) + std::string(i.name);
  return s;
}

}  // namespace selfright::model
