// Embedded SPIR-V of the compute shaders in shaders/*.comp, compiled at build time.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>

namespace gazeflow::shaders {
// The SPIR-V words of shader `name` (file name without .comp); empty if unknown.
std::span<const uint32_t> spirv(std::string_view name);
}  // namespace gazeflow::shaders
