// The view's page files (apps/common/view/web/), embedded into the tool at build time (cmake/EmbedFiles.cmake
// writes the table), so an installed tool needs no data directory beside it. Chart.js is not embedded: the
// server reads Debian's copy (libjs-chart.js) at run time.
#pragma once

#include <optional>
#include <string_view>

namespace sea::apps::view {

// The file's bytes, or nullopt for a name that is not one of web/'s files.
std::optional<std::string_view> find_asset(std::string_view name);

}  // namespace sea::apps::view
