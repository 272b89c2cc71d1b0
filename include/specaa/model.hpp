// specaa reference model: every shader function of glsl/ and hlsl/, op for op.
// SPDX-License-Identifier: MIT
//
// Templated on the scalar type T so that one expression of each function serves three purposes:
//   T = double              the ideal value (the reference);
//   T = float               a CPU evaluation of the same op sequence (algorithm error);
//   T = specaa::Interval<F> every result a conforming Vulkan implementation may return for the
//                           op sequence in format F (the conformance gate; see interval.hpp).
// Scalar primitives (sqrt, inverseSqrt, abs, min, max, saturate, sum3, dot, normalize) are found by
// unqualified lookup, so an interval type supplies its own through argument-dependent lookup.
// Keep each function identical in operation order to its shader twin: a reordering here changes
// what the gate accepts.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <concepts>
#include <numbers>

namespace specaa::model {

template <class T> using Vec2 = glm::vec<2, T, glm::defaultp>;
template <class T> using Vec3 = glm::vec<3, T, glm::defaultp>;
template <class T> using Vec4 = glm::vec<4, T, glm::defaultp>;
template <class T> using Mat2 = glm::mat<2, 2, T, glm::defaultp>;

// Presets, as the shader headers define them (the shader rounds them to its float format).
inline constexpr double kSigma2I3D2019 = 0.25;
inline constexpr double kSigma2JCGT2021 = 0.5 * std::numbers::inv_pi;
inline constexpr double kKappaDefault = 0.18;
inline constexpr double kDefaultSigma2 = kSigma2JCGT2021;
inline constexpr double kDefaultKappa = kKappaDefault;
inline constexpr double kInvPi = std::numbers::inv_pi; // SPECAA_INV_PI
inline constexpr double kTiny = 0x1p-14;               // SPECAA_TINY, the smallest normal binary16 value
inline constexpr double kMixtureMinCos2 = 0x1p-6;      // SPECAA_MIXTURE_MIN_COS2

// ---- scalar primitives for built-in floating-point types (GLSL/HLSL semantics) -------------------
template <std::floating_point T> T sqrt(T x) { return std::sqrt(x); }
template <std::floating_point T> T inverseSqrt(T x) { return T(1) / std::sqrt(x); }
template <std::floating_point T> T abs(T x) { return std::fabs(x); }
template <std::floating_point T> T min(T a, T b) { return b < a ? b : a; }
template <std::floating_point T> T max(T a, T b) { return a < b ? b : a; }
template <std::floating_point T> T floor(T x) { return std::floor(x); }
template <std::floating_point T> T exp(T x) { return std::exp(x); }
// x >= threshold ? ifTrue : ifFalse (a select: both sides are evaluated, as on the GPU).
template <std::floating_point T> T selectIfGreaterEqual(T x, T threshold, T ifTrue, T ifFalse) { return x >= threshold ? ifTrue : ifFalse; }
// The summation order of a three-term sum (dot) is the compiler's choice; floats use this one.
template <std::floating_point T> T sum3(T a, T b, T c) { return (a + b) + c; }

// x * x and dot(v, v), named so that an interval knows both factors are the same value (and the
// product cannot be negative); the shader writes them as x * x and dot(v, v).
template <std::floating_point T> T square(T x) { return x * x; }

template <class T> T saturate(T x) { return min(max(x, T(0)), T(1)); }
template <class T> Vec2<T> abs(Vec2<T> v) { return {abs(v.x), abs(v.y)}; }
template <class T> Vec2<T> min(Vec2<T> a, Vec2<T> b) { return {min(a.x, b.x), min(a.y, b.y)}; }
template <class T> Vec2<T> saturate(Vec2<T> v) { return {saturate(v.x), saturate(v.y)}; }
template <class T> T dot(Vec2<T> a, Vec2<T> b) { return a.x * b.x + a.y * b.y; }
template <class T> T dot(Vec3<T> a, Vec3<T> b) { return sum3(a.x * b.x, a.y * b.y, a.z * b.z); }
template <class T> T dotSelf(Vec3<T> v) { return sum3(square(v.x), square(v.y), square(v.z)); }
// GLSL/HLSL normalize is specified as v / length(v); v * inverseSqrt(dot(v, v)) is what GPUs run.
// Intervals provide an overload covering both.
template <std::floating_point T> Vec3<T> normalize(Vec3<T> v) { return v / sqrt(dotSelf(v)); }

// ---- roughness domains ------------------------------------------------------------------------
template <class T> T alphaFromPerceptualRoughness(T perceptualRoughness) { return perceptualRoughness * perceptualRoughness; }
template <class T> T perceptualRoughnessFromAlpha(T alpha) { return sqrt(max(alpha, T(0))); }
template <class T> T alpha2FromAlpha(T alpha) { return alpha * alpha; }
template <class T> T alphaFromAlpha2(T alpha2) { return sqrt(max(alpha2, T(0))); }
template <class T> T alpha2FromPerceptualRoughness(T perceptualRoughness)
{
    T alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}
template <class T> T perceptualRoughnessFromAlpha2(T alpha2) { return sqrt(sqrt(max(alpha2, T(0)))); }
template <class T> T alpha2FromSmoothness(T smoothness)
{
    T perceptualRoughness = T(1) - smoothness;
    T alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}
template <class T> T smoothnessFromAlpha2(T alpha2) { return T(1) - sqrt(sqrt(max(alpha2, T(0)))); }

// ---- half-vector parameterisations --------------------------------------------------------------
template <class T> Vec2<T> projectedHalfvector(Vec3<T> halfvectorTS) { return {halfvectorTS.x, halfvectorTS.y}; }
template <class T> Vec2<T> slopeHalfvector(Vec3<T> halfvectorTS)
{
    T z = abs(halfvectorTS.z);
    return {halfvectorTS.x / z, halfvectorTS.y / z};
}
template <class T> Vec3<T> halfvectorTS(Vec3<T> tangentWS, Vec3<T> bitangentWS, Vec3<T> normalWS, Vec3<T> viewWS, Vec3<T> lightWS)
{
    Vec3<T> halfvectorWS = normalize(viewWS + lightWS);
    return {dot(tangentWS, halfvectorWS), dot(bitangentWS, halfvectorWS), dot(normalWS, halfvectorWS)};
}

// ---- forward filters ----------------------------------------------------------------------------
// Returns A' with A'[0][1] == A'[1][0]; GLM is column-major, and the matrix is symmetric.
template <class T> Mat2<T> filterAnisotropic(Vec2<T> alpha2XY, Vec2<T> deltaU, Vec2<T> deltaV, T sigma2)
{
    T twoSigma2 = T(2) * sigma2;
    T alpha2XX = alpha2XY.x + twoSigma2 * (square(deltaU.x) + square(deltaV.x));
    T alpha2XYOff = twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y);
    T alpha2YY = alpha2XY.y + twoSigma2 * (square(deltaU.y) + square(deltaV.y));
    return Mat2<T>(Vec2<T>(alpha2XX, alpha2XYOff), Vec2<T>(alpha2XYOff, alpha2YY));
}

