// The lists of known deviations checked in under tests/ (expected_deviations.json for conform,
// expected_stability.json for stability), compiled into the binary: the defaults are the same
// wherever the binary was built or installed, whatever the current directory. A list named
// "built-in:tests/NAME" on a command line (report passes its defaults on to its children so)
// is this copy; any other name is a file.
#pragma once

#include <string_view>

namespace lightlab::app {

inline constexpr std::string_view kBuiltinListPrefix = "built-in:tests/";

// The text of tests/<file> as it was when the binary was built; nullptr for another name.
const char* builtinList(std::string_view file);

}  // namespace lightlab::app
