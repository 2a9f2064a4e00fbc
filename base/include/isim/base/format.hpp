// Exact text for doubles in result files.
#pragma once

#include <string>

namespace isim {

// Shortest text for a double that reads back to exactly the same value (std::to_chars).
std::string FormatDouble(double v);

// Fixed-point text with `digits` decimals (progress and log lines).
std::string FormatFixed(double v, int digits);

// %.17g text of a double: reading it back gives the same bits (the runs.csv and campaign form).
std::string ExactNumber(double v);

}  // namespace isim
