// Generates the compute shader that wraps one header function: it includes the shipped header
// unchanged, reads each invocation's arguments from buffer 0 and writes the result to buffer 1.
#pragma once

#include "compiler.hpp"
#include "functions.hpp"

#include <cstdint>
#include <string>

namespace specaa {

inline constexpr std::uint32_t kWorkgroupSize = 64;

// How the wrapper's buffers hold arguments and results: float32 (what conform runs, on any device),
// or the argument type itself (16-bit storage for fp16: compiled for `specaa cost` only, so that
// every conversion in the module is the function's own).
enum class WrapperStorage { Float32, Native };

[[nodiscard]] std::string computeWrapperSource(const FunctionSpec& spec, Language language, Precision precision,
                                               WrapperStorage storage = WrapperStorage::Float32);
// The type of an argument or result of the given width in the given language and precision
// ("vec3", "f16vec3", "float2x2", "half2x2").
[[nodiscard]] std::string shaderTypeName(Language language, Precision precision, int width, bool matrix = false);

} // namespace specaa
