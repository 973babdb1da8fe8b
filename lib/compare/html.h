// The pages' HTML pieces, one set for every page lightlab writes (compare, conform, stability,
// study, report, gallery): escaping, the head with the shared style, the foot.
#pragma once

#include <string>

namespace lightlab::compare {

// & < > " ' as entities: safe in text and in attribute values, quoted either way.
std::string htmlEscape(const std::string& text);
// <!doctype html> … <body>: the title (escaped), the shared style and `extraStyle` after it.
std::string htmlHead(const std::string& title, const std::string& extraStyle = "");
std::string htmlFoot();

}  // namespace lightlab::compare
