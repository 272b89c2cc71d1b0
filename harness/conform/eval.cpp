#include "conform/eval.hpp"

#include "common/error.hpp"
#include "common/version.hpp"
#include "catalogue/eval_input.hpp"
#include "conform/gate.hpp"
#include "common/parallel.hpp"
#include "catalogue/inputs.hpp"
#include "catalogue/wrapper.hpp"
#include "gpu/compiler.hpp"
#include "specaa/model.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace specaa {

namespace {

nlohmann::json jsonNumber(double value)
{
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    return value;
}

nlohmann::json shaped(const FunctionSpec& spec, const std::vector<nlohmann::json>& values)
{
    if (spec.resultWidth == 1) return values[0];
    // Explicit arrays: nlohmann reads a brace pair whose first element is a string ("Inf", or a
    // bound pair starting "-Inf") as an object member, and the row would be lost.
    if (spec.resultIsMatrix) {
        return nlohmann::json::array({nlohmann::json::array({values[0], values[1]}), nlohmann::json::array({values[2], values[3]})});
    }
    return nlohmann::json(values);
}

// The arguments of one input in the file's shape: scalars and arrays.
nlohmann::json argumentsJson(const FunctionSpec& spec, const float* values)
{
    nlohmann::json arguments = nlohmann::json::array();
    for (const ArgSpec& arg : spec.args) {
        if (arg.width == 1) {
            arguments.push_back(jsonNumber(*values++));
            continue;
        }
        nlohmann::json vector = nlohmann::json::array();
        for (int i = 0; i < arg.width; ++i) vector.push_back(jsonNumber(*values++));
        arguments.push_back(std::move(vector));
    }
    return arguments;
}

} // namespace

static_assert(kMaxEvalInputs == std::size_t{65535} * kWorkgroupSize);

std::vector<float> evaluateOnDevice(const VulkanContext& context, const FunctionSpec& spec, Language language, Precision precision,
                                    const CompileRecipe& recipe, const std::vector<float>& inputs)
{
    return evaluateSpirvOnDevice(context, compileComputeWrapper(spec, language, precision, recipe), static_cast<std::size_t>(spec.inputStride()),
                                 static_cast<std::size_t>(spec.resultWidth), inputs);
}

