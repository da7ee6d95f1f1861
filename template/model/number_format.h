// Numbers as text: the one formatting rule for values that must read back exactly.
#pragma once

#include <string>

namespace selfright::model {

/// Shortest text that reads back as exactly `v` (std::to_chars); "inf" for infinity.
std::string FormatDouble(double v);

}  // namespace selfright::model
