// Which lines of a call listing are new since the previous one: the window highlights what the
// last edit changed.
#pragma once

#include <string>
#include <vector>

namespace lightlab::window {

std::vector<std::string> splitLines(const std::string& text);

// One flag per line of `now`: true where the line is not in `before` at its place. Common
// leading and trailing lines are unchanged; in between, a line is unchanged only if the same
// text was there before (each old line matched once), so a changed argument, an inserted or
// a moved call is flagged while the unchanged calls around it are not.
std::vector<bool> changedLines(const std::vector<std::string>& before,
                               const std::vector<std::string>& now);

}  // namespace lightlab::window
