// specaa conform: every header function, in each language, against the model's interval gate.
#pragma once

#include "compiler.hpp"
#include "functions.hpp"
#include "vulkan_context.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa {

struct RunOptions {
    std::string device;
    bool validation = false;
    std::filesystem::path shaderRoot; // holds glsl/ and hlsl/
};

struct ConformOptions {
    RunOptions run;
    std::uint64_t randomCount = 1ULL << 20; // random inputs per function, on top of the extreme cases
    std::uint64_t seed = 1;
    std::vector<std::string> functions;      // empty: all
    std::vector<Language> languages{Language::Glsl, Language::Hlsl};
    bool fragment = true;                    // also run the fragment-form pass
};

// A GPU result outside its allowed interval, with everything needed to reproduce it.
struct Failure {
    std::uint64_t inputIndex = 0;
    std::string label; // the extreme case's name, empty for random inputs
    std::vector<float> inputs;
    std::vector<float> outputs;
    std::vector<double> ideal;
    std::vector<Interval32> allowed;
};

struct CaseResult {
    std::string function;
    Language language = Language::Glsl;
    std::string kind = "compute"; // "compute" or "fragment"
    std::uint64_t inputs = 0;
    std::uint64_t extremeInputs = 0;
    std::uint64_t gatedInputs = 0; // all-finite inputs, where the interval gate applies
    std::uint64_t failures = 0;
    double maxUlp = 0.0;        // against the ideal (double) value, gated inputs with finite results
    double maxAbsError = 0.0;
    std::vector<Failure> firstFailures; // at most kMaxLoggedFailures
};

inline constexpr std::size_t kMaxLoggedFailures = 4;

struct ConformReport {
    DeviceInfo device;
    std::uint64_t seed = 0;
    std::uint64_t randomCount = 0;
    std::vector<CaseResult> results;
    std::vector<std::string> validationMessages;
    bool validationEnabled = false;
    double compileSeconds = 0.0;
    double totalSeconds = 0.0;
    [[nodiscard]] bool passed() const;
};

[[nodiscard]] std::filesystem::path headerDirectory(const RunOptions& options, Language language);
// Compiles the compute wrapper of `spec` for `language` from the shipped headers.
[[nodiscard]] std::vector<std::uint32_t> compileComputeWrapper(const FunctionSpec& spec, Language language, const RunOptions& options);

// Tallies one output against the gate; shared by the compute and fragment passes.
void recordOutput(CaseResult& result, std::uint64_t inputIndex, const std::string& label, const float* inputs, int inputCount,
                  const float* outputs, const double* ideal, const Interval32* allowed, int outputCount, bool gated);

[[nodiscard]] ConformReport runConform(const ConformOptions& options);

// Terminal table, CTS-style failure log and JSON report.
void printReport(const ConformReport& report, std::ostream& out);
void writeJsonReport(const ConformReport& report, const std::filesystem::path& path);

} // namespace specaa
