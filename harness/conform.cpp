#include "conform.hpp"

#include "error.hpp"
#include "fragment_check.hpp"
#include "inputs.hpp"
#include "parallel.hpp"
#include "wrapper.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <map>

namespace specaa {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Inputs per submission: bounds host memory (the interval results are 24 bytes a value) and lets
// the CPU model run while the device works on the same chunk.
constexpr std::uint64_t kChunkInputs = 1ULL << 18;

struct CompiledFunction {
    const FunctionSpec* spec = nullptr;
    std::map<Language, ComputePipeline> pipelines;
};

} // namespace

bool ConformReport::passed() const
{
    if (!validationMessages.empty()) return false;
    return std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.failures == 0; });
}

std::filesystem::path headerDirectory(const RunOptions& options, Language language)
{
    std::filesystem::path root = options.shaderRoot.empty() ? std::filesystem::path(SPECAA_SOURCE_DIR) : options.shaderRoot;
    std::filesystem::path dir = root / languageName(language);
    std::filesystem::path header = dir / (std::string("specaa.") + languageName(language));
    if (!std::filesystem::is_regular_file(header)) throw Error("shader header not found: " + header.string());
    return dir;
}

std::vector<std::uint32_t> compileComputeWrapper(const FunctionSpec& spec, Language language, const RunOptions& options)
{
    ShaderSource source;
    source.language = language;
    source.stage = Stage::Compute;
    source.text = computeWrapperSource(spec, language);
    source.name = "wrapper-" + spec.name + "." + languageName(language);
    source.includeDirs = {headerDirectory(options, language)};
    return compileToSpirv(source);
}

void recordOutput(CaseResult& result, std::uint64_t inputIndex, const std::string& label, const float* inputs, int inputCount,
                  const float* outputs, const double* ideal, const Interval32* allowed, int outputCount, bool gated)
{
    ++result.inputs;
    if (!gated) return; // non-finite inputs: only "it ran and came back" is required here
    ++result.gatedInputs;
    bool failed = false;
    for (int j = 0; j < outputCount; ++j) {
        const double gpu = outputs[j];
        if (!allowed[j].contains(gpu)) failed = true;
        if (std::isfinite(gpu) && std::isfinite(ideal[j])) {
            const double error = std::fabs(gpu - ideal[j]);
            result.maxAbsError = std::max(result.maxAbsError, error);
            result.maxUlp = std::max(result.maxUlp, error / kFloat32.ulp(ideal[j]));
        }
    }
    if (!failed) return;
    ++result.failures;
    if (result.firstFailures.size() >= kMaxLoggedFailures) return;
    Failure failure;
    failure.inputIndex = inputIndex;
    failure.label = label;
    failure.inputs.assign(inputs, inputs + inputCount);
    failure.outputs.assign(outputs, outputs + outputCount);
    failure.ideal.assign(ideal, ideal + outputCount);
    failure.allowed.assign(allowed, allowed + outputCount);
    result.firstFailures.push_back(std::move(failure));
}

