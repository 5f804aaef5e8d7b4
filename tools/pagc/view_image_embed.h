#pragma once
// Images for the `pagc view` page as data: URLs. A PNG or JPEG at most max_width wide is embedded
// byte for byte; a wider one (a full-size panorama or its overlay) is shrunk to max_width (area
// averaging) and embedded as JPEG, quality 90, so the page stays a few MB.
#include <string>

namespace pagc::cli {

// "" when the file is missing or not a decodable image; `problem` (optional) then says why.
std::string image_data_url(const std::string& path, int max_width, std::string* problem = nullptr);

}  // namespace pagc::cli
