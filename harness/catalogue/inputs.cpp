#include "catalogue/inputs.hpp"

#include "common/parallel.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

namespace specaa {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kDenormal = 1e-40F;
constexpr float kSmallestNormal = std::numeric_limits<float>::min();

// SplitMix64 (Steele, Lea, Flood 2014): a small, fast, well-mixed stream; seeded per block below.
class SplitMix64 {
public:
    using result_type = std::uint64_t;
    explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type{0}; }
    result_type operator()()
    {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

private:
    std::uint64_t state_;
};
using Rng = SplitMix64;

struct Value {
    float value;
    const char* note;
};

// Scalar extremes per domain (CONFORMANCE.md, "Extreme inputs").
std::vector<Value> scalarExtremes(Domain domain)
{
    switch (domain) {
    case Domain::UnitInterval:
        return {{0.0F, nullptr},
                {-0.0F, nullptr},
                {kDenormal, "denormal"},
                {1e-8F, nullptr},
                {0.002025F, "fp32 engine minimum"},
                {0.007921F, "fp16 engine minimum"},
                {0.5F, nullptr},
                {0.70710678F, "1/sqrt(2)"},
                {1.0F, nullptr},
                {-0.25F, "out of contract"},
                {1.5F, "out of contract"},
                {kInf, nullptr},
                {kNaN, nullptr}};
    case Domain::Derivative:
        return {{0.0F, nullptr},
                {-0.0F, nullptr},
                {kDenormal, "denormal"},
                {kSmallestNormal, "smallest normal"},
                {1e-20F, nullptr},
                {1e-8F, nullptr},
                {1e-3F, nullptr},
                {0.5F, nullptr},
                {1.0F, nullptr},
                {1e3F, nullptr},
                {1e19F, "squared norm overflows"},
                {-1e19F, "squared norm overflows"},
                {kInf, nullptr},
                {-kInf, nullptr},
                {kNaN, nullptr}};
    case Domain::Sigma2:
        return {{0.25F, "I3D 2019"},       {static_cast<float>(model::kSigma2JCGT2021), "JCGT 2021"},
                {1e-3F, nullptr},          {1.0F, nullptr},
                {0.0F, "out of contract"}, {kNaN, nullptr}};
    case Domain::Kappa:
        return {{0.18F, "default"}, {0.04F, "Unity/Filament t^2"}, {0.0F, nullptr}, {1.0F, nullptr}, {kNaN, nullptr}};
    case Domain::NormalLength:
        return {{1.0F, "flat map"},
                {1.0F - 0x1p-24F, "just below 1"},
                {1.0F - 0x1p-11F, "fp16's step below 1"},
                {0.999F, nullptr},
                {0.9F, nullptr},
                {1.0F + 1.0F / 255.0F, "8-bit rounding above 1"},
                {1.0F + 2.0F / 127.0F, "block-compression rounding above 1"},
                {0.5F, "clamp edge"},
                {0.25F, nullptr},
                {1e-8F, "r->0"},
                {0.0F, nullptr},
                {-0.0F, nullptr},
                {-0.5F, "negative"},
                {kInf, nullptr},
                {kNaN, nullptr}};
    default:
        return {};
    }
}

struct VectorValue {
    float x, y, z;
    std::string note;
};

// Unit-vector extremes: grazing z from 1 to signed zero, below the horizon, unnormalised, zero.
std::vector<VectorValue> vectorExtremes()
{
    std::vector<VectorValue> result;
    const float grazing[] = {1.0F, 1e-2F, 1e-4F, 1e-8F, kSmallestNormal, kDenormal, 0.0F, -0.0F, -1e-8F, -0.5F};
    for (float z : grazing) {
        float xy = std::sqrt(std::max(0.0F, 1.0F - z * z));
        char note[64];
        std::snprintf(note, sizeof note, "z=%g", static_cast<double>(z));
        result.push_back({xy * 0.8F, xy * 0.6F, z, note});
    }
    result.push_back({0.3F * 0.5F, 0.4F * 0.5F, 0.8660254F * 0.5F, "length 0.5"});
    result.push_back({0.3F * 2.0F, 0.4F * 2.0F, 0.8660254F * 2.0F, "length 2"});
    result.push_back({0.0F, 0.0F, 0.0F, "zero vector"});
    result.push_back({0.0F, 0.0F, -1.0F, "z=-1"});
    result.push_back({kNaN, 0.0F, 1.0F, "NaN"});
    return result;
}

// A symmetric 2x2 alpha2 matrix with eigenvalues lambda1 along (cos theta, sin theta) and lambda2
// across it, as (xx, xy, yy).
VectorValue rotatedMatrix(double lambda1, double lambda2, double theta, std::string note)
{
    const double c = std::cos(theta), s = std::sin(theta);
    return {static_cast<float>(c * c * lambda1 + s * s * lambda2), static_cast<float>(c * s * (lambda1 - lambda2)),
            static_cast<float>(s * s * lambda1 + c * c * lambda2), std::move(note)};
}

// Alpha2Matrix extremes (xx, xy, yy): isotropic and diagonal, the contract's edges, strong
// anisotropy at an angle, nearly isotropic, singular, out of contract, NaN and Inf.
std::vector<VectorValue> matrixExtremes()
{
    constexpr double kDegrees30 = std::numbers::pi / 6.0;
    return {{0.25F, 0.0F, 0.25F, "isotropic 0.25"},
            {1e-4F, 0.0F, 1e-4F, "isotropic 1e-4"},
            {1.0F, 0.0F, 1.0F, "alpha2=1 (identity)"},
            {1e-4F, 0.0F, 1.0F, "diagonal (1e-4, 1)"},
            {1.0F, 0.0F, 1e-4F, "diagonal (1, 1e-4)"},
            rotatedMatrix(1e-4, 1.0, kDegrees30, "eigenvalue ratio 1e4 at 30 degrees"),
            rotatedMatrix(0.04, 0.25, -kDegrees30, "(0.04, 0.25) at -30 degrees"),
            {0x1p-16F, 0.0F, 0x1p-16F, "fp32 contract minimum 2^-16"},
            {0x1p-6F, 0.0F, 0x1p-6F, "fp16 contract minimum 2^-6"},
            {0.5F, 0x1p-30F, 0.5F + 0x1p-23F, "nearly isotropic"},
            {0.5F, 1e-30F, 0.5F, "isotropic with a tiny off-diagonal"},
            rotatedMatrix(0.5, 1e-7, std::numbers::pi / 4.0, "det->0 (near rank one)"),
            {0.25F, 0.25F, 0.25F, "det=0 (rank one)"},
            {0.0F, 0.0F, 0.0F, "alpha2=0 (delta)"},
            {kDenormal, 0.0F, kDenormal, "denormal"},
            {1e-30F, 0.0F, 1e-30F, "tiny entries"},
            {1e30F, 0.0F, 1e30F, "huge entries"},
            {1e30F, 5e29F, 2e30F, "huge rotated"},
            {0.1F, 0.5F, 0.1F, "indefinite"},
            {-0.25F, 0.0F, 0.25F, "negative diagonal"},
            {1.5F, 0.0F, 1.5F, "eigenvalues above 1"},
            {kNaN, 0.0F, 0.25F, "NaN"},
            {0.25F, kInf, 0.25F, "Inf"}};
}

// Rotation (cos, sin) extremes: the quarter turns, an unnormalised zero and NaN.
std::vector<VectorValue> cosSinExtremes()
{
    return {{1.0F, 0.0F, 0.0F, "theta=0"},    {0.0F, 1.0F, 0.0F, "theta=90"},
            {-1.0F, 0.0F, 0.0F, "theta=180"}, {0.70710678F, -0.70710678F, 0.0F, "theta=-45"},
            {0.0F, 0.0F, 0.0F, "zero"},       {kNaN, 0.0F, 0.0F, "NaN"}};
}

// Nominal in-contract values: the background against which one argument at a time goes extreme.
void nominal(const ArgSpec& arg, int argIndex, float* out)
{
    switch (arg.domain) {
    case Domain::UnitInterval:
        for (int i = 0; i < arg.width; ++i) out[i] = 0.25F + 0.125F * static_cast<float>(i);
        break;
    case Domain::Derivative: {
        const float base[3] = {0.05F, -0.02F, 0.01F};
        for (int i = 0; i < arg.width; ++i) out[i] = base[(i + argIndex) % 3] * (1.0F + 0.5F * static_cast<float>(argIndex));
        break;
    }
    case Domain::UnitVector:
    case Domain::Direction: {
        const float view[3] = {0.3F, 0.4F, 0.8660254F};
        const float light[3] = {-0.6F, 0.0F, 0.8F};
        const float* v = (argIndex % 2) ? light : view;
        for (int i = 0; i < 3; ++i) out[i] = v[i];
        break;
    }
    case Domain::FrameAxis: {
        // The identity frame rotated 90 degrees about z: t = y, b = -x, n = z.
        const float frame[3][3] = {{0.0F, 1.0F, 0.0F}, {-1.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
        for (int i = 0; i < 3; ++i) out[i] = frame[argIndex % 3][i];
        break;
    }
    case Domain::Sigma2:
        out[0] = static_cast<float>(model::kSigma2JCGT2021);
        break;
    case Domain::NormalLength:
        out[0] = 0.98F;
        break;
    case Domain::Kappa:
        out[0] = 0.18F;
        break;
    case Domain::Alpha2Matrix: {
        const VectorValue m = rotatedMatrix(0.04, 0.25, std::numbers::pi / 6.0, "");
        out[0] = m.x;
        out[1] = m.y;
        out[2] = m.z;
        break;
    }
    case Domain::CosSin:
        out[0] = 0.8F;
        out[1] = 0.6F;
        break;
    }
}

// The extremes of a vector-like argument (three floats or two), or an empty list for scalars.
std::vector<VectorValue> vectorLikeExtremes(Domain domain)
{
    switch (domain) {
    case Domain::UnitVector:
    case Domain::Direction:
    case Domain::FrameAxis:
        return vectorExtremes();
    case Domain::Alpha2Matrix:
        return matrixExtremes();
    case Domain::CosSin:
        return cosSinExtremes();
    default:
        return {};
    }
}

std::string formatValue(float value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%g", static_cast<double>(value));
    return text;
}

const char* componentName(int i) { return i == 0 ? "x" : (i == 1 ? "y" : "z"); }

// Magnitude 2^e with e weighted toward 0 (a geometric number of 3-exponent steps down: half the
// values within a factor 8 of 1, one in a thousand below 2^-30), one in sixteen up to 2^20, one in
// sixteen exactly 0; random sign and mantissa.
float randomDerivative(Rng& rng)
{
    const std::uint64_t bits = rng();
    const auto choice = static_cast<unsigned>(bits & 15U);
    if (choice == 1) return 0.0F;
    int exponent = -3 * std::countr_zero((bits >> 8) | (1ULL << 40)) - static_cast<int>((bits >> 4) % 3U);
    if (choice == 0) exponent = static_cast<int>((bits >> 56) % 21U);
    const float mantissa = 1.0F + static_cast<float>(rng() >> 40) * 0x1p-24F; // [1, 2)
    const float value = std::ldexp(mantissa, exponent - 1);
    return (bits & (1ULL << 63)) ? -value : value;
}

// Uniform on the sphere by rejection from the cube; mostly the upper hemisphere when asked.
void randomUnitVector(Rng& rng, float* out, bool upperHemisphereMostly)
{
    auto coordinate = [&] { return static_cast<float>(rng() >> 40) * 0x1p-23F - 1.0F; }; // [-1, 1)
    float v[3];
    float squaredLength = 0.0F;
    do {
        for (float& c : v) c = coordinate();
        squaredLength = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    } while (squaredLength > 1.0F || squaredLength < 1e-6F);
    const float inverseLength = 1.0F / std::sqrt(squaredLength);
    for (int i = 0; i < 3; ++i) out[i] = v[i] * inverseLength;
    if (upperHemisphereMostly && out[2] < 0.0F && (rng() % 8) != 0) out[2] = -out[2];
}

void randomFrame(Rng& rng, float* tangent, float* bitangent, float* normal)
{
    randomUnitVector(rng, normal, false);
    float helper[3];
    randomUnitVector(rng, helper, false);
    // t = normalize(helper - n (n . helper)), b = n x t.
    float d = helper[0] * normal[0] + helper[1] * normal[1] + helper[2] * normal[2];
    float t[3] = {helper[0] - normal[0] * d, helper[1] - normal[1] * d, helper[2] - normal[2] * d};
    float length = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (length < 1e-3F) {
        t[0] = 1.0F;
        t[1] = t[2] = 0.0F;
        length = 1.0F;
    }
    for (int i = 0; i < 3; ++i) tangent[i] = t[i] / length;
    bitangent[0] = normal[1] * tangent[2] - normal[2] * tangent[1];
    bitangent[1] = normal[2] * tangent[0] - normal[0] * tangent[2];
    bitangent[2] = normal[0] * tangent[1] - normal[1] * tangent[0];
}

void randomArgument(const ArgSpec& arg, Rng& rng, float* out)
{
    std::uniform_real_distribution<float> unit(0.0F, 1.0F);
    switch (arg.domain) {
    case Domain::UnitInterval:
        for (int i = 0; i < arg.width; ++i) {
            // Mostly uniform; one in eight close to 0, where engines clamp and fp16 underflows.
            out[i] = (rng() % 8 == 0) ? std::ldexp(unit(rng), -static_cast<int>(rng() % 30)) : unit(rng);
        }
        break;
    case Domain::Derivative:
        for (int i = 0; i < arg.width; ++i) out[i] = randomDerivative(rng);
        break;
    case Domain::UnitVector:
    case Domain::Direction:
        randomUnitVector(rng, out, true);
        break;
    case Domain::FrameAxis:
        break; // drawn together in randomInputs
    case Domain::Sigma2: {
        auto pick = rng() % 4;
        out[0] = pick == 0 ? 0.25F : (pick == 1 ? static_cast<float>(model::kSigma2JCGT2021) : unit(rng) + 1e-4F);
        break;
    }
    case Domain::Kappa:
        out[0] = (rng() % 2 == 0) ? 0.18F : unit(rng);
        break;
    case Domain::Alpha2Matrix: {
        // Eigenvalues log-uniform: three in four within fp16's contract [2^-6, 1], the rest down
        // to 2^-17 (just past fp32's 2^-16); one in eight exactly diagonal, one in sixteen
        // isotropic; otherwise at any angle.
        const bool narrow = rng() % 4 != 0;
        const double lowest = narrow ? -6.0 : -17.0;
        auto eigenvalue = [&] { return std::exp2(lowest * static_cast<double>(unit(rng))); };
        const double lambda1 = eigenvalue();
        const auto shape = rng() % 16;
        const double lambda2 = shape == 0 ? lambda1 : eigenvalue();
        const double theta = (shape == 1 || shape == 2) ? 0.0 : std::numbers::pi * static_cast<double>(unit(rng));
        const VectorValue m = rotatedMatrix(lambda1, lambda2, theta, "");
        out[0] = m.x;
        out[1] = m.y;
        out[2] = m.z;
        break;
    }
    case Domain::CosSin: {
        const double theta = 2.0 * std::numbers::pi * static_cast<double>(unit(rng));
        out[0] = static_cast<float>(std::cos(theta));
        out[1] = static_cast<float>(std::sin(theta));
        break;
    }
    case Domain::NormalLength: {
        // Mostly what mips give, 1 - r log-uniform from 2^-24 to 1/2 (where the term changes most);
        // one in eight anywhere in [0, 1.05), quantisation above 1 included.
        out[0] = (rng() % 8 == 0) ? 1.05F * unit(rng) : 1.0F - std::ldexp(unit(rng) * 0.5F + 0.5F, -static_cast<int>(rng() % 24));
        break;
    }
    }
}

// Replaces one argument (or one component of it) by one of its extreme values.
void applyRandomSpecial(const FunctionSpec& spec, Rng& rng, float* input)
{
    std::size_t argIndex = rng() % spec.args.size();
    const ArgSpec& arg = spec.args[argIndex];
    int offset = 0;
    for (std::size_t i = 0; i < argIndex; ++i) offset += spec.args[i].width;
    if (auto vectors = vectorLikeExtremes(arg.domain); !vectors.empty()) {
        const VectorValue& v = vectors[rng() % vectors.size()];
        const float components[3] = {v.x, v.y, v.z};
        for (int i = 0; i < arg.width; ++i) input[offset + i] = components[i];
        return;
    }
    auto values = scalarExtremes(arg.domain);
    input[offset + static_cast<int>(rng() % static_cast<unsigned>(arg.width))] = values[rng() % values.size()].value;
}

} // namespace

std::vector<ExtremeCase> extremeCases(const FunctionSpec& spec)
{
    const int stride = spec.inputStride();
    std::vector<float> base(static_cast<std::size_t>(stride));
    std::vector<int> offsets;
    int offset = 0;
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        offsets.push_back(offset);
        nominal(spec.args[i], static_cast<int>(i), base.data() + offset);
        offset += spec.args[i].width;
    }
    std::vector<ExtremeCase> cases;
    cases.push_back({"nominal", base});
    for (std::size_t a = 0; a < spec.args.size(); ++a) {
        const ArgSpec& arg = spec.args[a];
        if (auto vectors = vectorLikeExtremes(arg.domain); !vectors.empty()) {
            for (const VectorValue& v : vectors) {
                ExtremeCase c{arg.name + " " + v.note, base};
                const float components[3] = {v.x, v.y, v.z};
                for (int i = 0; i < arg.width; ++i) c.values[offsets[a] + i] = components[i];
                cases.push_back(std::move(c));
            }
            continue;
        }
        for (const Value& v : scalarExtremes(arg.domain)) {
            std::string note = v.note ? std::string(" (") + v.note + ")" : "";
            for (int component = 0; component < arg.width; ++component) {
                std::string name = arg.width == 1 ? arg.name : arg.name + "." + componentName(component);
                ExtremeCase c{name + "=" + formatValue(v.value) + note, base};
                c.values[offsets[a] + component] = v.value;
                cases.push_back(std::move(c));
            }
            if (arg.width > 1) {
                ExtremeCase c{arg.name + " all=" + formatValue(v.value) + note, base};
                for (int component = 0; component < arg.width; ++component) c.values[offsets[a] + component] = v.value;
                cases.push_back(std::move(c));
            }
        }
    }
    // Footprints that reveal orientation mistakes: strongly anisotropic and asymmetric derivative pairs.
    std::vector<std::size_t> derivativeVectors;
    for (std::size_t a = 0; a < spec.args.size(); ++a) {
        if (spec.args[a].domain == Domain::Derivative && spec.args[a].width > 1) derivativeVectors.push_back(a);
    }
    if (derivativeVectors.size() == 2) {
        struct Pair {
            const char* label;
            float u[3], v[3];
        };
        const Pair pairs[] = {{"strongly anisotropic", {0.1F, 0.0F, 0.0F}, {0.0F, 1e-6F, 0.0F}},
                              {"asymmetric", {0.3F, 0.1F, 0.02F}, {-0.05F, 0.2F, 0.07F}},
                              {"asymmetric transposed", {0.3F, -0.05F, 0.02F}, {0.1F, 0.2F, 0.07F}},
                              {"parallel", {0.2F, 0.1F, 0.0F}, {0.4F, 0.2F, 0.0F}},
                              {"zero", {0.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.0F}}};
        for (const Pair& p : pairs) {
            ExtremeCase c{std::string("derivatives ") + p.label, base};
            for (int i = 0; i < spec.args[derivativeVectors[0]].width; ++i) {
                c.values[offsets[derivativeVectors[0]] + i] = p.u[i];
                c.values[offsets[derivativeVectors[1]] + i] = p.v[i];
            }
            cases.push_back(std::move(c));
        }
    }
    return cases;
}

void randomInputs(const FunctionSpec& spec, std::uint64_t seed, std::uint64_t first, std::size_t count, float* out)
{
    const int stride = spec.inputStride();
    std::uint64_t nameHash = 1469598103934665603ULL; // FNV-1a: a stable stream per function
    for (char c : spec.name) nameHash = (nameHash ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    // One generator per block of 4096 inputs, so that any range can be produced independently.
    constexpr std::uint64_t kBlock = 4096;
    const std::uint64_t firstBlock = first / kBlock;
    const std::uint64_t blockCount = (first + count + kBlock - 1) / kBlock - firstBlock;
    parallelFor(static_cast<std::size_t>(blockCount) * kBlock, [&](std::size_t begin, std::size_t end) {
        for (std::uint64_t block = firstBlock + (begin + kBlock - 1) / kBlock; block < firstBlock + (end + kBlock - 1) / kBlock; ++block) {
            Rng mixer(seed ^ (nameHash * 0x9e3779b97f4a7c15ULL) ^ (block * 0xd1b54a32d192ed03ULL));
            Rng rng(mixer());
            for (std::uint64_t index = block * kBlock; index < (block + 1) * kBlock; ++index) {
                float input[32];
                int offset = 0;
                int frameAxis = 0;
                float frame[3][3];
                if (spec.hasFrameArgs) randomFrame(rng, frame[0], frame[1], frame[2]);
                for (const ArgSpec& arg : spec.args) {
                    if (arg.domain == Domain::FrameAxis) {
                        for (int i = 0; i < 3; ++i) input[offset + i] = frame[frameAxis][i];
                        ++frameAxis;
                    } else {
                        randomArgument(arg, rng, input + offset);
                    }
                    offset += arg.width;
                }
                if (rng() % 64 == 0) applyRandomSpecial(spec, rng, input); // one in 64 a special value
                if (index < first || index >= first + count) continue;
                std::copy(input, input + stride, out + (index - first) * static_cast<std::uint64_t>(stride));
            }
        }
    });
}

bool allFinite(const float* values, int count)
{
    for (int i = 0; i < count; ++i) {
        if (!std::isfinite(values[i])) return false;
    }
    return true;
}

} // namespace specaa
