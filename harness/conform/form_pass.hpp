// What the fragment pass (fragment_check.cpp) and the quad pass (quad_check.cpp) share: the
// constants their shaders and the model both read, the value list that says what a pass stores
// per pixel, the shader text with the constants and the stored values filled in, and the gate over
// every pixel's results. Each pass keeps only what differs: its shaders (conform/shaders), its
// value list, how it draws or dispatches, and its model of a pixel.
#pragma once

#include "common/error.hpp"
#include "conform/gate.hpp"
#include "specaa/model_fragment.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace specaa::formpass {

// Roughness and filter parameters, the same in the shader text (withConstants) and the model.
inline constexpr float kAlpha2 = 0.0004F;
inline constexpr float kAlpha2X = 0.0001F, kAlpha2Y = 0.0025F;
inline constexpr float kSigma2 = 0.25F;
inline constexpr float kKappa = 0.18F;
// A normal map's mip: the filtered normal's length, and a LEAN alpha2 matrix (xx, xy, yy).
inline constexpr float kAverageNormalLength = 0.97F;
inline constexpr float kMapXX = 0.01F, kMapXY = 0.002F, kMapYY = 0.004F;

// The image both passes cover: even, so every 2x2 quad is whole.
inline constexpr std::uint32_t kImageSize = 64;

// `text` with the constants above as ALPHA2, ALPHA2X, ALPHA2Y, SIGMA2, KAPPA,
// AVERAGE_NORMAL_LENGTH, MAP_XX, MAP_XY and MAP_YY, with SIZE (kImageSize), STRIDE (`stride`) and
// `extraDefines` (whole #define lines), so that compile errors still name the file's own lines:
// GLSL and HLSL get #define lines (after GLSL's #version line, which must open the text) and a
// #line directive; WGSL, which has no #define, gets `const` declarations after the text (its
// module-scope declarations may come in any order) and takes no extraDefines. Throws
// specaa::Error (internal) on a GLSL text that does not open with #version.
[[nodiscard]] std::string withConstants(const std::string& text, Language language, int stride, const std::string& extraDefines = "");

// One checked function: its name and how many result floats it writes.
struct FormCase {
    const char* name;
    int width;
};

// One value a pass's shader stores per pixel. A pass's list of them (its kValues) is its output
// order, written once: the shader's SPECAA_PASS_VALUES is generated from it (withPassValues), the
// model reads its inputs at offsetOf and writes its results by name through ModelValues, and its
// cases are the results in list order (casesOf). Inputs come first (isWellFormed).
enum class ValueShape { Scalar, Vec2, Vec3, Mat2 };
struct PassValue {
    const char* variable; // the shader variable
    ValueShape shape;
    const char* function;  // the checked function it is the result of; nullptr for an input
    bool toFloat = false;  // an integer variable, stored converted to float
    int callArguments = 0; // the arguments the shader passes `function` (a skipped form's macro)
};

// A pass's list, viewed from its constexpr kValues array.
using PassValues = std::span<const PassValue>;

// The floats a value of `shape` takes: 1, 2, 3 or 4.
[[nodiscard]] constexpr int widthOf(ValueShape shape)
{
    switch (shape) {
    case ValueShape::Scalar:
        return 1;
    case ValueShape::Vec2:
        return 2;
    case ValueShape::Vec3:
        return 3;
    case ValueShape::Mat2:
        return 4;
    }
    throw Error("internal: a value shape without a width");
}

// The most values a list may hold (ModelValues keeps one bit per value).
inline constexpr std::size_t kMaxPassValues = 64;

// Whether `values` can be a pass's list: at most kMaxPassValues, every input before the first
// result, and no variable twice. The passes static_assert it.
[[nodiscard]] constexpr bool isWellFormed(PassValues values)
{
    if (values.size() > kMaxPassValues) return false;
    bool resultSeen = false;
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (resultSeen && !values[i].function) return false;
        resultSeen = resultSeen || values[i].function != nullptr;
        for (std::size_t j = 0; j < i; ++j) {
            if (std::string_view(values[j].variable) == values[i].variable) return false;
        }
    }
    return true;
}

