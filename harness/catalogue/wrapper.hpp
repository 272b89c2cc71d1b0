// Generates the compute shader that wraps one header function: it includes the shipped header
// unchanged, reads each invocation's arguments from buffer 0 and writes the result to buffer 1;
// and compiles it by the recipe every pass takes.
#pragma once

#include "gpu/recipe.hpp"
#include "catalogue/functions.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa {

// The device every device command (conform, eval, study) runs on.
struct RunOptions {
    std::string device;
    bool validation = false;
};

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

// Compiles the compute wrapper of `spec` for `language` and `precision` by `recipe`.
[[nodiscard]] std::vector<std::uint32_t> compileComputeWrapper(const FunctionSpec& spec, Language language, Precision precision,
                                                               const CompileRecipe& recipe, bool preserveNanInf = false,
                                                               WrapperStorage storage = WrapperStorage::Float32);

} // namespace specaa
