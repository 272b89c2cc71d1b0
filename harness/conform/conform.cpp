#include "conform/conform.hpp"

#include "common/error.hpp"
#include "conform/fragment_check.hpp"
#include "conform/quad_check.hpp"
#include "catalogue/inputs.hpp"
#include "common/parallel.hpp"
#include "common/progress.hpp"
#include "catalogue/wrapper.hpp"
#include "gpu/spirv.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <map>
#include <mutex>
#include <tuple>

namespace specaa {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Inputs per submission: bounds host memory and lets the CPU model run while the device works on
// the same chunk.
constexpr std::uint64_t kChunkInputs = 1ULL << 18;

using PipelineKey = std::tuple<Language, Precision, bool>; // bool: SignedZeroInfNanPreserve

struct CompiledFunction {
    const FunctionSpec* spec = nullptr;
    std::map<PipelineKey, ComputePipeline> pipelines;
};

float roundToFormat(float value, Precision precision)
{
    return precision == Precision::Fp32 ? value : Half::round(value); // relaxed inputs may be narrowed too
}

// Adds a partial tally of later inputs to `total`.
void mergeInto(CaseResult& total, CaseResult& part)
{
    total.inputs += part.inputs;
    total.gatedInputs += part.gatedInputs;
    total.inContractInputs += part.inContractInputs;
    total.failures += part.failures;
    total.maxUlp = std::max(total.maxUlp, part.maxUlp);
    total.maxAbsError = std::max(total.maxAbsError, part.maxAbsError);
    total.algorithmMaxUlp = std::max(total.algorithmMaxUlp, part.algorithmMaxUlp);
    total.algorithmMaxAbs = std::max(total.algorithmMaxAbs, part.algorithmMaxAbs);
    total.deviceMaxUlp = std::max(total.deviceMaxUlp, part.deviceMaxUlp);
    total.deviceMaxAbs = std::max(total.deviceMaxAbs, part.deviceMaxAbs);
    for (Failure& failure : part.firstFailures) {
        if (total.firstFailures.size() < kMaxLoggedFailures) total.firstFailures.push_back(std::move(failure));
    }
    for (ExtremeOutcome& outcome : part.extremes) total.extremes.push_back(std::move(outcome));
}

// Runs every chunk of one function in one precision on both languages.
// The random inputs of one function, generated once and shared by its precisions and variants
// when they fit in memory (the default 2^20 does); larger runs generate each chunk as they go.
struct RandomInputCache {
    static constexpr std::uint64_t kMaxCachedFloats = std::uint64_t{1} << 25; // 128 MiB
    std::vector<float> values;

    void fill(const FunctionSpec& spec, std::uint64_t seed, std::uint64_t first, std::uint64_t count, float* out)
    {
        const std::uint64_t stride = static_cast<std::uint64_t>(spec.inputStride());
        if (first + count <= values.size() / stride) {
            std::copy(values.begin() + static_cast<std::ptrdiff_t>(first * stride),
                      values.begin() + static_cast<std::ptrdiff_t>((first + count) * stride), out);
            return;
        }
        randomInputs(spec, seed, first, count, out);
    }
    void prepare(const FunctionSpec& spec, std::uint64_t seed, std::uint64_t count)
    {
        const std::uint64_t floats = count * static_cast<std::uint64_t>(spec.inputStride());
        values.clear();
        if (floats > kMaxCachedFloats) return;
        values.resize(floats);
        randomInputs(spec, seed, 0, count, values.data());
    }
};

// The model's verdicts on the first inputs of a run (extremes, then the start of the random
// stream), kept for the SignedZeroInfNanPreserve run of the same precision, whose inputs are a
// prefix of them: only the gating differs, so the model need not run twice.
struct ModelCache {
    std::uint64_t count = 0;
    std::vector<double> ideal, cpu;
    std::vector<AllowedRange> allowed;
    std::vector<char> finiteThroughout, contract, denormal;
};

} // namespace

std::uint64_t randomInputsOf(std::uint64_t randomCount, Precision precision, bool preserve)
{
    if (preserve || precision == Precision::Relaxed) return randomCount / 16;
    return precision == Precision::Fp16 ? randomCount / 4 : randomCount;
}