template <class T> Vec2<T> filterAxisAligned(Vec2<T> alpha2XY, Vec2<T> deltaU, Vec2<T> deltaV, T sigma2, T kappa)
{
    Vec2<T> boundingRectangle = abs(deltaU) + abs(deltaV);
    T twoSigma2 = T(2) * sigma2;
    Vec2<T> kernelAlpha2 = min(Vec2<T>(twoSigma2 * square(boundingRectangle.x), twoSigma2 * square(boundingRectangle.y)), Vec2<T>(kappa, kappa));
    return saturate(alpha2XY + kernelAlpha2);
}

template <class T> Vec2<T> filterKaplanyan2016(Vec2<T> alpha2XY, Vec2<T> deltaUSlope, Vec2<T> deltaVSlope, T sigma2, T kappa)
{
    return filterAxisAligned(alpha2XY, deltaUSlope, deltaVSlope, sigma2, kappa);
}

// ---- isotropic normal-based filters -------------------------------------------------------------
template <class T> T addClampedKernel(T alpha2, T kernelAlpha2, T kappa) { return saturate(alpha2 + min(kernelAlpha2, kappa)); }

template <class T> T filterIsotropic(T alpha2, Vec3<T> dndx, Vec3<T> dndy, T sigma2, T kappa)
{
    T variance = sigma2 * (dotSelf(dndx) + dotSelf(dndy));
    return addClampedKernel(alpha2, variance, kappa);
}

