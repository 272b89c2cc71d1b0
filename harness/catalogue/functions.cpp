#include "catalogue/functions.hpp"

#include "common/error.hpp"
#include "specaa/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace specaa {

namespace {

// Template code for an Alpha2Matrix argument: 3 floats (xx, xy, yy) become a symmetric Mat2.
constexpr int kSymmetricMatrix = -3;
constexpr int storedWidth(int width) { return width == kSymmetricMatrix ? 3 : width; }

template <class T, int Width> auto loadArgument(const T* values)
{
    if constexpr (Width == kSymmetricMatrix)
        return model::Mat2<T>(model::Vec2<T>(values[0], values[1]), model::Vec2<T>(values[1], values[2]));
    else if constexpr (Width == 1)
        return values[0];
    else if constexpr (Width == 2)
        return model::Vec2<T>(values[0], values[1]);
    else
        return model::Vec3<T>(values[0], values[1], values[2]);
}

template <class T> void storeResult(const T& value, T* out) { out[0] = value; }
template <class T> void storeResult(const model::Vec2<T>& value, T* out)
{
    out[0] = value.x;
    out[1] = value.y;
}
template <class T> void storeResult(const model::Vec3<T>& value, T* out)
{
    out[0] = value.x;
    out[1] = value.y;
    out[2] = value.z;
}
template <class T> void storeResult(const model::Vec4<T>& value, T* out)
{
    out[0] = value.x;
    out[1] = value.y;
    out[2] = value.z;
    out[3] = value.w;
}
// Row-major entries (GLM indexes [column][row]); the wrappers write the same order.
template <class T> void storeResult(const model::Mat2<T>& value, T* out)
{
    out[0] = value[0][0];
    out[1] = value[1][0];
    out[2] = value[0][1];
    out[3] = value[1][1];
}

// Unpacks a flat argument array into the model function's typed arguments.
template <class Model, int... Widths> struct Adapter {
    template <class T> static void evaluate(const T* inputs, T* outputs) { call(inputs, outputs, std::make_index_sequence<sizeof...(Widths)>{}); }
    template <class T, std::size_t... Index> static void call(const T* inputs, T* outputs, std::index_sequence<Index...>)
    {
        constexpr std::array<int, sizeof...(Widths)> widths{Widths...};
        constexpr auto offsets = [&] {
            std::array<int, sizeof...(Widths)> result{};
            int offset = 0;
            for (std::size_t i = 0; i < widths.size(); ++i) {
                result[i] = offset;
                offset += storedWidth(widths[i]);
            }
            return result;
        }();
        storeResult(Model{}(loadArgument<T, Widths>(inputs + offsets[Index])...), outputs);
    }
};

template <int... Widths, class Model>
FunctionSpec makeFunction(std::string name, Model, std::vector<ArgSpec> args, int resultWidth, bool matrix = false)
{
    FunctionSpec spec;
    spec.name = std::move(name);
    spec.args = std::move(args);
    spec.resultWidth = resultWidth;
    spec.resultIsMatrix = matrix;
    for (const ArgSpec& arg : spec.args) spec.hasFrameArgs = spec.hasFrameArgs || arg.domain == Domain::FrameAxis;
    spec.evaluateDouble = &Adapter<Model, Widths...>::template evaluate<double>;
    spec.evaluateFloat = &Adapter<Model, Widths...>::template evaluate<float>;
    spec.evaluateInterval32 = &Adapter<Model, Widths...>::template evaluate<Interval32>;
    spec.evaluateHalf = &Adapter<Model, Widths...>::template evaluate<Half>;
    spec.evaluateInterval16 = &Adapter<Model, Widths...>::template evaluate<Interval16>;
    spec.evaluateIntervalRelaxed = &Adapter<Model, Widths...>::template evaluate<IntervalRelaxed>;
    return spec;
}

#define SPECAA_MODEL(function) [](auto... arguments) { return model::function(arguments...); }

std::vector<FunctionSpec> buildRegistry()
{
    using D = Domain;
    const ArgSpec sigma2{"sigma2", 1, D::Sigma2};
    const ArgSpec kappa{"kappa", 1, D::Kappa};
    const ArgSpec alpha2{"alpha2", 1, D::UnitInterval};
    const ArgSpec alpha2XY{"alpha2XY", 2, D::UnitInterval};
    const ArgSpec deltaU{"deltaU", 2, D::Derivative};
    const ArgSpec deltaV{"deltaV", 2, D::Derivative};
    const ArgSpec dndx{"dndx", 3, D::Derivative};
    const ArgSpec dndy{"dndy", 3, D::Derivative};
    const ArgSpec alpha2Matrix{"alpha2Matrix", 3, D::Alpha2Matrix};
    const ArgSpec viewTS{"viewTS", 3, D::UnitVector};
    const ArgSpec lightTS{"lightTS", 3, D::UnitVector};
    const ArgSpec directionTS{"directionTS", 3, D::UnitVector};
    constexpr int M = kSymmetricMatrix;
    std::vector<FunctionSpec> r;
    r.push_back(makeFunction<1>("specaaAlphaFromPerceptualRoughness", SPECAA_MODEL(alphaFromPerceptualRoughness),
                                {{"perceptualRoughness", 1, D::UnitInterval}}, 1));
    r.push_back(
        makeFunction<1>("specaaPerceptualRoughnessFromAlpha", SPECAA_MODEL(perceptualRoughnessFromAlpha), {{"alpha", 1, D::UnitInterval}}, 1));
    r.push_back(makeFunction<1>("specaaAlpha2FromAlpha", SPECAA_MODEL(alpha2FromAlpha), {{"alpha", 1, D::UnitInterval}}, 1));
    r.push_back(makeFunction<1>("specaaAlphaFromAlpha2", SPECAA_MODEL(alphaFromAlpha2), {alpha2}, 1));
    r.push_back(makeFunction<1>("specaaAlpha2FromPerceptualRoughness", SPECAA_MODEL(alpha2FromPerceptualRoughness),
                                {{"perceptualRoughness", 1, D::UnitInterval}}, 1));
    r.push_back(makeFunction<1>("specaaPerceptualRoughnessFromAlpha2", SPECAA_MODEL(perceptualRoughnessFromAlpha2), {alpha2}, 1));
    r.push_back(makeFunction<1>("specaaAlpha2FromSmoothness", SPECAA_MODEL(alpha2FromSmoothness), {{"smoothness", 1, D::UnitInterval}}, 1));
    r.push_back(makeFunction<1>("specaaSmoothnessFromAlpha2", SPECAA_MODEL(smoothnessFromAlpha2), {alpha2}, 1));
    r.push_back(makeFunction<3>("specaaProjectedHalfvector", SPECAA_MODEL(projectedHalfvector), {{"halfvectorTS", 3, D::UnitVector}}, 2));
    r.push_back(makeFunction<3>("specaaSlopeHalfvector", SPECAA_MODEL(slopeHalfvector), {{"halfvectorTS", 3, D::UnitVector}}, 2));
    r.back().needsNonzeroZ = true;
    r.push_back(makeFunction<3, 3, 3, 3, 3>("specaaHalfvectorTS", SPECAA_MODEL(halfvectorTS),
                                            {{"tangentWS", 3, D::FrameAxis},
                                             {"bitangentWS", 3, D::FrameAxis},
                                             {"normalWS", 3, D::FrameAxis},
                                             {"viewWS", 3, D::Direction},
                                             {"lightWS", 3, D::Direction}},
                                            3));
    r.back().needsHalfvector = true;
    r.push_back(makeFunction<2, 2, 2, 1>("specaaFilterAnisotropic", SPECAA_MODEL(filterAnisotropic), {alpha2XY, deltaU, deltaV, sigma2}, 4, true));
    r.push_back(
        makeFunction<2, 2, 2, 1, 1>("specaaFilterAxisAligned", SPECAA_MODEL(filterAxisAligned), {alpha2XY, deltaU, deltaV, sigma2, kappa}, 2));
    r.push_back(makeFunction<2, 2, 2, 1, 1>("specaaFilterKaplanyan2016", SPECAA_MODEL(filterKaplanyan2016),
                                            {alpha2XY, {"deltaUSlope", 2, D::Derivative}, {"deltaVSlope", 2, D::Derivative}, sigma2, kappa}, 2));
    r.push_back(makeFunction<1, 3, 3, 1, 1>("specaaFilterIsotropic", SPECAA_MODEL(filterIsotropic), {alpha2, dndx, dndy, sigma2, kappa}, 1));
    r.push_back(makeFunction<1, 3, 3, 1, 1>("specaaFilterIsotropicMaxEigenvalue", SPECAA_MODEL(filterIsotropicMaxEigenvalue),
                                            {alpha2, dndx, dndy, sigma2, kappa}, 1));
    r.push_back(makeFunction<1, 3, 3, 1, 1>("specaaFilterIsotropicSumEigenvalues", SPECAA_MODEL(filterIsotropicSumEigenvalues),
                                            {alpha2, dndx, dndy, sigma2, kappa}, 1));
    r.push_back(makeFunction<1, 2, 2, 1, 1>("specaaFilterKaplanyan2016Deferred", SPECAA_MODEL(filterKaplanyan2016Deferred),
                                            {alpha2, deltaU, deltaV, sigma2, kappa}, 1));
    const ArgSpec averageNormalLength{"averageNormalLength", 1, D::NormalLength};
    r.push_back(makeFunction<1>("specaaNormalMapVarianceAlpha2", SPECAA_MODEL(normalMapVarianceAlpha2), {averageNormalLength}, 1));
    // Moments multiply in pairs (variance x variance under the root): quartic, as the stable filter.
    r.push_back(makeFunction<2, 3>("specaaNormalMapCovarianceAlpha2", SPECAA_MODEL(normalMapCovarianceAlpha2),
                                   {{"meanSlope", 2, D::Derivative}, {"secondMoments", 3, D::Derivative}}, 4, true));
    r.back().quarticDerivatives = true;
    r.push_back(makeFunction<1, 3, 3, 1, 1, 1>("specaaFilterIsotropicNormalMapped", SPECAA_MODEL(filterIsotropicNormalMapped),
                                               {alpha2, dndx, dndy, averageNormalLength, sigma2, kappa}, 1));
    r.push_back(makeFunction<2, 2, 2, M, 1>("specaaFilterAnisotropicNormalMapped", SPECAA_MODEL(filterAnisotropicNormalMapped),
                                            {alpha2XY, deltaU, deltaV, {"mapAlpha2Matrix", 3, D::Alpha2Matrix}, sigma2}, 4, true));
    r.push_back(makeFunction<2, 2, 2, 1>("specaaFilterAnisotropicStable", SPECAA_MODEL(filterAnisotropicStable), {alpha2XY, deltaU, deltaV, sigma2},
                                         4, true));
    r.back().quarticDerivatives = true;
    r.push_back(makeFunction<2, 2, 2, 1, 1>("specaaFilterAxisAlignedStable", SPECAA_MODEL(filterAxisAlignedStable),
                                            {alpha2XY, deltaU, deltaV, sigma2, kappa}, 2));
    r.push_back(makeFunction<M, 3>("specaaGgxMatrixD", SPECAA_MODEL(ggxMatrixD), {alpha2Matrix, {"microNormalTS", 3, D::UnitVector}}, 1));
    r.push_back(makeFunction<M, 3>("specaaGgxMatrixLambda", SPECAA_MODEL(ggxMatrixLambda), {alpha2Matrix, directionTS}, 1));
    r.back().needsAboveHorizon = true;
    r.push_back(makeFunction<M, 3>("specaaGgxMatrixG1", SPECAA_MODEL(ggxMatrixG1), {alpha2Matrix, directionTS}, 1));
    r.push_back(makeFunction<M, 3, 3>("specaaGgxMatrixG2", SPECAA_MODEL(ggxMatrixG2), {alpha2Matrix, viewTS, lightTS}, 1));
    r.push_back(makeFunction<M, 3, 3>("specaaGgxMatrixSpecular", SPECAA_MODEL(ggxMatrixSpecular), {alpha2Matrix, viewTS, lightTS}, 1));
    r.back().needsAboveHorizon = true;
    r.back().needsHalfvector = true;
    const ArgSpec filteredAlpha2Matrix{"filteredAlpha2Matrix", 3, D::Alpha2Matrix};
    const ArgSpec materialAlpha2Matrix{"materialAlpha2Matrix", 3, D::Alpha2Matrix};
    r.push_back(makeFunction<M, M, 3, 3>("specaaGgxMatrixSpecularFiltered", SPECAA_MODEL(ggxMatrixSpecularFiltered),
                                         {filteredAlpha2Matrix, materialAlpha2Matrix, viewTS, lightTS}, 1));
    r.back().needsAboveHorizon = true;
    r.back().needsHalfvector = true;
    r.push_back(makeFunction<M, M, 3>("specaaGgxMatrixMixtureD", SPECAA_MODEL(ggxMatrixMixtureD),
                                      {filteredAlpha2Matrix, materialAlpha2Matrix, {"microNormalTS", 3, D::UnitVector}}, 1));
    r.push_back(makeFunction<M, M, 3, 3>("specaaGgxMatrixSpecularFilteredMixture", SPECAA_MODEL(ggxMatrixSpecularFilteredMixture),
                                         {filteredAlpha2Matrix, materialAlpha2Matrix, viewTS, lightTS}, 1));
    r.back().needsAboveHorizon = true;
    r.back().needsHalfvector = true;
    r.push_back(makeFunction<M>("specaaEigenSplitAlpha2", SPECAA_MODEL(eigenSplitAlpha2), {alpha2Matrix}, 4));
    r.back().anyFiniteMatrix = true;
    r.push_back(makeFunction<3, 3, 2>("specaaRotatedTangent", SPECAA_MODEL(rotatedTangent),
                                      {{"tangentWS", 3, D::FrameAxis}, {"bitangentWS", 3, D::FrameAxis}, {"cosSin", 2, D::CosSin}}, 3));
    r.push_back(makeFunction<3, 3, 2>("specaaRotatedBitangent", SPECAA_MODEL(rotatedBitangent),
                                      {{"tangentWS", 3, D::FrameAxis}, {"bitangentWS", 3, D::FrameAxis}, {"cosSin", 2, D::CosSin}}, 3));
    const ArgSpec rayDirectionWS{"rayDirectionWS", 3, D::Direction};
    const ArgSpec normalWS{"normalWS", 3, D::Direction};
    r.push_back(makeFunction<3, 3, 3>("specaaRayDifferentialSurfaceDelta", SPECAA_MODEL(rayDifferentialSurfaceDelta),
                                      {{"offsetWS", 3, D::Derivative}, rayDirectionWS, normalWS}, 3));
    r.push_back(makeFunction<3, 3, 3, 1, 1>(
        "specaaRayConeSurfaceDelta", SPECAA_MODEL(rayConeSurfaceDelta),
        {{"axisWS", 3, D::Direction}, rayDirectionWS, normalWS, {"spreadAngle", 1, D::UnitInterval}, {"hitDistance", 1, D::Derivative}}, 3));
    r.push_back(makeFunction<3, 3, 1>("specaaRayNormalDelta", SPECAA_MODEL(rayNormalDelta),
                                      {{"positionDeltaWS", 3, D::Derivative}, normalWS, {"curvature", 1, D::Derivative}}, 3));
    return r;
}

} // namespace