namespace {

template <Precision P> void runFunction(const VulkanContext& context, const CompiledFunction& function, const ConformOptions& options, bool preserve,
                                        RandomInputCache& cache, ModelCache& modelCache, Progress& progress, std::vector<CaseResult>& out)
{
    using Types = PrecisionTypes<P>;
    const FunctionSpec& spec = *function.spec;
    const FloatFormat& format = formatOf(P);
    const int stride = spec.inputStride();
    const int width = spec.resultWidth;
    std::vector<ExtremeCase> extremes = extremeCases(spec);
    for (ExtremeCase& c : extremes) {
        for (float& v : c.values) v = roundToFormat(v, P);
    }
    // The preserve-mode and relaxed-precision runs take a sixteenth of the random inputs, the fp16
    // run a quarter (the start of the same stream, rounded to binary16): what keeps the default
    // run of every function in its time budget on two cores, where the CPU model dominates.
    const std::uint64_t total = extremes.size() + randomInputsOf(options.randomCount, P, preserve);

    std::map<Language, CaseResult> results;
    for (Language language : options.languages) {
        CaseResult& r = results[language];
        r.function = spec.name;
        r.language = language;
        r.precision = P;
        r.preserveNanInf = preserve;
        r.extremeInputs = extremes.size();
    }

    const std::uint64_t chunkCapacity = std::min(kChunkInputs, total);
    const std::uint64_t paddedCapacity = (chunkCapacity + kWorkgroupSize - 1) / kWorkgroupSize * kWorkgroupSize;
    HostBuffer inputBuffer = context.createHostBuffer(paddedCapacity * stride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    std::map<Language, HostBuffer> outputBuffers;
    for (Language language : options.languages) {
        outputBuffers[language] = context.createHostBuffer(paddedCapacity * width * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    }
    std::vector<float> inputs(paddedCapacity * stride, 0.0F);
    std::vector<double> ideal(chunkCapacity * width);
    std::vector<double> cpu(chunkCapacity * width);
    std::vector<AllowedRange> allowed(chunkCapacity * width);
    std::vector<char> gated(chunkCapacity), contract(chunkCapacity), denormal(chunkCapacity), finite(chunkCapacity);

    for (std::uint64_t chunkStart = 0; chunkStart < total; chunkStart += chunkCapacity) {
        const std::uint64_t chunkCount = std::min(chunkCapacity, total - chunkStart);
        // Extreme cases come first, then the random stream, all rounded to the target format.
        std::uint64_t filled = 0;
        for (; chunkStart + filled < extremes.size() && filled < chunkCount; ++filled) {
            const auto& values = extremes[chunkStart + filled].values;
            std::copy(values.begin(), values.end(), inputs.begin() + static_cast<std::ptrdiff_t>(filled * stride));
        }
        if (filled < chunkCount) {
            const std::uint64_t randomFirst = chunkStart + filled - extremes.size();
            float* randomStart = inputs.data() + filled * stride;
            cache.fill(spec, options.seed, randomFirst, chunkCount - filled, randomStart);
            if (P != Precision::Fp32) {
                for (std::uint64_t k = 0; k < (chunkCount - filled) * stride; ++k) randomStart[k] = roundToFormat(randomStart[k], P);
            }
        }
        std::memcpy(inputBuffer.mapped, inputs.data(), paddedCapacity * stride * sizeof(float));

        VulkanContext::Submission submission(context);
        const auto groups = static_cast<std::uint32_t>((chunkCount + kWorkgroupSize - 1) / kWorkgroupSize);
        for (Language language : options.languages) {
            submission.dispatch(function.pipelines.at({language, P, preserve}), {&inputBuffer, &outputBuffers.at(language)}, groups);
        }
        submission.submit();

        // The model, while the device runs: ideal, CPU format evaluation and interval (or the
        // verdicts of the run without SignedZeroInfNanPreserve on the same inputs).
        const bool fromCache = preserve && chunkStart == 0 && chunkCount <= modelCache.count;
        if (fromCache) {
            std::copy_n(modelCache.ideal.begin(), chunkCount * width, ideal.begin());
            std::copy_n(modelCache.cpu.begin(), chunkCount * width, cpu.begin());
            std::copy_n(modelCache.allowed.begin(), chunkCount * width, allowed.begin());
            std::copy_n(modelCache.finiteThroughout.begin(), chunkCount, finite.begin());
            std::copy_n(modelCache.contract.begin(), chunkCount, contract.begin());
            std::copy_n(modelCache.denormal.begin(), chunkCount, denormal.begin());
            std::fill_n(gated.begin(), chunkCount, char{1});
            if constexpr (P == Precision::Relaxed) {
                for (std::size_t i = 0; i < chunkCount; ++i) { // the relaxed-range exemption below
                    bool leftTheRange = false;
                    for (int j = 0; j < width; ++j) leftTheRange = leftTheRange || allowed[i * width + j].reachedInfinity;
                    if (leftTheRange && allFinite(inputs.data() + i * stride, stride)) gated[i] = 0;
                }
            }
        }
        if (!fromCache)
            parallelFor(chunkCount, [&](std::size_t begin, std::size_t end) {
                std::vector<double> inDouble(stride);
                std::vector<typename Types::Cpu> inCpu(stride), outCpu(width);
                std::vector<typename Types::Allowed> inAllowed(stride), outAllowed(width);
                for (std::size_t i = begin; i < end; ++i) {
                    const float* in = inputs.data() + i * stride;
                    for (int k = 0; k < stride; ++k) {
                        inDouble[k] = in[k];
                        inCpu[k] = typename Types::Cpu(in[k]);
                        inAllowed[k] = Types::Allowed::ofFormatValue(in[k]);
                    }
                    spec.evaluateDouble(inDouble.data(), ideal.data() + i * width);
                    Types::evaluate(spec, inCpu.data(), outCpu.data());
                    Types::evaluate(spec, inAllowed.data(), outAllowed.data());
                    for (int j = 0; j < width; ++j) {
                        cpu[i * width + j] = Types::toDouble(outCpu[j]);
                        allowed[i * width + j] = AllowedRange::of(outAllowed[j]);
                    }
                    // Without SignedZeroInfNanPreserve, NaN and Inf operands (inputs or intermediates) are
                    // undefined values: the gate applies only where none can occur. With it, they follow
                    // IEEE rules and everything is gated.
                    // Relaxed precision promises only the range (-2^14, 2^14): an operation run in fp32
                    // may give a finite value where the relaxed model overflows, so finite inputs whose
                    // model leaves that range are not gated, even with SignedZeroInfNanPreserve.
                    const bool inputsFinite = allFinite(in, stride);
                    bool finiteThroughout = inputsFinite;
                    bool leftTheRange = false;
                    for (int j = 0; j < width; ++j) {
                        const AllowedRange& range = allowed[i * width + j];
                        finiteThroughout = finiteThroughout && !range.maybeNaN && !range.reachedInfinity;
                        leftTheRange = leftTheRange || range.reachedInfinity;
                    }
                    finite[i] = finiteThroughout;
                    const bool relaxedOverflow = P == Precision::Relaxed && inputsFinite && leftTheRange;
                    gated[i] = (preserve && !relaxedOverflow) || finiteThroughout;
                    contract[i] = inContract(spec, in, format);
                    bool anyDenormal = false;
                    for (int k = 0; k < stride; ++k) anyDenormal = anyDenormal || format.isDenormal(in[k]);
                    denormal[i] = anyDenormal;
                }
            });
        if (!preserve && chunkStart == 0) {
            modelCache.count = chunkCount;
            modelCache.ideal.assign(ideal.begin(), ideal.begin() + static_cast<std::ptrdiff_t>(chunkCount * width));
            modelCache.cpu.assign(cpu.begin(), cpu.begin() + static_cast<std::ptrdiff_t>(chunkCount * width));
            modelCache.allowed.assign(allowed.begin(), allowed.begin() + static_cast<std::ptrdiff_t>(chunkCount * width));
            modelCache.finiteThroughout.assign(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(chunkCount));
            modelCache.contract.assign(contract.begin(), contract.begin() + static_cast<std::ptrdiff_t>(chunkCount));
            modelCache.denormal.assign(denormal.begin(), denormal.begin() + static_cast<std::ptrdiff_t>(chunkCount));
        }
        submission.wait();

        for (Language language : options.languages) {
            const auto* device = static_cast<const float*>(outputBuffers.at(language).mapped);
            // Tally on all cores: one partial result per contiguous range, merged in input order.
            std::mutex partsMutex;
            std::map<std::size_t, CaseResult> parts;
            parallelFor(chunkCount, [&](std::size_t begin, std::size_t end) {
                CaseResult part;
                part.precision = P;
                for (std::size_t i = begin; i < end; ++i) {
                    const std::uint64_t index = chunkStart + i;
                    const bool isExtreme = index < extremes.size();
                    OutputCheck check;
                    check.inputIndex = index;
                    check.label = isExtreme ? &extremes[index].label : nullptr;
                    check.inputs = inputs.data() + i * stride;
                    check.inputCount = stride;
                    check.outputs = device + i * width;
                    check.ideal = ideal.data() + i * width;
                    check.cpu = cpu.data() + i * width;
                    check.allowed = allowed.data() + i * width;
                    check.outputCount = width;
                    check.gated = gated[i] != 0;
                    check.inContract = contract[i] != 0;
                    check.denormalInput = denormal[i] != 0;
                    const bool passed = recordOutput(part, check);
                    if (isExtreme) part.extremes.push_back({extremes[index].label, check.gated, passed, {check.outputs, check.outputs + width}});
                }
                std::lock_guard lock(partsMutex);
                parts.emplace(begin, std::move(part));
            });
            for (auto& [begin, part] : parts) mergeInto(results[language], part);
        }
        progress.advance(chunkCount);
    }
    for (Language language : options.languages) {
        out.push_back(std::move(results[language]));
        progress.stepDone();
    }
}

// Adds one compiled module to the report's record of its pass and language.
void recordModule(std::vector<CompiledModules>& records, const std::string& pass, Language language, const std::vector<std::uint32_t>& spirv)
{
    const std::string generator = spirv::generatorName(spirv);
    auto record = std::find_if(records.begin(), records.end(),
                               [&](const CompiledModules& r) { return r.pass == pass && r.language == language && r.generator == generator; });
    if (record == records.end()) record = records.insert(records.end(), CompiledModules{pass, language, generator});
    ++record->modules;
    if (spirv::noContractionCount(spirv) > 0) ++record->withNoContraction;
}

} // namespace

bool ConformReport::passed() const
{
    if (!validationMessages.empty()) return false;
    return std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.failures == 0; });
}

