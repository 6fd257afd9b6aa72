// The instructor page's files (host/live/web/: index.html, app.js, style.css, and mqtt.js's
// browser bundle from npm), embedded in the binary at build time: nothing is read at run time.
#pragma once
#include <optional>
#include <string_view>

namespace gazeflow {

// The file called `name` ("index.html", "mqtt.min.js", ...), or nullopt.
std::optional<std::string_view> web_asset(std::string_view name);

}  // namespace gazeflow
