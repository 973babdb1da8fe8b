#include "compare/html.h"

namespace lightlab::compare {

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string htmlHead(const std::string& title, const std::string& extraStyle) {
  return "<!doctype html>\n<html lang=en><head><meta charset=utf-8><title>" + htmlEscape(title) +
         "</title>\n<style>\n"
         "body{font:15px/1.45 system-ui,sans-serif;margin:2em;color:#222;background:#fafafa}\n"
         "h1{margin:0 0 .2em}.sub{color:#555;max-width:60em}\n"
         ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(270px,1fr));gap:1.2em}\n"
         "figure{margin:0;background:#fff;border:1px solid #ddd;border-radius:6px;padding:7px}\n"
         "figure img{display:block;width:256px;height:auto;image-rendering:pixelated;"
         "background:#000}\n"
         "figcaption{font-size:13px;margin-top:.4em}figcaption p{margin:.3em 0 0;color:#444}\n"
         ".sec{color:#777}.missing{width:256px;height:256px;display:flex;align-items:center;"
         "justify-content:center;text-align:center;background:#eee;color:#666;font-size:13px}\n"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
         "text-align:right}\n.pass{color:#1a7f37}.fail{color:#cf222e;font-weight:bold}"
         ".expected{color:#9a6700}\n.row{display:flex;flex-wrap:wrap;gap:8px}.row figure img"
         "{width:256px}\n.prov th{text-align:left}.prov td{text-align:left}\n" +
         extraStyle + "</style></head><body>\n";
}

std::string htmlFoot() { return "</body></html>\n"; }

}  // namespace lightlab::compare