namespace {

ConformReport runConformOnce(const ConformOptions& options, const CompileRecipe& recipe)
{
    const auto start = Clock::now();
    const std::vector<const FunctionSpec*> selected = selectFunctions(options.functions);

    // The HLSL prelude compiles the error-free products to the direct form under Slang (which
    // drops precise): the model follows, for both forms where GLSL (glslang) runs beside it.
    {
        const bool slang = recipe.hlslCompiler == Compiler::Slang &&
                           std::find(options.languages.begin(), options.languages.end(), Language::Hlsl) != options.languages.end();
        const bool glsl = std::find(options.languages.begin(), options.languages.end(), Language::Glsl) != options.languages.end();
        // WGSL takes the products' errors with fma, which Vulkan need not fuse: error-free where it
        // is, direct where not (wgsl/specaa.wgsl), so its runs gate either form.
        const bool wgsl = std::find(options.languages.begin(), options.languages.end(), Language::Wgsl) != options.languages.end();
        model::gProductsForm = wgsl ? model::ProductsForm::Either
                                    : (!slang ? model::ProductsForm::ErrorFree : (glsl ? model::ProductsForm::Either : model::ProductsForm::Direct));
    }
    VulkanContext context({options.run.device, options.run.validation});
    const bool wantsHalf = std::find(options.precisions.begin(), options.precisions.end(), Precision::Fp16) != options.precisions.end();
    if (wantsHalf && !context.info().shaderFloat16) {
        throw Error("device " + context.info().name + " lacks shaderFloat16: rerun with --precision fp32");
    }
    ConformReport report;
    report.device = context.info();
    report.seed = options.seed;
    report.shaderRoot = recipe.tree.root();
    report.randomCount = options.randomCount;
    report.validationEnabled = options.run.validation;
    report.precise = recipe.precise;

    // The variants to run: each language and precision, with and without SignedZeroInfNanPreserve
    // where the device supports it (where not, the case is reported as unsupported).
    const DeviceInfo& device = context.info();
    auto preserveSupported = [&](Precision precision) {
        return precision == Precision::Fp16 ? device.signedZeroInfNanPreserve16 && device.signedZeroInfNanPreserve32
                                            : device.signedZeroInfNanPreserve32;
    };
    std::vector<PipelineKey> variants;
    for (Precision precision : options.precisions) {
        for (bool preserve : {false, true}) {
            if (preserve && !options.preserveNanInf) continue;
            for (Language language : options.languages) {
                // WGSL has no relaxed precision; its f16 forms need the WGSL compiler's adapter to
                // have shader-f16 (reported as unsupported where not).
                if (language == Language::Wgsl && precision == Precision::Relaxed) continue;
                const bool wgslWithoutF16 = language == Language::Wgsl && precision == Precision::Fp16 && !wgslHasShaderF16();
                if ((preserve && !preserveSupported(precision)) || wgslWithoutF16) {
                    for (const FunctionSpec* spec : selected) {
                        CaseResult r;
                        r.function = spec->name;
                        r.language = language;
                        r.precision = precision;
                        r.preserveNanInf = true;
                        r.unsupported = true;
                        report.results.push_back(r);
                    }
                    continue;
                }
                variants.emplace_back(language, precision, preserve);
            }
        }
    }

    // Compile every wrapper (glslang, then the driver) on all cores; pipeline creation included.
    std::vector<CompiledFunction> compiled(selected.size());
    {
        struct Job {
            std::size_t function;
            PipelineKey key;
        };
        std::vector<Job> work;
        for (std::size_t i = 0; i < selected.size(); ++i) {
            compiled[i].spec = selected[i];
            for (const PipelineKey& key : variants) {
                compiled[i].pipelines.emplace(key, ComputePipeline{});
                work.push_back({i, key});
            }
        }
        std::mutex mutex;
        runJobsOnAllCores(work.size(), [&](std::size_t w) {
            const Job& job = work[w];
            const auto [language, precision, preserve] = job.key;
            auto spirv = compileComputeWrapper(*selected[job.function], language, precision, recipe, preserve);
            ComputePipeline pipeline = context.createComputePipeline(spirv, 2);
            std::lock_guard lock(mutex);
            recordModule(report.compiledModules, "compute", language, spirv);
            compiled[job.function].pipelines[job.key] = std::move(pipeline);
        });
    }
    report.compileSeconds = secondsSince(start);

    std::vector<std::pair<Precision, bool>> runs; // languages run together on one input buffer
    for (const auto& [language, precision, preserve] : variants) {
        if (std::find(runs.begin(), runs.end(), std::pair{precision, preserve}) == runs.end()) runs.emplace_back(precision, preserve);
    }
    // What the run will check, for the progress line and the estimate of a long run.
    std::uint64_t plannedInputs = 0;
    for (const CompiledFunction& function : compiled) {
        const std::uint64_t extremes = extremeCases(*function.spec).size();
        for (const auto& [precision, preserve] : runs) plannedInputs += extremes + randomInputsOf(options.randomCount, precision, preserve);
    }
    const bool fragmentPass = options.fragment && options.functions.empty();
    std::uint64_t plannedFormCases = 0;
    for (Language language : options.languages) {
        plannedFormCases += fragmentCaseCount(options.skippedFragmentForms) + (language == Language::Wgsl ? 0 : quadCaseCount());
    }
    const std::uint64_t plannedCases = compiled.size() * variants.size() + (fragmentPass ? plannedFormCases : 0);
    Progress progress("conform", "inputs", plannedInputs, "cases", plannedCases);

    std::vector<CaseResult> computeResults;
    RandomInputCache cache;
    for (const CompiledFunction& function : compiled) {
        cache.prepare(*function.spec, options.seed, options.randomCount);
        ModelCache modelCache; // filled by a precision's run without preserve, read by the next with it
        for (const auto& [precision, preserve] : runs) {
            if (!preserve) modelCache.count = 0;
            ConformOptions runOptions = options;
            runOptions.languages.clear();
            for (const auto& [language, p, q] : variants) {
                if (p == precision && q == preserve) runOptions.languages.push_back(language);
            }
            switch (precision) {
            case Precision::Fp32:
                runFunction<Precision::Fp32>(context, function, runOptions, preserve, cache, modelCache, progress, computeResults);
                break;
            case Precision::Fp16:
                runFunction<Precision::Fp16>(context, function, runOptions, preserve, cache, modelCache, progress, computeResults);
                break;
            case Precision::Relaxed:
                runFunction<Precision::Relaxed>(context, function, runOptions, preserve, cache, modelCache, progress, computeResults);
                break;
            }
        }
    }
    // Report by variant, then in registry order, as the runs were grouped by function.
    std::stable_sort(computeResults.begin(), computeResults.end(), [](const CaseResult& a, const CaseResult& b) {
        return std::pair{a.preserveNanInf, a.precision} < std::pair{b.preserveNanInf, b.precision};
    });
    for (CaseResult& r : computeResults) report.results.push_back(std::move(r));

    if (fragmentPass) {
        for (Language language : options.languages) {
            FragmentPass pass = runFragmentCheck(context, recipe, language, options.skippedFragmentForms);
            recordModule(report.compiledModules, "fragment", language, pass.fragmentModule);
            for (CaseResult& r : pass.cases) {
                report.results.push_back(std::move(r));
                progress.stepDone();
            }
        }
        // The compute forms go with the fragment forms: both are the filters fed by quad differences.
        // WGSL has none (its compute stage has no derivatives and no quad operations in core WGSL).
        for (Language language : options.languages) {
            if (language == Language::Wgsl) continue;
            QuadPass pass = runQuadCheck(context, recipe, language);
            recordModule(report.compiledModules, "quad", language, pass.computeModule);
            for (CaseResult& r : pass.cases) {
                report.results.push_back(std::move(r));
                progress.stepDone();
            }
        }
    }
    progress.finish();
    context.device().waitIdle();
    report.validationMessages = context.validationMessages();
    report.totalSeconds = secondsSince(start);
    return report;
}

} // namespace