std::vector<float> evaluateSpirvOnDevice(const VulkanContext& context, const std::vector<std::uint32_t>& spirv, std::size_t stride,
                                         std::size_t resultWidth, const std::vector<float>& inputs)
{
    const std::size_t count = inputs.size() / stride;
    if (count > kMaxEvalInputs) throw Error("at most " + std::to_string(kMaxEvalInputs) + " inputs per evaluation (use specaa conform for more)");
    ComputePipeline pipeline = context.createComputePipeline(spirv, 2);
    const std::size_t padded = std::max<std::size_t>(1, (count + kWorkgroupSize - 1) / kWorkgroupSize) * kWorkgroupSize;
    HostBuffer inputBuffer = context.createHostBuffer(padded * stride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    HostBuffer outputBuffer = context.createHostBuffer(padded * resultWidth * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    std::memset(inputBuffer.mapped, 0, inputBuffer.size);
    if (!inputs.empty()) std::memcpy(inputBuffer.mapped, inputs.data(), inputs.size() * sizeof(float));
    if (count > 0) {
        VulkanContext::Submission submission(context);
        submission.dispatch(pipeline, {&inputBuffer, &outputBuffer}, static_cast<std::uint32_t>(padded / kWorkgroupSize));
        submission.submit();
        submission.wait();
    }
    const auto* outputs = static_cast<const float*>(outputBuffer.mapped);
    return {outputs, outputs + count * resultWidth};
}

int runEval(const EvalOptions& options, const CompileRecipe& recipe, std::ostream& out)
{
    const FunctionSpec* spec = findFunction(options.function);
    if (!spec) throw Error("unknown function " + quoteBounded(options.function) + " (specaa list shows them)");
    const EvalInputs inputs = readEvalInputs(options.inputPath, *spec, formatOf(options.precision), precisionName(options.precision), kMaxEvalInputs);

    if (options.language == Language::Wgsl && options.precision == Precision::Relaxed) {
        throw Error("--precision relaxed: WGSL has no relaxed precision (fp32 or fp16)");
    }
    // The products' form the gate allows, as conform sets it: WGSL takes the errors with fma,
    // fused or not (either form); Slang drops precise (the direct form); glslang keeps it.
    model::gProductsForm = options.language == Language::Wgsl                                               ? model::ProductsForm::Either
                           : (options.language == Language::Hlsl && recipe.hlslCompiler == Compiler::Slang) ? model::ProductsForm::Direct
                                                                                                            : model::ProductsForm::ErrorFree;
    VulkanContext context({options.run.device, options.run.validation});
    if (options.precision == Precision::Fp16 && !context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16");
    if (options.language == Language::Wgsl && options.precision == Precision::Fp16 && !wgslHasShaderF16()) {
        throw Error("--precision fp16: the WGSL compiler's adapter lacks shader-f16");
    }
    const std::vector<float> deviceOutputs = evaluateOnDevice(context, *spec, options.language, options.precision, recipe, inputs.values);
    context.device().waitIdle();
    const auto messages = context.validationMessages();

    // Streamed: the results are written in chunks as they are judged, never held as one document.
    out << "{\n  \"specaa\": " << provenanceJson(recipe.tree.root()).dump() << ",\n  \"function\": " << nlohmann::json(spec->name)
        << ",\n  \"language\": \"" << languageName(options.language) << "\",\n  \"precision\": \"" << precisionName(options.precision)
        << "\",\n  \"device\": " << nlohmann::json(context.info().name) << ",\n  \"results\": [";
    const std::size_t stride = static_cast<std::size_t>(spec->inputStride());
    const int width = spec->resultWidth;
    constexpr std::size_t kChunk = 4096;
    std::vector<std::string> lines(kChunk);
    std::vector<char> passes(kChunk);
    bool allPassed = true;
    for (std::size_t chunkStart = 0; chunkStart < inputs.count; chunkStart += kChunk) {
        const std::size_t chunkCount = std::min(kChunk, inputs.count - chunkStart);
        parallelFor(chunkCount, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                const std::size_t i = chunkStart + k;
                const float* in = inputs.values.data() + i * stride;
                std::vector<double> inDouble(in, in + stride);
                std::vector<double> ideal(static_cast<std::size_t>(width));
                std::vector<AllowedRange> allowed(static_cast<std::size_t>(width));
                spec->evaluateDouble(inDouble.data(), ideal.data());
                evaluateAllowed(*spec, options.precision, in, allowed.data());
                const bool gated = allFinite(in, static_cast<int>(stride));
                bool passed = true;
                std::vector<nlohmann::json> device, model, bounds, nanAllowed;
                for (int j = 0; j < width; ++j) {
                    const float value = deviceOutputs[i * static_cast<std::size_t>(width) + static_cast<std::size_t>(j)];
                    device.push_back(jsonNumber(value));
                    model.push_back(jsonNumber(ideal[j]));
                    // An explicit array: a brace pair of two strings ("-Inf", "Inf") would be an object.
                    bounds.push_back(nlohmann::json::array({jsonNumber(allowed[j].lo), jsonNumber(allowed[j].hi)}));
                    nanAllowed.push_back(allowed[j].maybeNaN);
                    passed = passed && (!gated || allowed[j].contains(value));
                }
                nlohmann::json result = {{"output", shaped(*spec, device)},
                                         {"model", shaped(*spec, model)},
                                         {"allowed", shaped(*spec, bounds)},
                                         {"nanAllowed", shaped(*spec, nanAllowed)},
                                         {"gated", gated},
                                         {"pass", passed}};
                // What ran, where the file's numbers had to be rounded to the format.
                if (inputs.changed[i]) result["inputUsed"] = argumentsJson(*spec, in);
                lines[k] = result.dump();
                passes[k] = passed;
            }
        });
        for (std::size_t k = 0; k < chunkCount; ++k) {
            out << (chunkStart + k ? ",\n    " : "\n    ") << lines[k];
            allPassed = allPassed && passes[k];
        }
    }
    out << "\n  ],\n  \"validationMessages\": " << nlohmann::json(messages).dump() << "\n}\n";
    return (allPassed && messages.empty()) ? 0 : 1;
}

} // namespace specaa