template <class T> T filterIsotropicMaxEigenvalue(T alpha2, Vec3<T> dndx, Vec3<T> dndy, T sigma2, T kappa)
{
    T gramXX = dotSelf(dndx);
    T gramYY = dotSelf(dndy);
    T gramXY = dot(dndx, dndy);
    T trace = gramXX + gramYY;
    T halfDifference = T(0.5) * (gramXX - gramYY);
    T lambdaMax = T(0.5) * trace + sqrt(square(halfDifference) + square(gramXY));
    T kernelAlpha2 = selectIfGreaterEqual(sigma2 * trace, kappa, kappa, (T(2) * sigma2) * lambdaMax);
    return addClampedKernel(alpha2, kernelAlpha2, kappa);
}

template <class T> T filterIsotropicSumEigenvalues(T alpha2, Vec3<T> dndx, Vec3<T> dndy, T sigma2, T kappa)
{
    T trace = dotSelf(dndx) + dotSelf(dndy);
    return addClampedKernel(alpha2, (T(2) * sigma2) * trace, kappa);
}

template <class T> T filterKaplanyan2016Deferred(T alpha2, Vec2<T> deltaU, Vec2<T> deltaV, T sigma2, T kappa)
{
    Vec2<T> boundingRectangle = abs(deltaU) + abs(deltaV);
    T maxWidth = max(boundingRectangle.x, boundingRectangle.y);
    T variance = sigma2 * square(maxWidth);
    return addClampedKernel(alpha2, T(2) * variance, kappa);
}

// ---- normal maps (vMF length term, LEAN covariance) ----------------------------------------------
template <class T> T normalMapVarianceAlpha2(T averageNormalLength)
{
    T clampedLength = min(max(averageNormalLength, T(0.5)), T(1));
    T oneMinusLength2 = (T(1) - clampedLength) * (T(1) + clampedLength);
    return (T(2) * oneMinusLength2) / (clampedLength * (T(3) - square(clampedLength)));
}

template <class T> Mat2<T> normalMapCovarianceAlpha2(Vec2<T> meanSlope, Vec3<T> secondMoments)
{
    T varianceX = max(secondMoments.x - square(meanSlope.x), T(0));
    T varianceY = max(secondMoments.z - square(meanSlope.y), T(0));
    T covariance = secondMoments.y - meanSlope.x * meanSlope.y;
    T bound = sqrt(varianceX * varianceY);
    T covarianceClamped = min(max(covariance, -bound), bound);
    T alpha2XX = T(2) * varianceX;
    T alpha2XYOff = T(2) * covarianceClamped;
    T alpha2YY = T(2) * varianceY;
    return Mat2<T>(Vec2<T>(alpha2XX, alpha2XYOff), Vec2<T>(alpha2XYOff, alpha2YY));
}

template <class T> T filterIsotropicNormalMapped(T alpha2, Vec3<T> dndx, Vec3<T> dndy, T averageNormalLength, T sigma2, T kappa)
{
    T mapAlpha2 = normalMapVarianceAlpha2(averageNormalLength);
    return filterIsotropic(alpha2 + mapAlpha2, dndx, dndy, sigma2, kappa);
}

template <class T> Mat2<T> filterAnisotropicNormalMapped(Vec2<T> alpha2XY, Vec2<T> deltaU, Vec2<T> deltaV, Mat2<T> mapAlpha2Matrix, T sigma2)
{
    Mat2<T> filtered = filterAnisotropic(alpha2XY, deltaU, deltaV, sigma2);
    T alpha2XX = filtered[0][0] + mapAlpha2Matrix[0][0];
    T alpha2XYOff = filtered[0][1] + mapAlpha2Matrix[0][1];
    T alpha2YY = filtered[1][1] + mapAlpha2Matrix[1][1];
    return Mat2<T>(Vec2<T>(alpha2XX, alpha2XYOff), Vec2<T>(alpha2XYOff, alpha2YY));
}