ConformReport runConform(const ConformOptions& options, const CompileRecipe& recipe)
{
    // WGSL's error-free products are gated against either form (its fma need not fuse), GLSL's and
    // HLSL's against their own: with WGSL beside them, WGSL runs on its own so that the model's
    // products form (a process-wide setting) never loosens the others' gate.
    const auto wgsl = std::find(options.languages.begin(), options.languages.end(), Language::Wgsl);
    if (wgsl == options.languages.end() || options.languages.size() == 1) return runConformOnce(options, recipe);
    ConformOptions others = options, wgslOnly = options;
    others.languages.erase(others.languages.begin() + (wgsl - options.languages.begin()));
    wgslOnly.languages = {Language::Wgsl};
    ConformReport report = runConformOnce(others, recipe);
    ConformReport wgslReport = runConformOnce(wgslOnly, recipe);
    for (CaseResult& r : wgslReport.results) report.results.push_back(std::move(r));
    for (std::string& m : wgslReport.validationMessages) report.validationMessages.push_back(std::move(m));
    for (CompiledModules& m : wgslReport.compiledModules) report.compiledModules.push_back(std::move(m));
    report.compileSeconds += wgslReport.compileSeconds;
    report.totalSeconds += wgslReport.totalSeconds;
    return report;
}

} // namespace specaa
