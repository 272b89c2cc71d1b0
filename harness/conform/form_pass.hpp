// What the fragment pass (fragment_check.cpp) and the quad pass (quad_check.cpp) share: the
// constants their shaders and the model both read, the shader text with those constants and the
// stored values filled in, and the gate over every pixel's results. Each pass keeps only what
// differs: its shaders (conform/shaders), its value list, how it draws or dispatches, and its
// model of a pixel.
#pragma once

#include "common/error.hpp"
#include "conform/gate.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace specaa::formpass {

// Roughness and filter parameters, the same in the shader text (as #defines) and the model.
inline constexpr float kAlpha2 = 0.0004F;
inline constexpr float kAlpha2X = 0.0001F, kAlpha2Y = 0.0025F;
inline constexpr float kSigma2 = 0.25F;
inline constexpr float kKappa = 0.18F;
// A normal map's mip: the filtered normal's length, and a LEAN alpha2 matrix (xx, xy, yy).
inline constexpr float kAverageNormalLength = 0.97F;
inline constexpr float kMapXX = 0.01F, kMapXY = 0.002F, kMapYY = 0.004F;

// The image both passes cover: even, so every 2x2 quad is whole.
inline constexpr std::uint32_t kImageSize = 64;

// `text` with the constants above, SIZE, STRIDE and `extraDefines` (whole #define lines) defined
// after its #version line (GLSL requires that first; HLSL has none), then a #line directive that
// keeps the file's line numbers in compile errors.
[[nodiscard]] std::string withConstants(const std::string& text, int stride, const std::string& extraDefines = "");

// One checked function: its name and how many result floats it writes.
struct FormCase {
    const char* name;
    int width;
};

// One value a pass's shader stores per pixel. A pass's list of them is its output order, written
// once: the shader's SPECAA_PASS_VALUES is generated from it (withPassValues), the model reads
// its inputs and writes its results by name through it (offsetOf, ModelValues), and its cases
// are the results in list order (casesOf).
enum class ValueShape { Scalar, Vec2, Vec3, Mat2 };
struct PassValue {
    const char* variable; // the shader variable
    ValueShape shape;
    const char* function;  // the checked function it is the result of; nullptr for an input
    bool toFloat = false;  // an integer variable, stored converted to float
    int callArguments = 0; // the arguments the shader passes `function` (a skipped form's macro)
};

// A pass's list, as its kValues array (constexpr, so that the gate's arrays are sized from it).
using PassValues = std::span<const PassValue>;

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

// Where `variable` starts within a pixel's floats. Throws specaa::Error (internal) when absent.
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
[[nodiscard]] std::string withPassValues(const std::string& text, PassValues values, Language language);

// The model's results of one pixel, written by variable into `out` (the results' floats in list
// order); complete() says whether every result was written (each at most once: a second write
// throws). Lists of up to 64 values.
template <class T> class ModelValues {
public:
    ModelValues(PassValues values, T* out) : values_(values), out_(out), inputs_(inputCountOf(values)) {}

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
        for (std::size_t i = 0; i < values_.size() && i < 64; ++i) {
            const PassValue& value = values_[i];
            if (std::string_view(value.variable) == variable) {
                const std::uint64_t bit = std::uint64_t{1} << i;
                if (!value.function || value.shape != shape || (written_ & bit)) {
                    throw Error(std::string("internal: the model writes ") + variable + " twice, as another shape or as an input");
                }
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

// Gates every pixel of `data` (kImageSize^2 pixels of `stride` floats: `inputCount` inputs, then
// each case's `width` results in `cases` order) against the model, which `model(data, x, y, out)`
// evaluates for out of double (ideal), float (the CPU's rounding) and Interval32 (the allowed
// range), kValues floats each. `contract(pixel, caseIndex)` says whether that pixel is in the case's
// contract and whether it is gated. Returns one CaseResult per case, of `kind` in `language`.
template <int kValues, class Model, class Contract>
[[nodiscard]] std::vector<CaseResult> gatePixels(const float* data, int stride, int inputCount, const std::vector<FormCase>& cases, Language language,
                                                 const char* kind, const Model& model, const Contract& contract)
{
    std::vector<CaseResult> results(cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
        results[c].function = cases[c].name;
        results[c].language = language;
        results[c].kind = kind;
    }
    for (std::uint32_t y = 0; y < kImageSize; ++y) {
        for (std::uint32_t x = 0; x < kImageSize; ++x) {
            double ideal[kValues];
            float cpuFloat[kValues];
            double cpu[kValues];
            Interval32 intervals[kValues];
            AllowedRange allowed[kValues];
            model(data, x, y, ideal);
            model(data, x, y, cpuFloat);
            model(data, x, y, intervals);
            for (int i = 0; i < kValues; ++i) {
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
                std::tie(check.inContract, check.gated) = contract(pixel, c);
                (void)recordOutput(results[c], check);
                offset += cases[c].width;
            }
            if (offset != kValues) throw Error("internal: the cases' widths do not add up to the model's values");
        }
    }
    return results;
}

} // namespace specaa::formpass
