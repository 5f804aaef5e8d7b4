#include "tools/pagc/view_page.h"

#include <map>
#include <set>

#include "tools/pagc/base64.h"
#include "tools/pagc/exit_codes.h"

namespace pagc::cli {

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string json_for_script(const nlohmann::ordered_json& value) {
  // Invalid UTF-8 (a file name in another encoding) is replaced, not an exception.
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";  // only inside strings: JSON has no '<' elsewhere
    else
      out += c;
  }
  return out;
}

namespace {

std::string module_scripts(const std::vector<ViewerModule>& modules) {
  std::string out;
  for (const auto& m : modules) {
    out += "<script type=\"text/plain\" data-module-file=\"" + html_escape(m.file) + "\"";
    if (!m.specifier.empty()) out += " data-specifier=\"" + html_escape(m.specifier) + "\"";
    if (m.entry) out += " data-entry=\"true\"";
    out += ">" + base64_encode(m.source) + "</script>\n";
  }
  return out;
}

}  // namespace

std::string make_view_page(const ViewerAssets& assets, const std::string& title, const nlohmann::ordered_json& scene) {
  const std::map<std::string, std::string> fill = {{"@PAGC_TITLE@", html_escape(title)},
                                                   {"@PAGC_DATA@", json_for_script(scene)},
                                                   {"@PAGC_MODULES@", module_scripts(assets.modules)}};
  const std::string& t = assets.page_template;
  std::string out;
  out.reserve(t.size() + fill.at("@PAGC_DATA@").size() + fill.at("@PAGC_MODULES@").size());
  std::set<std::string> seen;
  std::size_t pos = 0;
  while (true) {
    const std::size_t at = t.find("@PAGC_", pos);
    if (at == std::string::npos) break;
    const std::size_t close = t.find('@', at + 1);
    const auto it = close == std::string::npos ? fill.end() : fill.find(t.substr(at, close + 1 - at));
    if (it == fill.end()) {  // not a marker: keep the '@'
      out.append(t, pos, at + 1 - pos);
      pos = at + 1;
      continue;
    }
    out.append(t, pos, at - pos);
    out += it->second;
    seen.insert(it->first);
    pos = close + 1;
  }
  out.append(t, pos, std::string::npos);
  for (const auto& [marker, text] : fill)
    if (!seen.count(marker))
      throw CliError(kInternal, "viewer template '" + assets.dir + "/viewer.html.in' has no " + marker +
                                    " (template and pagc binary do not match)");
  return out;
}

}  // namespace pagc::cli
