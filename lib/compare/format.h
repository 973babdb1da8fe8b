// Numbers as the reports show them, and in JSON: one set for every page and file.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace lightlab::compare {

std::string formatMs(double seconds);       // "12.3 ms"
std::string formatSeconds(double seconds);  // "3.2 s" under 10 s, else "42 s"
// printf's %.<digits>g: "0.00123", "1.5e-07", "42".
std::string formatNumber(double v, int digits = 3);
// %.<digits-1>e with "nan", "inf" and "-inf" spelled out: "1.23e-05".
std::string formatScientific(double v, int digits = 3);
// A finite number as it is; NaN and the infinities, which JSON cannot hold, as
// formatScientific's words.
nlohmann::json jsonNumber(double v);

}  // namespace lightlab::compare
