// Small HTML helpers for the self-contained pages lightlab writes.
#pragma once

#include <string>

namespace lightlab::app {

std::string htmlEscape(const std::string& text);
std::string htmlHead(const std::string& title);  // doctype, charset, inline stylesheet
std::string htmlFoot();
std::string formatMs(double seconds);  // "12.3 ms"

}  // namespace lightlab::app
