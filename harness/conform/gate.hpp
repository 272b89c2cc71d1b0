// The gate: what each precision's model allows for one output, and the tally of one case (a
// function in one language, precision and mode) against it. Shared by the compute cases
// (conform.cpp), the fragment pass (fragment_check.cpp) and eval.
#pragma once

#include "gpu/compiler.hpp"
#include "catalogue/functions.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace specaa {

// What the format allows for one output: [lo, hi], and NaN when maybeNaN.
struct AllowedRange {
    double lo = 0.0;
    double hi = 0.0;
    bool maybeNaN = false;
    bool reachedInfinity = false; // an operand or intermediate may be +-Inf
    template <class I> static AllowedRange of(const I& interval) { return {interval.lo, interval.hi, interval.maybeNaN, interval.reachedInfinity}; }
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
    std::string kind = "compute"; // "compute", "fragment" or "quad" (the compute forms)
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

// The CPU types of one precision: the format evaluation and the interval, with the registry's
// evaluators for them.
template <class CpuType, class AllowedType, auto EvaluateCpu, auto EvaluateAllowed> struct PrecisionTypesOf {
    using Cpu = CpuType;
    using Allowed = AllowedType;
    static void evaluate(const FunctionSpec& spec, const Cpu* in, Cpu* out) { (spec.*EvaluateCpu)(in, out); }
    static void evaluate(const FunctionSpec& spec, const Allowed* in, Allowed* out) { (spec.*EvaluateAllowed)(in, out); }
    static double toDouble(Cpu value) { return static_cast<double>(value); }
};
template <Precision P> struct PrecisionTypes;
template <> struct PrecisionTypes<Precision::Fp32>
    : PrecisionTypesOf<float, Interval32, &FunctionSpec::evaluateFloat, &FunctionSpec::evaluateInterval32> {};
template <> struct PrecisionTypes<Precision::Fp16>
    : PrecisionTypesOf<Half, Interval16, &FunctionSpec::evaluateHalf, &FunctionSpec::evaluateInterval16> {};
// Relaxed: binary16 arithmetic on the CPU, the narrower relaxed range for the gate.
template <> struct PrecisionTypes<Precision::Relaxed>
    : PrecisionTypesOf<Half, IntervalRelaxed, &FunctionSpec::evaluateHalf, &FunctionSpec::evaluateIntervalRelaxed> {};

// "fp32", "fp16", "fp32/preserve", ... or "fragment": the variant column of the reports.
[[nodiscard]] std::string variantName(const CaseResult& result);

// One input's evidence for recordOutput.
struct OutputCheck {
    std::uint64_t inputIndex = 0;
    const std::string* label = nullptr; // extreme case name, or nullptr
    const float* inputs = nullptr;
    int inputCount = 0;
    const float* outputs = nullptr; // the device's
    const double* ideal = nullptr;  // double model
    const double* cpu = nullptr;    // the model in the target format on the CPU
    const AllowedRange* allowed = nullptr;
    int outputCount = 0;
    bool gated = false;         // the interval applies (finite operands throughout, or SignedZeroInfNanPreserve)
    bool inContract = false;    // the result must also be finite, for every conforming implementation
    bool denormalInput = false; // some argument is denormal in the format: left out of the error figures
};

// Every result the format of `precision` allows for one input (inputStride() values, already in
// that format): the interval gate for a single evaluation.
void evaluateAllowed(const FunctionSpec& spec, Precision precision, const float* input, AllowedRange* out);

// Tallies one output against the gate; shared by the compute and fragment passes. Returns pass.
bool recordOutput(CaseResult& result, const OutputCheck& check);

} // namespace specaa
