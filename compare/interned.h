// A string held once per process: result rows carry a pointer instead of their own copy.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>

namespace selfright::compare {

/// One of the few distinct texts a results table repeats on every row (engine, attempt, variant,
/// setting, outcome): a pointer into a process-wide pool, 8 bytes instead of a 32-byte
/// std::string with its own heap block for a long name. A million-cell map's two million rows
/// would otherwise spend most of their memory on copies of "template" and "whole". The pool only
/// grows (by the table's distinct names, a handful per setting); it is safe to intern from several
/// threads. Reads like a const std::string.
class Interned {
 public:
  Interned();                         ///< the empty string
  Interned(const std::string& text);  // NOLINT(google-explicit-constructor): reads as a string
  Interned(const char* text);         // NOLINT(google-explicit-constructor)

  const std::string& str() const { return *text_; }
  operator const std::string&() const { return *text_; }  // NOLINT: reads as a string
  const char* c_str() const { return text_->c_str(); }
  bool empty() const { return text_->empty(); }
  std::size_t size() const { return text_->size(); }

  /// Equal texts share one pointer, so equality is a pointer comparison.
  friend bool operator==(const Interned& a, const Interned& b) { return a.text_ == b.text_; }
  friend bool operator!=(const Interned& a, const Interned& b) { return a.text_ != b.text_; }
  friend bool operator==(const Interned& a, const std::string& b) { return *a.text_ == b; }
  friend bool operator!=(const Interned& a, const std::string& b) { return *a.text_ != b; }
  friend bool operator==(const std::string& a, const Interned& b) { return a == *b.text_; }
  friend bool operator!=(const std::string& a, const Interned& b) { return a != *b.text_; }
  friend bool operator==(const Interned& a, const char* b) { return *a.text_ == b; }
  friend bool operator!=(const Interned& a, const char* b) { return *a.text_ != b; }
  /// Ordered by text, as the strings they stand for.
  friend bool operator<(const Interned& a, const Interned& b) { return *a.text_ < *b.text_; }
  friend std::string operator+(const std::string& a, const Interned& b) { return a + *b.text_; }
  friend std::string operator+(const Interned& a, const std::string& b) { return *a.text_ + b; }
  friend std::string operator+(const char* a, const Interned& b) { return a + *b.text_; }
  friend std::string operator+(const Interned& a, const char* b) { return *a.text_ + b; }
  friend std::ostream& operator<<(std::ostream& os, const Interned& s) { return os << *s.text_; }

 private:
  const std::string* text_;
};

}  // namespace selfright::compare
