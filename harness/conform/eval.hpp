// specaa eval: one function on given inputs, on the device, printed as JSON.
#pragma once

#include "gpu/device.hpp"
#include "catalogue/wrapper.hpp"

#include <cstddef>
#include <filesystem>
#include <ostream>

namespace specaa {

// One dispatch of at most the guaranteed group count (65535) of 64-invocation workgroups.
inline constexpr std::size_t kMaxEvalInputs = std::size_t{65535} * 64;

struct EvalOptions {
    RunOptions run;
    std::string function;
    Language language = Language::Glsl;
    Precision precision = Precision::Fp32;
    std::filesystem::path inputPath;
};

// Returns the process exit status: 0 when every output lies in its allowed interval.
int runEval(const EvalOptions& options, const CompileRecipe& recipe, std::ostream& out);

// Runs one function's compute wrapper on `inputs` (inputStride() floats each, already in the target
// format) and returns resultWidth floats per input.
[[nodiscard]] std::vector<float> evaluateOnDevice(const VulkanContext& context, const FunctionSpec& spec, Language language, Precision precision,
                                                  const CompileRecipe& recipe, const std::vector<float>& inputs);
// The same for an already compiled wrapper whose invocations read `stride` floats and write
// `resultWidth` floats each (specaa diagnose runs a user's function through this).
[[nodiscard]] std::vector<float> evaluateSpirvOnDevice(const VulkanContext& context, const std::vector<std::uint32_t>& spirv, std::size_t stride,
                                                       std::size_t resultWidth, const std::vector<float>& inputs);

} // namespace specaa