// ---- stable forward filters (JCGT 2021: projected-space round trip) ------------------------------
template <class T> Mat2<T> filterAnisotropicStable(Vec2<T> alpha2XY, Vec2<T> deltaU, Vec2<T> deltaV, T sigma2)
{
    T twoSigma2 = T(2) * sigma2;
    T kernelXX = twoSigma2 * (square(deltaU.x) + square(deltaV.x));
    T kernelXY = twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y);
    T kernelYY = twoSigma2 * (square(deltaU.y) + square(deltaV.y));
    T kernelCross = twoSigma2 * (deltaU.x * deltaV.y - deltaU.y * deltaV.x);
    T kernelDeterminant = square(kernelCross);
    T oneMinusAlpha2X = T(1) - alpha2XY.x;
    T oneMinusAlpha2Y = T(1) - alpha2XY.y;
    T onePlusKernelXXScaled = T(1) + kernelXX * oneMinusAlpha2X;
    T onePlusKernelYYScaled = T(1) + kernelYY * oneMinusAlpha2Y;
    T numeratorXX = alpha2XY.x * onePlusKernelYYScaled + oneMinusAlpha2X * (kernelXX + kernelDeterminant * oneMinusAlpha2Y);
    T numeratorYY = alpha2XY.y * onePlusKernelXXScaled + oneMinusAlpha2Y * (kernelYY + kernelDeterminant * oneMinusAlpha2X);
    T denominatorXX = numeratorXX + oneMinusAlpha2X * onePlusKernelYYScaled;
    T denominatorYY = numeratorYY + oneMinusAlpha2Y * onePlusKernelXXScaled;
    T alpha2XYOff = (kernelXY * (oneMinusAlpha2X * oneMinusAlpha2Y)) / denominatorXX;
    return Mat2<T>(Vec2<T>(numeratorXX / denominatorXX, alpha2XYOff), Vec2<T>(alpha2XYOff, numeratorYY / denominatorYY));
}

template <class T> Vec2<T> filterAxisAlignedStable(Vec2<T> alpha2XY, Vec2<T> deltaU, Vec2<T> deltaV, T sigma2, T kappa)
{
    Vec2<T> boundingRectangle = abs(deltaU) + abs(deltaV);
    T twoSigma2 = T(2) * sigma2;
    Vec2<T> kernelProjected = min(Vec2<T>(twoSigma2 * square(boundingRectangle.x), twoSigma2 * square(boundingRectangle.y)), Vec2<T>(kappa, kappa));
    Vec2<T> kernelScaled(kernelProjected.x * (T(1) - alpha2XY.x), kernelProjected.y * (T(1) - alpha2XY.y));
    return {(alpha2XY.x + kernelScaled.x) / (T(1) + kernelScaled.x), (alpha2XY.y + kernelScaled.y) / (T(1) + kernelScaled.y)};
}

// ---- GGX with a 2x2 roughness matrix -------------------------------------------------------------
// The shaders read [0][0], [0][1] and [1][1] only; GLM's [column][row] reads the same entries of a
// symmetric matrix.
// x1 y1 - x2 y2 as specaaDifferenceOfProducts computes it. For double (the ideal) the direct form:
// the products of fp32 or fp16 values are exact in double, so it rounds once. For float, Dekker's
// error-free products with Veltkamp's split, step for step (the host does not contract: no FMA
// target). Half runs it in float, as the shader does (half.hpp); the interval types bound it
// (interval.hpp).
template <std::floating_point T> T differenceOfProducts(T x1, T y1, T x2, T y2) { return x1 * y1 - x2 * y2; }
// Which form the shader under test compiles to (SPECAA_ERROR_FREE_PRODUCTS): error-free where the
// compiler keeps `precise` (glslang), direct where it drops it (Slang 2026.12), either where one
// run checks both compilers against the same model. Set once, before any evaluation.
enum class ProductsForm { ErrorFree, Direct, Either };
inline ProductsForm gProductsForm = ProductsForm::ErrorFree;
struct SplitFloat {
    float high, low;
};
inline SplitFloat veltkampSplit(float x)
{
    const float scaled = 4097.0F * x; // SPECAA_EXACT_SPLITTER
    const float high = scaled - (scaled - x);
    return {high, x - high};
}
inline float differenceOfProducts(float x1, float y1, float x2, float y2)
{
    if (gProductsForm == ProductsForm::Direct) return x1 * y1 - x2 * y2;
    const SplitFloat sx1 = veltkampSplit(x1), sy1 = veltkampSplit(y1), sx2 = veltkampSplit(x2), sy2 = veltkampSplit(y2);
    const float product1 = x1 * y1;
    const float error1 = (((sx1.high * sy1.high - product1) + sx1.high * sy1.low) + sx1.low * sy1.high) + sx1.low * sy1.low;
    const float product2 = x2 * y2;
    const float error2 = (((sx2.high * sy2.high - product2) + sx2.high * sy2.low) + sx2.low * sy2.high) + sx2.low * sy2.low;
    return (product1 - product2) + (error1 - error2);
}

