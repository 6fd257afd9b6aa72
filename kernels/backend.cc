// Backend names for logs and the --backend option.
#include "kernels/backend.h"

namespace gazeflow {

std::string_view backend_name(Backend b) {
  switch (b) {
    case Backend::kAuto: return "auto";
    case Backend::kVulkan: return "vulkan";
    case Backend::kCpu: return "cpu";
  }
  return "?";
}

std::optional<Backend> parse_backend(std::string_view s) {
  if (s == "auto") return Backend::kAuto;
  if (s == "vulkan") return Backend::kVulkan;
  if (s == "cpu") return Backend::kCpu;
  return std::nullopt;
}

}  // namespace gazeflow
