#include "conform/gate.hpp"

#include <algorithm>

namespace specaa {

namespace {

template <Precision P> void evaluateAllowedAs(const FunctionSpec& spec, const float* input, AllowedRange* out)
{
    using Allowed = typename PrecisionTypes<P>::Allowed;
    std::vector<Allowed> in(static_cast<std::size_t>(spec.inputStride())), result(static_cast<std::size_t>(spec.resultWidth));
    for (std::size_t k = 0; k < in.size(); ++k) in[k] = Allowed::ofFormatValue(input[k]);
    PrecisionTypes<P>::evaluate(spec, in.data(), result.data());
    for (std::size_t j = 0; j < result.size(); ++j) out[j] = AllowedRange::of(result[j]);
}

} // namespace

void evaluateAllowed(const FunctionSpec& spec, Precision precision, const float* input, AllowedRange* out)
{
    switch (precision) {
    case Precision::Fp32:
        evaluateAllowedAs<Precision::Fp32>(spec, input, out);
        break;
    case Precision::Fp16:
        evaluateAllowedAs<Precision::Fp16>(spec, input, out);
        break;
    case Precision::Relaxed:
        evaluateAllowedAs<Precision::Relaxed>(spec, input, out);
        break;
    }
}

std::string variantName(const CaseResult& result)
{
    if (result.kind != "compute") return result.kind;
    return std::string(precisionName(result.precision)) + (result.preserveNanInf ? "/preserve" : "");
}

bool recordOutput(CaseResult& result, const OutputCheck& check)
{
    ++result.inputs;
    if (check.inContract) ++result.inContractInputs;
    const FloatFormat& format = formatOf(result.precision);
    bool outside = false;
    bool nonFinite = false;
    bool contractUnsafe = false; // some conforming implementation could overflow on an in-contract input
    for (int j = 0; j < check.outputCount; ++j) {
        if (!check.inContract) continue;
        if (!std::isfinite(check.outputs[j])) nonFinite = true;
        if (check.allowed[j].maybeNaN || check.allowed[j].reachedInfinity) contractUnsafe = true;
    }
    if (check.gated) ++result.gatedInputs;
    // Error figures leave out denormal inputs (a device may flush them, which the gate allows) and
    // count ULPs no finer than those of the smallest normal.
    for (int j = 0; j < check.outputCount && check.gated; ++j) {
        const double device = check.outputs[j];
        if (!check.allowed[j].contains(device)) outside = true;
        if (!std::isfinite(device) || !std::isfinite(check.ideal[j]) || !std::isfinite(check.cpu[j])) continue;
        // ULPs are counted in the normal range: at 0 (or below the smallest normal) the spacing of
        // the denormals would turn any flushed or cancelled result into astronomic figures.
        const double ulpFloor = format.minNormal();
        if (check.denormalInput) continue;
        const double referenceMagnitude = std::max(std::fabs(check.ideal[j]), ulpFloor);
        const double cpuMagnitude = std::max(std::fabs(check.cpu[j]), ulpFloor);
        const double ulpIdeal = format.ulp(referenceMagnitude);
        const double error = std::fabs(device - check.ideal[j]);
        result.maxAbsError = std::max(result.maxAbsError, error);
        result.maxUlp = std::max(result.maxUlp, error / ulpIdeal);
        const double algorithm = std::fabs(check.cpu[j] - check.ideal[j]);
        result.algorithmMaxAbs = std::max(result.algorithmMaxAbs, algorithm);
        result.algorithmMaxUlp = std::max(result.algorithmMaxUlp, algorithm / ulpIdeal);
        const double deviceError = std::fabs(device - check.cpu[j]);
        result.deviceMaxAbs = std::max(result.deviceMaxAbs, deviceError);
        result.deviceMaxUlp = std::max(result.deviceMaxUlp, deviceError / format.ulp(cpuMagnitude));
    }
    if (!outside && !nonFinite && !contractUnsafe) return true;
    ++result.failures;
    if (result.firstFailures.size() < kMaxLoggedFailures) {
        Failure failure;
        failure.inputIndex = check.inputIndex;
        failure.label = check.label ? *check.label : std::string();
        failure.inputs.assign(check.inputs, check.inputs + check.inputCount);
        failure.outputs.assign(check.outputs, check.outputs + check.outputCount);
        failure.ideal.assign(check.ideal, check.ideal + check.outputCount);
        failure.allowed.assign(check.allowed, check.allowed + check.outputCount);
        // The matrix GGX's gate assumes fp32 round to nearest in its error-free products
        // (interval.hpp, differenceOfProducts): say so where it fails.
        const bool assumesNearest = result.function.rfind("specaaGgxMatrix", 0) == 0;
        failure.reason = outside     ? (assumesNearest ? "outside the allowed interval (which assumes fp32 add/sub/mul round to nearest, "
                                                         "as the error-free products need: a device rounding toward zero fails here)"
                                                       : "outside the allowed interval")
                         : nonFinite ? "non-finite result for an in-contract input"
                                     : "in contract, yet the model admits Inf or NaN on the way (a contract error)";
        result.firstFailures.push_back(std::move(failure));
    }
    return false;
}

} // namespace specaa