template <class T> T alpha2Determinant(Mat2<T> alpha2Matrix)
{
    return differenceOfProducts(alpha2Matrix[0][0], alpha2Matrix[1][1], alpha2Matrix[0][1], alpha2Matrix[0][1]);
}

// ((a x + b y)^2 + det y^2) / a.
template <class T> T alpha2QuadraticForm(Mat2<T> alpha2Matrix, T alpha2Determinant, Vec2<T> directionXY)
{
    T cross = differenceOfProducts(alpha2Matrix[0][0], directionXY.x, -alpha2Matrix[0][1], directionXY.y);
    return (square(cross) + alpha2Determinant * square(directionXY.y)) / alpha2Matrix[0][0];
}
template <class T> T alpha2QuadraticForm(Mat2<T> alpha2Matrix, Vec2<T> directionXY)
{
    T determinant = alpha2Determinant(alpha2Matrix);
    return alpha2QuadraticForm(alpha2Matrix, determinant, directionXY);
}

template <class T> T ggxMatrixD(Mat2<T> alpha2Matrix, Vec3<T> microNormalTS)
{
    T determinant = alpha2Determinant(alpha2Matrix);
    T cross = differenceOfProducts(alpha2Matrix[0][0], microNormalTS.y, alpha2Matrix[0][1], microNormalTS.x);
    T adjugateForm = (square(cross) + determinant * square(microNormalTS.x)) / alpha2Matrix[0][0];
    T lobe = T(1) / (square(microNormalTS.z) + adjugateForm * (T(1) / determinant));
    T distribution = (inverseSqrt(determinant) * lobe) * (lobe * T(kInvPi));
    return selectIfGreaterEqual(microNormalTS.z, T(0), distribution, T(0));
}

template <class T> T ggxMatrixLambda(Mat2<T> alpha2Matrix, Vec3<T> directionTS)
{
    T projectedAlpha2 = alpha2QuadraticForm(alpha2Matrix, Vec2<T>(directionTS.x, directionTS.y));
    T cosine = max(directionTS.z, T(0));
    T root = sqrt(square(directionTS.z) + projectedAlpha2);
    return projectedAlpha2 / ((T(2) * cosine) * (cosine + root));
}

template <class T> T ggxMatrixG1(Mat2<T> alpha2Matrix, Vec3<T> directionTS)
{
    T projectedAlpha2 = alpha2QuadraticForm(alpha2Matrix, Vec2<T>(directionTS.x, directionTS.y));
    T cosine = max(directionTS.z, T(0));
    return (T(2) * cosine) / (cosine + sqrt(square(directionTS.z) + projectedAlpha2));
}

template <class T> T ggxMatrixG2(Mat2<T> alpha2Matrix, Vec3<T> viewTS, Vec3<T> lightTS)
{
    T viewCosine = max(viewTS.z, T(0));
    T lightCosine = max(lightTS.z, T(0));
    T determinant = alpha2Determinant(alpha2Matrix);
    T viewAlpha2 = alpha2QuadraticForm(alpha2Matrix, determinant, Vec2<T>(viewTS.x, viewTS.y));
    T lightAlpha2 = alpha2QuadraticForm(alpha2Matrix, determinant, Vec2<T>(lightTS.x, lightTS.y));
    T viewRatio = viewCosine / sqrt(square(viewTS.z) + viewAlpha2);
    T lightRatio = lightCosine / sqrt(square(lightTS.z) + lightAlpha2);
    return (T(2) * (viewRatio * lightRatio)) / max(viewRatio + lightRatio, T(kTiny));
}

