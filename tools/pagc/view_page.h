#pragma once
// The `pagc view` HTML page: the template (tools/view/viewer.html.in) with its markers filled in
// one pass (text put in is never scanned again, so a stem like "@PAGC_DATA@" stays text):
//   @PAGC_TITLE@    the title, HTML-escaped
//   @PAGC_DATA@     the scene (view_scene.h) as JSON in <script type="application/json">, every
//                   '<' written as \u003c so no "</script>" or "<!--" can end or confuse the block
//   @PAGC_MODULES@  one <script type="text/plain" data-module-file=...> per module, its source in
//                   base64 (the template's loader turns them into blob: URLs and an import map)
// Every marker must occur (CliError(kInternal) otherwise: template and binary do not match).
#include <string>

#include <nlohmann/json.hpp>

#include "tools/pagc/view_assets.h"

namespace pagc::cli {

std::string html_escape(const std::string& text);
std::string json_for_script(const nlohmann::ordered_json& value);

std::string make_view_page(const ViewerAssets& assets, const std::string& title, const nlohmann::ordered_json& scene);

}  // namespace pagc::cli