const char* precisionName(Precision precision)
{
    switch (precision) {
    case Precision::Fp32:
        return "fp32";
    case Precision::Fp16:
        return "fp16";
    case Precision::Relaxed:
        return "relaxed";
    }
    return "?";
}
const FloatFormat& formatOf(Precision precision)
{
    switch (precision) {
    case Precision::Fp32:
        return kFloat32;
    case Precision::Fp16:
        return kFloat16;
    case Precision::Relaxed:
        return kRelaxed16;
    }
    return kFloat32;
}

namespace {
bool isFloat32(const FloatFormat& format) { return format.mantissaBits == kFloat32.mantissaBits; }
} // namespace

double alpha2MatrixMinEigenvalue(const FloatFormat& format)
{
    // fp32: the interval of m^T adj(A) m / det A must stay far from -m.z^2 (its width is about
    // 2^-22 / lambdaMin); fp16: det A must stay a normal number.
    return isFloat32(format) ? 0x1p-16 : 0x1p-6;
}

double aboveHorizonLimit(const FloatFormat& format)
{
    // Lambda <= 1 / (4 z^2) and the specular term <= D / (4 z sqrt(lambdaMin)) stay finite.
    return isFloat32(format) ? 0x1p-60 : 0x1p-6;
}

double quarticDerivativeLimit(const FloatFormat& format) { return std::sqrt(std::sqrt(format.maxFinite() / 64.0)); }