template <class T> T ggxMatrixSpecularFiltered(Mat2<T> filteredAlpha2Matrix, Mat2<T> materialAlpha2Matrix, Vec3<T> viewTS, Vec3<T> lightTS)
{
    T distribution = ggxMatrixD(filteredAlpha2Matrix, normalize(viewTS + lightTS));
    T viewCosine = max(viewTS.z, T(0));
    T lightCosine = max(lightTS.z, T(0));
    T determinant = alpha2Determinant(materialAlpha2Matrix);
    T viewAlpha2 = alpha2QuadraticForm(materialAlpha2Matrix, determinant, Vec2<T>(viewTS.x, viewTS.y));
    T lightAlpha2 = alpha2QuadraticForm(materialAlpha2Matrix, determinant, Vec2<T>(lightTS.x, lightTS.y));
    T viewRoot = sqrt(square(viewTS.z) + viewAlpha2);
    T lightRoot = sqrt(square(lightTS.z) + lightAlpha2);
    T specular = distribution / (T(2) * (lightCosine * viewRoot + viewCosine * lightRoot));
    // min(v.z, l.z) <= 0 ? 0 : specular
    return selectIfGreaterEqual(T(0), min(viewTS.z, lightTS.z), T(0), specular);
}

template <class T> T ggxMatrixSpecular(Mat2<T> alpha2Matrix, Vec3<T> viewTS, Vec3<T> lightTS)
{
    return ggxMatrixSpecularFiltered(alpha2Matrix, alpha2Matrix, viewTS, lightTS);
}

template <class T> T ggxMatrixMixtureFactor(Mat2<T> filteredAlpha2Matrix, Mat2<T> materialAlpha2Matrix, Vec3<T> microNormalTS)
{
    T filteredDeterminant = alpha2Determinant(filteredAlpha2Matrix);
    T materialDeterminant = alpha2Determinant(materialAlpha2Matrix);
    T ratioRoot = sqrt(materialDeterminant / filteredDeterminant);
    T tailWeight = selectIfGreaterEqual(materialDeterminant, filteredDeterminant, T(1), ratioRoot);
    T cross = differenceOfProducts(filteredAlpha2Matrix[0][0], microNormalTS.y, filteredAlpha2Matrix[0][1], microNormalTS.x);
    T adjugateForm = (square(cross) + filteredDeterminant * square(microNormalTS.x)) / filteredAlpha2Matrix[0][0];
    T cosine2 = max(square(microNormalTS.z), T(kMixtureMinCos2));
    T exponent = (adjugateForm * (T(1) / filteredDeterminant)) / cosine2;
    T beckmannRoot = (T(1) + exponent) * exp(-T(0.5) * exponent);
    return tailWeight + (T(1) - tailWeight) * square(beckmannRoot);
}

template <class T> T ggxMatrixMixtureD(Mat2<T> filteredAlpha2Matrix, Mat2<T> materialAlpha2Matrix, Vec3<T> microNormalTS)
{
    T ggx = ggxMatrixD(filteredAlpha2Matrix, microNormalTS);
    return ggx * ggxMatrixMixtureFactor(filteredAlpha2Matrix, materialAlpha2Matrix, microNormalTS);
}

template <class T> T ggxMatrixSpecularFilteredMixture(Mat2<T> filteredAlpha2Matrix, Mat2<T> materialAlpha2Matrix, Vec3<T> viewTS, Vec3<T> lightTS)
{
    T specular = ggxMatrixSpecularFiltered(filteredAlpha2Matrix, materialAlpha2Matrix, viewTS, lightTS);
    return specular * ggxMatrixMixtureFactor(filteredAlpha2Matrix, materialAlpha2Matrix, normalize(viewTS + lightTS));
}

