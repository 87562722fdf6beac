// Base64 (RFC 4648, with padding), for embedding images in a self-contained HTML page.
#pragma once

#include <string>
#include <string_view>

namespace ep::report {

std::string base64_encode(std::string_view bytes);

}  // namespace ep::report
