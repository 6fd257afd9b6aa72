// Which implementation runs the data-parallel kernels, and how a run-time choice is made.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace gazeflow {

enum class Backend { kAuto, kVulkan, kCpu };

std::string_view backend_name(Backend b);
// Parses "auto" | "vulkan" | "cpu"; nullopt otherwise.
std::optional<Backend> parse_backend(std::string_view s);

}  // namespace gazeflow
