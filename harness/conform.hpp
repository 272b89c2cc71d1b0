// specaa conform: every header function, in each language, against the model's interval gate.
#pragma once

#include "compiler.hpp"
#include "functions.hpp"
#include "vulkan_context.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa {

struct RunOptions {
    std::string device;
    bool validation = false;
    // Decorate the wrappers' arithmetic NoContraction: no rearrangement beyond what the interval
    // models (Vulkan otherwise allows associativity and distributivity rewrites).
    bool precise = false;
    std::filesystem::path shaderRoot; // holds glsl/ and hlsl/
    Compiler hlslCompiler = Compiler::Glslang; // --compiler: glslang or Slang for the HLSL wrappers
};

struct ConformOptions {
    RunOptions run;
    std::uint64_t randomCount = 1ULL << 20; // random inputs per function in fp32, on top of the extreme cases (see randomInputsOf)
    std::uint64_t seed = 1;
    std::vector<std::string> functions;      // empty: all
    std::vector<Language> languages{Language::Glsl, Language::Hlsl};
    std::vector<Precision> precisions{Precision::Fp32, Precision::Fp16, Precision::Relaxed};
    // Also run each wrapper with SignedZeroInfNanPreserve, where non-finite inputs are gated too
    // (on the extreme cases plus randomCount / 16 random inputs).
    bool preserveNanInf = true;
    bool fragment = true;                    // also run the fragment-form pass
};

// Random inputs one run takes: randomCount in fp32, a quarter in fp16, a sixteenth in relaxed
// precision and with SignedZeroInfNanPreserve (each the start of the function's one stream).
[[nodiscard]] std::uint64_t randomInputsOf(std::uint64_t randomCount, Precision precision, bool preserve);

// What the format allows for one output: [lo, hi], and NaN when maybeNaN.
struct AllowedRange {
    double lo = 0.0;
    double hi = 0.0;
    bool maybeNaN = false;
    bool reachedInfinity = false; // an operand or intermediate may be +-Inf
    template <class I> static AllowedRange of(const I& interval)
    {
        return {interval.lo, interval.hi, interval.maybeNaN, interval.reachedInfinity};
    }
    [[nodiscard]] bool contains(double value) const { return std::isnan(value) ? maybeNaN : (lo <= value && value <= hi); }
};

// One named extreme case's outcome, for the report.
struct ExtremeOutcome {
    std::string label;
    bool gated = false;
    bool passed = true;
    std::vector<float> outputs;
};

// A GPU result outside its allowed interval, with everything needed to reproduce it.
struct Failure {
    std::uint64_t inputIndex = 0;
    std::string label; // the extreme case's name, empty for random inputs
    std::vector<float> inputs;
    std::vector<float> outputs;
    std::vector<double> ideal;
    std::vector<AllowedRange> allowed;
    std::string reason; // why it failed, one phrase
};

struct CaseResult {
    std::string function;
    Language language = Language::Glsl;
    Precision precision = Precision::Fp32;
    bool preserveNanInf = false;  // ran with SignedZeroInfNanPreserve
    bool unsupported = false;     // the device lacks what the case needs; it did not run
    std::string kind = "compute"; // "compute" or "fragment"
    std::uint64_t inputs = 0;
    std::uint64_t extremeInputs = 0;
    std::uint64_t gatedInputs = 0;      // all-finite inputs, where the interval gate applies
    std::uint64_t inContractInputs = 0; // inputs inside the documented contract: the result must be finite
    std::uint64_t failures = 0;
    // Error figures over gated inputs with finite results, ULPs of the target format (leaving out
    // denormal inputs and denormal results, where flushing is allowed):
    double maxUlp = 0.0; // device against the ideal (double) value
    double maxAbsError = 0.0;
    double algorithmMaxUlp = 0.0; // the CPU evaluation of the same op sequence in the format against the ideal
    double algorithmMaxAbs = 0.0;
    double deviceMaxUlp = 0.0; // the device against that CPU evaluation
    double deviceMaxAbs = 0.0;
    std::vector<Failure> firstFailures; // at most kMaxLoggedFailures
    std::vector<ExtremeOutcome> extremes;
};

inline constexpr std::size_t kMaxLoggedFailures = 4;

struct ConformReport {
    DeviceInfo device;
    std::uint64_t seed = 0;
    std::uint64_t randomCount = 0;
    std::vector<CaseResult> results;
    std::vector<std::string> validationMessages;
    bool validationEnabled = false;
    bool precise = false;
    double compileSeconds = 0.0;
    double totalSeconds = 0.0;
    [[nodiscard]] bool passed() const;
};

// "fp32", "fp16", "fp32/preserve", ... or "fragment": the variant column of the reports.
[[nodiscard]] std::string variantName(const CaseResult& result);

[[nodiscard]] std::filesystem::path headerDirectory(const RunOptions& options, Language language);
// Compiles the compute wrapper of `spec` for `language` and `precision` from the shipped headers.
[[nodiscard]] std::vector<std::uint32_t> compileComputeWrapper(const FunctionSpec& spec, Language language, Precision precision,
                                                               const RunOptions& options, bool preserveNanInf = false);

// One input's evidence for recordOutput.
struct OutputCheck {
    std::uint64_t inputIndex = 0;
    const std::string* label = nullptr; // extreme case name, or nullptr
    const float* inputs = nullptr;
    int inputCount = 0;
    const float* outputs = nullptr;  // the device's
    const double* ideal = nullptr;   // double model
    const double* cpu = nullptr;     // the model in the target format on the CPU
    const AllowedRange* allowed = nullptr;
    int outputCount = 0;
    bool gated = false;      // the interval applies (finite operands throughout, or SignedZeroInfNanPreserve)
    bool inContract = false; // the result must also be finite, for every conforming implementation
    bool denormalInput = false; // some argument is denormal in the format: left out of the error figures
};

// Every result the format of `precision` allows for one input (inputStride() values, already in
// that format): the interval gate for a single evaluation.
void evaluateAllowed(const FunctionSpec& spec, Precision precision, const float* input, AllowedRange* out);

// Tallies one output against the gate; shared by the compute and fragment passes. Returns pass.
bool recordOutput(CaseResult& result, const OutputCheck& check);

[[nodiscard]] ConformReport runConform(const ConformOptions& options);

// Terminal table, CTS-style failure log and JSON report.
void printReport(const ConformReport& report, std::ostream& out);
void writeJsonReport(const ConformReport& report, const std::filesystem::path& path);
void writeJunitReport(const ConformReport& report, const std::filesystem::path& path);

} // namespace specaa
