#include "eval.hpp"

#include "error.hpp"
#include "inputs.hpp"
#include "wrapper.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace specaa {

namespace {

// Numbers, or the strings "NaN", "Inf", "-Inf" (JSON has no literal for them).
float parseNumber(const nlohmann::json& value, const std::string& where)
{
    if (value.is_number()) return value.get<float>();
    if (value.is_string()) {
        const std::string text = value.get<std::string>();
        if (text == "NaN" || text == "nan") return std::numeric_limits<float>::quiet_NaN();
        if (text == "Inf" || text == "inf" || text == "+Inf") return std::numeric_limits<float>::infinity();
        if (text == "-Inf" || text == "-inf") return -std::numeric_limits<float>::infinity();
    }
    throw Error(where + ": expected a number (or \"NaN\", \"Inf\", \"-Inf\"), got " + value.dump());
}

nlohmann::json jsonNumber(double value)
{
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    return value;
}

nlohmann::json shaped(const FunctionSpec& spec, const std::vector<nlohmann::json>& values)
{
    if (spec.resultWidth == 1) return values[0];
    if (spec.resultIsMatrix) return nlohmann::json::array({{values[0], values[1]}, {values[2], values[3]}});
    return nlohmann::json(values);
}

} // namespace

std::vector<float> evaluateOnDevice(const VulkanContext& context, const FunctionSpec& spec, Language language, Precision precision,
                                    const RunOptions& options, const std::vector<float>& inputs)
{
    const auto stride = static_cast<std::size_t>(spec.inputStride());
    const std::size_t count = inputs.size() / stride;
    constexpr std::size_t kMaxInputs = std::size_t{65535} * kWorkgroupSize; // one dispatch, the guaranteed group count
    if (count > kMaxInputs) throw Error("at most " + std::to_string(kMaxInputs) + " inputs per evaluation (use specaa conform for more)");
    ComputePipeline pipeline = context.createComputePipeline(compileComputeWrapper(spec, language, precision, options), 2);
    const std::size_t padded = std::max<std::size_t>(1, (count + kWorkgroupSize - 1) / kWorkgroupSize) * kWorkgroupSize;
    HostBuffer inputBuffer = context.createHostBuffer(padded * stride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    HostBuffer outputBuffer =
        context.createHostBuffer(padded * static_cast<std::size_t>(spec.resultWidth) * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    std::memset(inputBuffer.mapped, 0, inputBuffer.size);
    if (!inputs.empty()) std::memcpy(inputBuffer.mapped, inputs.data(), inputs.size() * sizeof(float));
    if (count > 0) {
        VulkanContext::Submission submission(context);
        submission.dispatch(pipeline, {&inputBuffer, &outputBuffer}, static_cast<std::uint32_t>(padded / kWorkgroupSize));
        submission.submit();
        submission.wait();
    }
    const auto* outputs = static_cast<const float*>(outputBuffer.mapped);
    return {outputs, outputs + count * static_cast<std::size_t>(spec.resultWidth)};
}

int runEval(const EvalOptions& options, std::ostream& out)
{
    const FunctionSpec* spec = findFunction(options.function);
    if (!spec) throw Error("unknown function '" + options.function + "' (specaa list shows them)");
    std::ifstream file(options.inputPath);
    if (!file) throw Error("--input: cannot open " + options.inputPath.string());
    nlohmann::json document;
    try {
        document = nlohmann::json::parse(file);
    } catch (const nlohmann::json::parse_error& e) {
        throw Error("--input " + options.inputPath.string() + ": invalid JSON: " + e.what());
    }
    if (!document.is_array()) throw Error("--input: expected an array of inputs, each an array of " + std::to_string(spec->args.size()) + " arguments");

    const int stride = spec->inputStride();
    const std::size_t count = document.size();
    std::vector<float> inputs;
    for (std::size_t i = 0; i < count; ++i) {
        const nlohmann::json& input = document[i];
        const std::string where = "input " + std::to_string(i);
        if (!input.is_array() || input.size() != spec->args.size()) {
            throw Error(where + ": expected " + std::to_string(spec->args.size()) + " arguments for " + spec->name);
        }
        for (std::size_t a = 0; a < spec->args.size(); ++a) {
            const ArgSpec& arg = spec->args[a];
            const std::string argWhere = where + ", argument " + arg.name;
            if (arg.width == 1) {
                inputs.push_back(parseNumber(input[a], argWhere));
                continue;
            }
            if (!input[a].is_array() || input[a].size() != static_cast<std::size_t>(arg.width)) {
                throw Error(argWhere + ": expected an array of " + std::to_string(arg.width) + " numbers");
            }
            for (const auto& component : input[a]) inputs.push_back(parseNumber(component, argWhere));
        }
    }

    const bool half = options.precision != Precision::Fp32; // gated against binary16
    if (half) {
        for (float& value : inputs) value = Half::round(value); // the target format first, as conform does
    }
    VulkanContext context({options.run.device, options.run.validation});
    if (options.precision == Precision::Fp16 && !context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16");
    const std::vector<float> deviceOutputs = evaluateOnDevice(context, *spec, options.language, options.precision, options.run, inputs);
    context.device().waitIdle();

    const float* outputs = deviceOutputs.data();
    nlohmann::json result = nlohmann::json::array();
    bool allPassed = true;
    const int width = spec->resultWidth;
    for (std::size_t i = 0; i < count; ++i) {
        const float* in = inputs.data() + i * stride;
        std::vector<double> inDouble(in, in + stride);
        std::vector<double> ideal(width);
        std::vector<AllowedRange> allowed(width);
        spec->evaluateDouble(inDouble.data(), ideal.data());
        evaluateAllowed(*spec, options.precision, in, allowed.data());
        const bool gated = allFinite(in, stride);
        bool passed = true;
        std::vector<nlohmann::json> device, model, bounds;
        for (int j = 0; j < width; ++j) {
            const float value = outputs[i * width + j];
            device.push_back(jsonNumber(value));
            model.push_back(jsonNumber(ideal[j]));
            bounds.push_back({jsonNumber(allowed[j].lo), jsonNumber(allowed[j].hi)});
            passed = passed && (!gated || allowed[j].contains(value));
        }
        allPassed = allPassed && passed;
        result.push_back({{"output", shaped(*spec, device)},
                          {"model", shaped(*spec, model)},
                          {"allowed", shaped(*spec, bounds)},
                          {"gated", gated},
                          {"pass", passed}});
    }
    const auto messages = context.validationMessages();
    nlohmann::json report = {{"function", spec->name},
                             {"language", languageName(options.language)},
                             {"precision", precisionName(options.precision)},
                             {"device", context.info().name},
                             {"results", result},
                             {"validationMessages", messages}};
    out << report.dump(2) << "\n";
    return (allPassed && messages.empty()) ? 0 : 1;
}

} // namespace specaa
