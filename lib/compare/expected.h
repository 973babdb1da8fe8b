// The lists of known deviations checked in under tests/: expected_deviations.json (conform:
// "scene", "level") and expected_stability.json (stability: "case"), both
// {"deviations": [{…, "what", "why", "reproduction"}, …]}. One reader for both.
#pragma once

#include <string>
#include <vector>

namespace lightlab::compare {

// Parses {"deviations": [...]} (or the bare array): every entry an object with a string under
// each of `fields`, in that order in the entry's row of `entries`. False with a message naming
// the file and the entry ("FILE: deviations[3]: missing string 'why'").
bool parseDeviationList(const std::string& jsonText, const std::string& fileName,
                        const std::vector<std::string>& fields,
                        std::vector<std::vector<std::string>>& entries, std::string& error);

}  // namespace lightlab::compare
