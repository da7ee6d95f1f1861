// libFuzzer target for the config loader and the --set parser, built by the fuzz
// preset with ASan + UBSan. An input is a config text, optionally followed by a 0xFF byte and
// --set texts separated by newlines. Every input must either load or throw InputError; one
// that loads must print an effective config that loads back to the same config hash. Anything
// else (another exception, a sanitizer report, a hang) is a crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "experiment/config.h"
#include "model/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace selfright::model;
  using namespace selfright::experiment;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\xff');
  const std::string text = input.substr(0, split);
  ConfigOverrides overrides;
  try {
    if (split != std::string::npos) {
      std::size_t pos = split + 1;
      while (pos <= input.size()) {
        const std::size_t nl = input.find('\n', pos);
        overrides.push_back(ParseSetOverride(
            input.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos)));
        if (nl == std::string::npos) break;
        pos = nl + 1;
      }
    }
    const ExperimentSpec spec = LoadConfigText(text, "<fuzz>", overrides);
    const std::string effective = FormatEffectiveConfig(spec);
    const ExperimentSpec again = LoadConfigText(effective, "<fuzz effective config>");
    if (ConfigHash(again) != ConfigHash(spec)) {
      std::fprintf(stderr, "effective config does not load back to the same hash\n%s\n",
                   effective.c_str());
      std::abort();
    }
  } catch (const InputError& e) {
    // The expected answer to bad input: every problem formats as one line.
    for (const InputProblem& p : e.problems()) {
      if (p.Format().find('\n') != std::string::npos) {
        std::fprintf(stderr, "a problem formats as more than one line: %s\n", p.Format().c_str());
        std::abort();
      }
    }
  }
  return 0;
}