bool inContract(const FunctionSpec& spec, const float* input, const FloatFormat& format)
{
    // Squared derivatives, summed and scaled by 2 sigma2 <= 2, stay finite below sqrt(max) / 4.
    const double derivativeLimit = spec.quarticDerivatives ? quarticDerivativeLimit(format) : std::sqrt(format.maxFinite()) / 4.0;
    const float* view = nullptr;
    const float* light = nullptr;
    for (const ArgSpec& arg : spec.args) {
        const float* v = input;
        input += arg.width;
        for (int i = 0; i < arg.width; ++i) {
            if (!std::isfinite(v[i])) return false;
        }
        switch (arg.domain) {
        case Domain::UnitInterval:
            for (int i = 0; i < arg.width; ++i) {
                if (v[i] < 0.0F || v[i] > 1.0F) return false;
            }
            break;
        case Domain::Derivative:
            for (int i = 0; i < arg.width; ++i) {
                if (std::fabs(v[i]) > derivativeLimit) return false;
            }
            break;
        case Domain::UnitVector:
        case Domain::Direction:
        case Domain::FrameAxis: {
            const double length = std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
            if (std::fabs(length - 1.0) > 1e-2) return false; // "unit": what a normalize in fp16 gives
            if (spec.needsNonzeroZ && std::fabs(v[2]) < format.minNormal()) return false;
            if (spec.needsAboveHorizon && arg.domain == Domain::UnitVector && v[2] < aboveHorizonLimit(format)) return false;
            if (arg.domain == Domain::Direction) (view ? light : view) = v;
            break;
        }
        case Domain::Sigma2:
            // From 1/256: in fp16 the max-eigenvalue kernel's squared half difference stays below
            // 65504 while sigma2 * trace < kappa <= 1.
            if (v[0] < 1.0F / 256.0F || v[0] > 1.0F) return false;
            break;
        case Domain::Kappa:
            if (v[0] < 0.0F || v[0] > 1.0F) return false;
            break;
        case Domain::Alpha2Matrix: {
            if (spec.anyFiniteMatrix) {
                // Denormal entries are out: a device may flush them, and then the ratio of the
                // anisotropy to the trace is anything in [0, 1].
                for (int i = 0; i < 3; ++i) {
                    if (std::fabs(v[i]) > format.maxFinite() / 4.0 || format.isDenormal(v[i])) return false;
                }
                break;
            }
            // Eigenvalues of [[xx, xy], [xy, yy]], in double (exact enough for a contract check).
            const double halfTrace = 0.5 * (double(v[0]) + v[2]);
            const double halfDifference = 0.5 * (double(v[0]) - v[2]);
            const double radius = std::hypot(halfDifference, double(v[1]));
            if (halfTrace - radius < alpha2MatrixMinEigenvalue(format) || halfTrace + radius > 1.0) return false;
            break;
        }
        case Domain::CosSin:
            if (std::fabs(double(v[0]) * v[0] + double(v[1]) * v[1] - 1.0) > 1e-2) return false;
            break;
        case Domain::NormalLength:
            break; // every finite length: the function clamps it to [1/2, 1]
        }
    }
    if (spec.needsHalfvector && view && light) {
        double sum[3] = {double(view[0]) + light[0], double(view[1]) + light[1], double(view[2]) + light[2]};
        // |v + l| >= 1/16 (v and l at most ~176 degrees apart): its squared length stays a normal
        // fp16 value, so normalize never divides by a flushed denormal.
        if (std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) < 1.0 / 16.0) return false;
    }
    return true;
}

int FunctionSpec::inputStride() const
{
    int stride = 0;
    for (const ArgSpec& arg : args) stride += arg.width;
    return stride;
}

const std::vector<FunctionSpec>& functionRegistry()
{
    static const std::vector<FunctionSpec> registry = buildRegistry();
    return registry;
}

const FunctionSpec* findFunction(const std::string& name)
{
    for (const FunctionSpec& spec : functionRegistry()) {
        if (spec.name == name) return &spec;
    }
    return nullptr;
}

std::vector<const FunctionSpec*> selectFunctions(const std::vector<std::string>& names)
{
    std::vector<const FunctionSpec*> selected;
    if (names.empty()) {
        for (const FunctionSpec& spec : functionRegistry()) selected.push_back(&spec);
        return selected;
    }
    for (const std::string& name : names) {
        const FunctionSpec* spec = findFunction(name);
        if (!spec) throw Error("unknown function " + quoteBounded(name) + " (specaa list shows them)");
        if (std::find(selected.begin(), selected.end(), spec) != selected.end()) throw Error("--function " + quoteBounded(name) + " is given twice");
        selected.push_back(spec);
    }
    return selected;
}

} // namespace specaa
