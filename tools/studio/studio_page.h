// The studio's page, embedded at build time (cmake/embed_studio_page.cmake).
#pragma once

#include <string>

namespace voussoir::studio {

/// tools/studio/studio.html.
std::string studio_html();
/// tools/studio/studio.js.
std::string studio_js();

}  // namespace voussoir::studio