// Floats per pixel: every value's width.
[[nodiscard]] constexpr int strideOf(PassValues values)
{
    int stride = 0;
    for (const PassValue& value : values) stride += widthOf(value.shape);
    return stride;
}

// The floats before the first result.
[[nodiscard]] constexpr int inputCountOf(PassValues values)
{
    int inputs = 0;
    for (const PassValue& value : values) {
        if (value.function) break;
        inputs += widthOf(value.shape);
    }
    return inputs;
}

// The results' floats per pixel.
[[nodiscard]] constexpr int resultCountOf(PassValues values) { return strideOf(values) - inputCountOf(values); }

// Where `variable` starts within a pixel's floats. Throws specaa::Error (internal) when absent; in
// a constant expression, that is a compile error.
[[nodiscard]] constexpr int offsetOf(PassValues values, std::string_view variable)
{
    int offset = 0;
    for (const PassValue& value : values) {
        if (value.variable == variable) return offset;
        offset += widthOf(value.shape);
    }
    throw Error("internal: the pass stores no value " + std::string(variable));
}

// The results as cases, in list order.
[[nodiscard]] std::vector<FormCase> casesOf(PassValues values);

// `text` with its one SPECAA_PASS_VALUES replaced by every value's components in `language`, in
// list order, on one line (the shader file's line numbers stay). A matrix goes row by row: m[0][0],
// m[0][1], m[1][0], m[1][1] in HLSL's row-major indexing, the same entries as m[0][0], m[1][0],
// m[0][1], m[1][1] in GLSL's and WGSL's column-major one (and the model's, which indexes as GLSL).
// Throws specaa::Error (internal) unless the marker occurs exactly once.
[[nodiscard]] std::string withPassValues(const std::string& text, PassValues values, Language language);

// The model's results of one pixel, written by variable into `out` (resultCountOf(values) floats,
// in list order), matrices in withPassValues' order. Writing an input, a variable the list lacks,
// a value of another shape or one value twice throws specaa::Error (internal); complete() says
// whether every result was written.
template <class T> class ModelValues {
public:
    ModelValues(PassValues values, T* out) : values_(values), out_(out), inputs_(inputCountOf(values))
    {
        if (!isWellFormed(values)) throw Error("internal: a pass's value list is not well formed");
    }

    void put(const char* variable, const T& scalar) { *slot(variable, ValueShape::Scalar) = scalar; }
    template <class V2> void putVec2(const char* variable, const V2& v)
    {
        T* at = slot(variable, ValueShape::Vec2);
        at[0] = v.x;
        at[1] = v.y;
    }
    template <class V3> void putVec3(const char* variable, const V3& v)
    {
        T* at = slot(variable, ValueShape::Vec3);
        at[0] = v.x;
        at[1] = v.y;
        at[2] = v.z;
    }
    template <class M2> void putMat2(const char* variable, const M2& m)
    {
        T* at = slot(variable, ValueShape::Mat2);
        at[0] = m[0][0];
        at[1] = m[1][0];
        at[2] = m[0][1];
        at[3] = m[1][1];
    }
    [[nodiscard]] bool complete() const
    {
        std::uint64_t results = 0;
        for (std::size_t i = 0; i < values_.size(); ++i) results |= values_[i].function ? std::uint64_t{1} << i : 0;
        return written_ == results;
    }

private:
    T* slot(const char* variable, ValueShape shape)
    {
        int offset = 0;
        for (std::size_t i = 0; i < values_.size(); ++i) {
            const PassValue& value = values_[i];
            if (std::string_view(value.variable) == variable) {
                const std::uint64_t bit = std::uint64_t{1} << i;
                const char* wrong = !value.function        ? ", an input the shader stores"
                                    : value.shape != shape ? " as another shape than the shader stores"
                                    : (written_ & bit)     ? " twice"
                                                           : nullptr;
                if (wrong) throw Error(std::string("internal: the model writes ") + variable + wrong);
                written_ |= bit;
                return out_ + (offset - inputs_);
            }
            offset += widthOf(value.shape);
        }
        throw Error(std::string("internal: the model writes ") + variable + ", which the pass does not store");
    }

    PassValues values_;
    T* out_;
    int inputs_;
    std::uint64_t written_ = 0; // bit i: values_[i] written
};

