#include "interned.h"

#include <mutex>
#include <unordered_set>

namespace selfright::compare {
namespace {

/// The pool: an unordered_set's nodes never move, so a pointer to an element stays valid.
const std::string* Intern(const std::string& text) {
  static std::mutex mutex;
  static std::unordered_set<std::string> pool;
  const std::lock_guard<std::mutex> lock(mutex);
  return &*pool.insert(text).first;
}

const std::string* EmptyText() {
  static const std::string* empty = Intern(std::string());
  return empty;
}

}  // namespace

Interned::Interned() : text_(EmptyText()) {}
Interned::Interned(const std::string& text) : text_(Intern(text)) {}
Interned::Interned(const char* text) : text_(Intern(std::string(text))) {}

}  // namespace selfright::compare
