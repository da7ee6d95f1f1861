// The project's one exception type for bad user input, and the always-on invariant check.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace selfright::model {

/// One problem with user input: where it is, what was given and what is allowed.
struct InputProblem {
  std::string file;     ///< config path, or "<command line>" / "<embedded paper.toml>"
  long line = 0;        ///< 1-based; 0 when the problem has no single place in the file
  long column = 0;      ///< 1-based; 0 when unknown
  std::string key;      ///< dotted key, e.g. "robot.body_mass_kg"
  std::string value;    ///< the offending value as written, or "" when missing
  std::string message;  ///< what is wrong and what is allowed

  /// `FILE:LINE:COL: key = value: message`, the format every error line uses.
  std::string Format() const;
};

/// Thrown for invalid user input (config, CLI, impossible parameters); the CLI exits with 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

}  // namespace selfright::model

/// Always-on invariant check: aborts with the condition, file and line (Drake's DEMAND).
#define SELFRIGHT_DEMAND(cond)                                                          \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (false)