ConformReport runConform(const ConformOptions& options)
{
    const auto start = Clock::now();
    std::vector<const FunctionSpec*> selected;
    if (options.functions.empty()) {
        for (const FunctionSpec& spec : functionRegistry()) selected.push_back(&spec);
    } else {
        for (const std::string& name : options.functions) {
            const FunctionSpec* spec = findFunction(name);
            if (!spec) throw Error("unknown function '" + name + "' (specaa list shows them)");
            selected.push_back(spec);
        }
    }
    for (Language language : options.languages) (void)headerDirectory(options.run, language); // fail early, clearly

    VulkanContext context({options.run.device, options.run.validation});
    ConformReport report;
    report.device = context.info();
    report.seed = options.seed;
    report.randomCount = options.randomCount;
    report.validationEnabled = options.run.validation;

    // Compile every wrapper (glslang, then the driver) on all cores; pipeline creation included.
    std::vector<CompiledFunction> compiled(selected.size());
    {
        std::vector<std::future<void>> jobs;
        for (std::size_t i = 0; i < selected.size(); ++i) {
            compiled[i].spec = selected[i];
            for (Language language : options.languages) compiled[i].pipelines.emplace(language, ComputePipeline{});
        }
        std::vector<std::pair<std::size_t, Language>> work;
        for (std::size_t i = 0; i < selected.size(); ++i) {
            for (Language language : options.languages) work.emplace_back(i, language);
        }
        std::atomic<std::size_t> next{0};
        std::mutex errorMutex;
        std::string firstError;
        auto worker = [&] {
            for (std::size_t w = next++; w < work.size(); w = next++) {
                auto [index, language] = work[w];
                try {
                    auto spirv = compileComputeWrapper(*selected[index], language, options.run);
                    ComputePipeline pipeline = context.createComputePipeline(spirv, 2);
                    std::lock_guard lock(errorMutex);
                    compiled[index].pipelines[language] = std::move(pipeline);
                } catch (const std::exception& e) {
                    std::lock_guard lock(errorMutex);
                    if (firstError.empty()) firstError = e.what();
                }
            }
        };
        for (unsigned t = 0; t < std::max(1U, std::thread::hardware_concurrency()); ++t) jobs.push_back(std::async(std::launch::async, worker));
        for (auto& job : jobs) job.get();
        if (!firstError.empty()) throw Error(firstError);
    }
    report.compileSeconds = secondsSince(start);

    for (CompiledFunction& function : compiled) {
        const FunctionSpec& spec = *function.spec;
        const int stride = spec.inputStride();
        const int width = spec.resultWidth;
        const std::vector<ExtremeCase> extremes = extremeCases(spec);
        const std::uint64_t total = extremes.size() + options.randomCount;

        std::map<Language, CaseResult> results;
        for (Language language : options.languages) {
            CaseResult& r = results[language];
            r.function = spec.name;
            r.language = language;
            r.extremeInputs = extremes.size();
        }

        const std::uint64_t chunkCapacity = std::min(kChunkInputs, total);
        const std::uint64_t paddedCapacity = (chunkCapacity + kWorkgroupSize - 1) / kWorkgroupSize * kWorkgroupSize;
        HostBuffer inputBuffer = context.createHostBuffer(paddedCapacity * stride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
        std::map<Language, HostBuffer> outputBuffers;
        for (Language language : options.languages) {
            outputBuffers[language] =
                context.createHostBuffer(paddedCapacity * width * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
        }
        std::vector<float> inputs(paddedCapacity * stride, 0.0F);
        std::vector<double> ideal(chunkCapacity * width);
        std::vector<Interval32> allowed(chunkCapacity * width);

        for (std::uint64_t chunkStart = 0; chunkStart < total; chunkStart += chunkCapacity) {
            const std::uint64_t chunkCount = std::min(chunkCapacity, total - chunkStart);
            // Extreme cases come first, then the random stream.
            std::uint64_t filled = 0;
            for (; chunkStart + filled < extremes.size() && filled < chunkCount; ++filled) {
                const auto& values = extremes[chunkStart + filled].values;
                std::copy(values.begin(), values.end(), inputs.begin() + static_cast<std::ptrdiff_t>(filled * stride));
            }
            if (filled < chunkCount) {
                const std::uint64_t randomFirst = chunkStart + filled - extremes.size();
                randomInputs(spec, options.seed, randomFirst, chunkCount - filled, inputs.data() + filled * stride);
            }
            std::memcpy(inputBuffer.mapped, inputs.data(), paddedCapacity * stride * sizeof(float));

            VulkanContext::Submission submission(context);
            const auto groups = static_cast<std::uint32_t>((chunkCount + kWorkgroupSize - 1) / kWorkgroupSize);
            for (Language language : options.languages) {
                submission.dispatch(function.pipelines.at(language), {&inputBuffer, &outputBuffers.at(language)}, groups);
            }
            submission.submit();

            parallelFor(chunkCount, [&](std::size_t begin, std::size_t end) {
                std::vector<Interval32> argumentIntervals(static_cast<std::size_t>(stride));
                for (std::size_t i = begin; i < end; ++i) {
                    const float* in = inputs.data() + i * stride;
                    double inDouble[32];
                    for (int k = 0; k < stride; ++k) {
                        inDouble[k] = in[k];
                        argumentIntervals[k] = Interval32(in[k]);
                    }
                    spec.evaluateDouble(inDouble, ideal.data() + i * width);
                    spec.evaluateInterval32(argumentIntervals.data(), allowed.data() + i * width);
                }
            });
            submission.wait();

            for (Language language : options.languages) {
                const auto* out = static_cast<const float*>(outputBuffers.at(language).mapped);
                CaseResult& r = results[language];
                for (std::uint64_t i = 0; i < chunkCount; ++i) {
                    const std::uint64_t index = chunkStart + i;
                    const float* in = inputs.data() + i * stride;
                    recordOutput(r, index, index < extremes.size() ? extremes[index].label : std::string(), in, stride,
                                 out + i * width, ideal.data() + i * width, allowed.data() + i * width, width,
                                 allFinite(in, stride));
                }
            }
        }
        for (Language language : options.languages) report.results.push_back(std::move(results[language]));
    }

    if (options.fragment && options.functions.empty()) {
        for (Language language : options.languages) {
            for (CaseResult& r : runFragmentCheck(context, options.run, language)) report.results.push_back(std::move(r));
        }
    }
    context.device().waitIdle();
    report.validationMessages = context.validationMessages();
    report.totalSeconds = secondsSince(start);
    return report;
}

} // namespace specaa
