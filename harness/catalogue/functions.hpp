// The registry of shader functions under test: their arguments, result shape and model.
#pragma once

#include "specaa/half.hpp"
#include "specaa/interval.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace specaa {

// What an argument means; decides its random distribution, its extreme values and its contract.
enum class Domain {
    UnitInterval, // alpha2, alpha, perceptual roughness, smoothness: [0, 1]
    Derivative,   // a screen-space difference: any finite value
    UnitVector,   // a unit tangent-space vector (half vector)
    Direction,    // a unit world-space direction (view, light)
    FrameAxis,    // one row of an orthonormal tangent frame
    Sigma2,       // pixel-filter variance: > 0
    Kappa,        // clamp on the kernel: [0, 1]
    Alpha2Matrix, // a symmetric 2x2 alpha2 matrix, passed as 3 floats (xx, xy, yy): SPD, eigenvalues in (0, 1]
    CosSin,       // a rotation (cos theta, sin theta): a unit 2-vector
    NormalLength, // length of a filtered, unnormalised normal-map normal: any finite value (1 is a flat map)
};

// The arithmetic the shader runs in: float32; binary16 (float16_t, half) where the device has it;
// or relaxed precision (GLSL mediump, HLSL min16float), where each operation may run in binary16
// or float32 and is gated against binary16's bounds, which contain float32's.
enum class Precision { Fp32, Fp16, Relaxed };
[[nodiscard]] const char* precisionName(Precision precision);
[[nodiscard]] const FloatFormat& formatOf(Precision precision);

struct ArgSpec {
    std::string name;
    int width = 1; // floats passed: 1 scalar, 2 vec2, 3 vec3 or an Alpha2Matrix (xx, xy, yy)
    Domain domain = Domain::UnitInterval;
};

struct FunctionSpec {
    std::string name; // the shader function's name, the same in GLSL and HLSL
    std::vector<ArgSpec> args;
    int resultWidth = 1;         // number of floats written: 1, 2, 3 or 4 (a vec4, or a 2x2 matrix, row-major)
    bool resultIsMatrix = false; // a 2x2 matrix result
    bool hasFrameArgs = false;   // FrameAxis arguments form one orthonormal frame, drawn together
    // Contract refinements beyond each argument's domain (see inContract):
    bool needsNonzeroZ = false;      // divides by |z| of its unit vector: |z| >= the smallest normal
    bool needsHalfvector = false;    // view and light must not be opposite
    bool needsAboveHorizon = false;  // every unit vector has z >= aboveHorizonLimit(format)
    bool quarticDerivatives = false; // derivatives enter to the fourth power: |d| <= quarticDerivativeLimit(format)
    bool anyFiniteMatrix = false;    // an Alpha2Matrix argument may be any symmetric matrix with |entries| <= largest / 4

    void (*evaluateDouble)(const double* inputs, double* outputs) = nullptr;
    void (*evaluateFloat)(const float* inputs, float* outputs) = nullptr;
    void (*evaluateInterval32)(const Interval32* inputs, Interval32* outputs) = nullptr;
    void (*evaluateHalf)(const Half* inputs, Half* outputs) = nullptr;
    void (*evaluateInterval16)(const Interval16* inputs, Interval16* outputs) = nullptr;
    void (*evaluateIntervalRelaxed)(const IntervalRelaxed* inputs, IntervalRelaxed* outputs) = nullptr;

    [[nodiscard]] int inputStride() const;
};

// True when the input lies inside the function's documented contract for the given format; there
// the output must be finite (and in its interval).
[[nodiscard]] bool inContract(const FunctionSpec& spec, const float* input, const FloatFormat& format);

// Contract limits that depend on the format (the header comments state them).
// The eigenvalue range of an Alpha2Matrix for the matrix GGX: [alpha2MatrixMinEigenvalue, 1].
[[nodiscard]] double alpha2MatrixMinEigenvalue(const FloatFormat& format);
// The smallest z of a direction for specaaGgxMatrixLambda and specaaGgxMatrixSpecular.
[[nodiscard]] double aboveHorizonLimit(const FloatFormat& format);
// (largest finite / 64)^(1/4): derivatives of the stable anisotropic filter, whose det K is quartic.
[[nodiscard]] double quarticDerivativeLimit(const FloatFormat& format);

[[nodiscard]] const std::vector<FunctionSpec>& functionRegistry();
// nullptr when no function has that name.
[[nodiscard]] const FunctionSpec* findFunction(const std::string& name);
// The functions named by --function options, in order; all of them for none. Throws
// specaa::Error for an unknown name or one given twice.
[[nodiscard]] std::vector<const FunctionSpec*> selectFunctions(const std::vector<std::string>& names);

} // namespace specaa
