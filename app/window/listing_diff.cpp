#include "window/listing_diff.h"

#include <algorithm>
#include <string_view>
#include <unordered_map>

namespace lightlab::window {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.emplace_back(text, start, end - start);
    start = end + 1;
  }
  return lines;
}

std::vector<bool> changedLines(const std::vector<std::string>& before,
                               const std::vector<std::string>& now) {
  std::vector<bool> changed(now.size(), false);
  std::size_t head = 0;
  while (head < before.size() && head < now.size() && before[head] == now[head]) ++head;
  std::size_t tail = 0;
  while (tail < before.size() - head && tail < now.size() - head &&
         before[before.size() - 1 - tail] == now[now.size() - 1 - tail])
    ++tail;
  std::unordered_map<std::string_view, int> old;
  for (std::size_t i = head; i + tail < before.size(); ++i) ++old[before[i]];
  for (std::size_t i = head; i + tail < now.size(); ++i) {
    auto it = old.find(now[i]);
    if (it != old.end() && it->second > 0) {
      --it->second;
    } else {
      changed[i] = true;
    }
  }
  return changed;
}

}  // namespace lightlab::window
