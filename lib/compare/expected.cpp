#include "compare/expected.h"

#include <nlohmann/json.hpp>

namespace lightlab::compare {

bool parseDeviationList(const std::string& text, const std::string& fileName,
                        const std::vector<std::string>& fields,
                        std::vector<std::vector<std::string>>& entries, std::string& error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    error = fileName + ": " + e.what();
    return false;
  }
  const nlohmann::json* list = &j;
  if (j.is_object() && j.contains("deviations")) list = &j["deviations"];
  if (!list->is_array()) {
    error = fileName + ": expected a JSON array of deviations (or {\"deviations\": [...]})";
    return false;
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    const auto& e = (*list)[i];
    const std::string where = fileName + ": deviations[" + std::to_string(i) + "]: ";
    if (!e.is_object()) {
      error = where + "expected an object";
      return false;
    }
    std::vector<std::string> row;
    for (const std::string& key : fields) {
      if (!e.contains(key) || !e[key].is_string()) {
        error = where + "missing string '" + key + "'";
        return false;
      }
      row.push_back(e[key].get<std::string>());
    }
    entries.push_back(std::move(row));
  }
  return true;
}

}  // namespace lightlab::compare