// Where the floats of the four pixels of the 2x2 quad holding pixel (x, y) start in `data`
// (kImageSize^2 pixels of `stride` floats), in the model's order: i & 1 along x, i >> 1 along y.
[[nodiscard]] inline std::array<const float*, 4> quadOf(const float* data, int stride, std::uint32_t x, std::uint32_t y)
{
    std::array<const float*, 4> quad{};
    for (std::uint32_t i = 0; i < 4; ++i) quad[i] = data + (std::size_t{(y & ~1U) + (i >> 1)} * kImageSize + (x & ~1U) + (i & 1)) * stride;
    return quad;
}

// The quad's vectors stored at `offset` (offsetOf), as the model's quad values.
template <class T> [[nodiscard]] model::Quad<model::Vec3<T>> quadVec3(const std::array<const float*, 4>& quad, int offset)
{
    model::Quad<model::Vec3<T>> values;
    for (int i = 0; i < 4; ++i) values[i] = model::Vec3<T>(T(quad[i][offset]), T(quad[i][offset + 1]), T(quad[i][offset + 2]));
    return values;
}
template <class T> [[nodiscard]] model::Quad<model::Vec2<T>> quadVec2(const std::array<const float*, 4>& quad, int offset)
{
    model::Quad<model::Vec2<T>> values;
    for (int i = 0; i < 4; ++i) values[i] = model::Vec2<T>(T(quad[i][offset]), T(quad[i][offset + 1]));
    return values;
}

// Gates every pixel of `data` (kImageSize^2 pixels, each strideOf(values) floats in list order)
// against the model, which `model(data, x, y, out)` evaluates for out of double (ideal), float
// (the CPU's rounding) and Interval32 (the allowed range), kResultFloats floats each (the list's
// resultCountOf). `contract(pixel, formCase)` says whether that pixel is in the case's contract
// and whether it is gated. Returns one CaseResult per result of the list, of `kind` in `language`.
template <int kResultFloats, class Model, class Contract> [[nodiscard]] std::vector<CaseResult>
gatePixels(const float* data, PassValues values, Language language, const char* kind, const Model& model, const Contract& contract)
{
    if (resultCountOf(values) != kResultFloats) throw Error("internal: the model's result count is not its value list's");
    const std::vector<FormCase> cases = casesOf(values);
    const int stride = strideOf(values), inputCount = inputCountOf(values);
    std::vector<CaseResult> results(cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
        results[c].function = cases[c].name;
        results[c].language = language;
        results[c].kind = kind;
    }
    for (std::uint32_t y = 0; y < kImageSize; ++y) {
        for (std::uint32_t x = 0; x < kImageSize; ++x) {
            double ideal[kResultFloats];
            float cpuFloat[kResultFloats];
            double cpu[kResultFloats];
            Interval32 intervals[kResultFloats];
            AllowedRange allowed[kResultFloats];
            model(data, x, y, ideal);
            model(data, x, y, cpuFloat);
            model(data, x, y, intervals);
            for (int i = 0; i < kResultFloats; ++i) {
                cpu[i] = cpuFloat[i];
                allowed[i] = AllowedRange::of(intervals[i]);
            }
            const float* pixel = data + (std::size_t{y} * kImageSize + x) * stride;
            const std::string label = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
            int offset = 0;
            for (std::size_t c = 0; c < cases.size(); ++c) {
                OutputCheck check;
                check.inputIndex = y * kImageSize + x;
                check.label = &label;
                check.inputs = pixel;
                check.inputCount = inputCount;
                check.outputs = pixel + inputCount + offset;
                check.ideal = ideal + offset;
                check.cpu = cpu + offset;
                check.allowed = allowed + offset;
                check.outputCount = cases[c].width;
                std::tie(check.inContract, check.gated) = contract(pixel, cases[c]);
                (void)recordOutput(results[c], check);
                offset += cases[c].width;
            }
        }
    }
    return results;
}

} // namespace specaa::formpass