// ---- eigen split ------------------------------------------------------------------------------
template <class T> Vec4<T> eigenSplitAlpha2(Mat2<T> alpha2Matrix)
{
    T a = alpha2Matrix[0][0];
    T b = alpha2Matrix[0][1];
    T d = alpha2Matrix[1][1];
    T scale = max(max(abs(a) + abs(d), abs(b + b)), T(kTiny));
    T difference = (a - d) / scale;
    T offDiagonal = (b + b) / scale;
    T differenceSize = abs(difference);
    T offDiagonalSize = abs(offDiagonal);
    T ratio = min(min(differenceSize, offDiagonalSize) / max(max(differenceSize, offDiagonalSize), T(kTiny)), T(1));
    T root = sqrt(T(1) + square(ratio));
    T tanWhenDifferenceLarger = ratio / (T(1) + root);
    T tanWhenOffDiagonalLarger = T(1) / (ratio + root);
    T tanSize = selectIfGreaterEqual(differenceSize, offDiagonalSize, tanWhenDifferenceLarger, tanWhenOffDiagonalLarger);
    T orientation = selectIfGreaterEqual(difference, T(0), offDiagonal, -offDiagonal);
    T tanNegative = -tanSize;
    T tanTheta = selectIfGreaterEqual(orientation, T(0), tanSize, tanNegative);
    T cosTheta = inverseSqrt(T(1) + square(tanTheta));
    T sinTheta = tanTheta * cosTheta;
    T crossTerm = T(2) * (b * (cosTheta * sinTheta));
    T alpha2X = (a * square(cosTheta) + d * square(sinTheta)) + crossTerm;
    T alpha2Y = (a * square(sinTheta) + d * square(cosTheta)) - crossTerm;
    return Vec4<T>(max(alpha2X, T(0)), max(alpha2Y, T(0)), cosTheta, sinTheta);
}

template <class T> Vec3<T> rotatedTangent(Vec3<T> tangentWS, Vec3<T> bitangentWS, Vec2<T> cosSin)
{
    return {cosSin.x * tangentWS.x + cosSin.y * bitangentWS.x, cosSin.x * tangentWS.y + cosSin.y * bitangentWS.y,
            cosSin.x * tangentWS.z + cosSin.y * bitangentWS.z};
}

template <class T> Vec3<T> rotatedBitangent(Vec3<T> tangentWS, Vec3<T> bitangentWS, Vec2<T> cosSin)
{
    return {cosSin.x * bitangentWS.x - cosSin.y * tangentWS.x, cosSin.x * bitangentWS.y - cosSin.y * tangentWS.y,
            cosSin.x * bitangentWS.z - cosSin.y * tangentWS.z};
}

// ---- ray tracing and compute: differences from ray cones and ray differentials -----------------
inline constexpr double kMinCosIncidence = 1.0 / 64.0; // SPECAA_MIN_COS_INCIDENCE

template <class T> Vec3<T> rayDifferentialSurfaceDelta(Vec3<T> offsetWS, Vec3<T> rayDirectionWS, Vec3<T> normalWS)
{
    T cosIncidence = dot(normalWS, rayDirectionWS);
    T safeCosMagnitude = max(abs(cosIncidence), T(kMinCosIncidence));
    T alongRayFront = dot(normalWS, offsetWS) / safeCosMagnitude;
    T alongRay = selectIfGreaterEqual(cosIncidence, T(0), alongRayFront, -alongRayFront);
    return {offsetWS.x - rayDirectionWS.x * alongRay, offsetWS.y - rayDirectionWS.y * alongRay, offsetWS.z - rayDirectionWS.z * alongRay};
}

template <class T> Vec3<T> rayConeSurfaceDelta(Vec3<T> axisWS, Vec3<T> rayDirectionWS, Vec3<T> normalWS, T spreadAngle, T hitDistance)
{
    T coneWidth = spreadAngle * hitDistance;
    return rayDifferentialSurfaceDelta(Vec3<T>(axisWS.x * coneWidth, axisWS.y * coneWidth, axisWS.z * coneWidth), rayDirectionWS, normalWS);
}

template <class T> Vec3<T> rayNormalDelta(Vec3<T> positionDeltaWS, Vec3<T> normalWS, T curvature)
{
    T normalPart = dot(normalWS, positionDeltaWS);
    return {(positionDeltaWS.x - normalWS.x * normalPart) * curvature, (positionDeltaWS.y - normalWS.y * normalPart) * curvature,
            (positionDeltaWS.z - normalWS.z * normalPart) * curvature};
}

} // namespace specaa::model
