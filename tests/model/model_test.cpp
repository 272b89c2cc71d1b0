// Properties of the double-precision model that need no tolerance, and a few that need one
// derived from rounding-error analysis (stated next to each).
#include "specaa/model.hpp"
#include "specaa/model_fragment.hpp"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace {

using namespace specaa::model;
using V2 = Vec2<double>;
using V3 = Vec3<double>;
using M2 = Mat2<double>;

constexpr double kSigma2 = 0.25;
constexpr double kKappa = 0.18;

struct RandomFootprint {
    V2 alpha2XY, deltaU, deltaV;
    double alpha2;
    V3 dndx, dndy;
};

// Derivative magnitudes spread over 2^-12 .. 2^2 per pixel: from negligible to clamped kernels.
RandomFootprint randomFootprint(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_real_distribution<double> exponent(-12.0, 2.0);
    auto derivative = [&] { return (unit(rng) < 0.5 ? -1.0 : 1.0) * std::exp2(exponent(rng)); };
    return {{unit(rng), unit(rng)},
            {derivative(), derivative()},
            {derivative(), derivative()},
            unit(rng),
            {derivative(), derivative(), derivative()},
            {derivative(), derivative(), derivative()}};
}

class ModelProperties : public ::testing::Test {
protected:
    std::mt19937_64 rng{20190101};
    static constexpr int kTrials = 20000;
};

TEST_F(ModelProperties, FilteredRoughnessIsAtLeastTheInput)
{
    for (int i = 0; i < kTrials; ++i) {
        const RandomFootprint f = randomFootprint(rng);
        const V2 axis = filterAxisAligned(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa);
        EXPECT_GE(axis.x, f.alpha2XY.x);
        EXPECT_GE(axis.y, f.alpha2XY.y);
        EXPECT_GE(filterKaplanyan2016(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa).x, f.alpha2XY.x);
        EXPECT_GE(filterIsotropic(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), f.alpha2);
        EXPECT_GE(filterIsotropicMaxEigenvalue(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), f.alpha2);
        EXPECT_GE(filterIsotropicSumEigenvalues(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), f.alpha2);
        EXPECT_GE(filterKaplanyan2016Deferred(f.alpha2, f.deltaU, f.deltaV, kSigma2, kKappa), f.alpha2);
        // A' - diag(alpha2) = 2 sigma2 (dU dU^T + dV dV^T) is positive semidefinite: non-negative
        // diagonal and determinant. The determinant is a difference of products of values rounded
        // once or twice, so allow 8 ulp of the product magnitude (|a d| + |b c|).
        const M2 a = filterAnisotropic(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const double kxx = a[0][0] - f.alpha2XY.x, kyy = a[1][1] - f.alpha2XY.y, kxy = a[1][0];
        EXPECT_GE(kxx, 0.0);
        EXPECT_GE(kyy, 0.0);
        const double scale = std::fabs(a[0][0] * a[1][1]) + kxy * kxy;
        EXPECT_GE(kxx * kyy - kxy * kxy, -8.0 * std::numeric_limits<double>::epsilon() * scale);
    }
}

TEST_F(ModelProperties, ZeroDerivativesReturnTheInputExactly)
{
    const V2 zero2(0.0);
    const V3 zero3(0.0);
    for (int i = 0; i < kTrials; ++i) {
        const RandomFootprint f = randomFootprint(rng);
        EXPECT_EQ(filterAxisAligned(f.alpha2XY, zero2, zero2, kSigma2, kKappa), f.alpha2XY);
        EXPECT_EQ(filterKaplanyan2016Deferred(f.alpha2, zero2, zero2, kSigma2, kKappa), f.alpha2);
        EXPECT_EQ(filterIsotropic(f.alpha2, zero3, zero3, kSigma2, kKappa), f.alpha2);
        EXPECT_EQ(filterIsotropicMaxEigenvalue(f.alpha2, zero3, zero3, kSigma2, kKappa), f.alpha2);
        EXPECT_EQ(filterIsotropicSumEigenvalues(f.alpha2, zero3, zero3, kSigma2, kKappa), f.alpha2);
        const M2 a = filterAnisotropic(f.alpha2XY, zero2, zero2, kSigma2);
        EXPECT_EQ(a, M2(V2(f.alpha2XY.x, 0.0), V2(0.0, f.alpha2XY.y)));
    }
}

TEST_F(ModelProperties, SaturatingFiltersStayInTheUnitIntervalAndAddAtMostKappa)
{
    for (int i = 0; i < kTrials; ++i) {
        RandomFootprint f = randomFootprint(rng);
        f.deltaU *= 64.0; // push many kernels into the clamp
        f.dndx *= 64.0;
        for (double value :
             {filterIsotropic(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), filterIsotropicMaxEigenvalue(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa),
              filterIsotropicSumEigenvalues(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa),
              filterKaplanyan2016Deferred(f.alpha2, f.deltaU, f.deltaV, kSigma2, kKappa)}) {
            EXPECT_GE(value, 0.0);
            EXPECT_LE(value, 1.0);
            EXPECT_LE(value, f.alpha2 + kKappa);
        }
        const V2 axis = filterAxisAligned(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa);
        EXPECT_LE(axis.x, 1.0);
        EXPECT_LE(axis.y, std::min(1.0, f.alpha2XY.y + kKappa));
    }
}

TEST_F(ModelProperties, SwappingOrNegatingDerivativesChangesNothing)
{
    // Sums of squares and |x| + |y| are exactly symmetric in IEEE arithmetic: compare with ==.
    for (int i = 0; i < kTrials; ++i) {
        const RandomFootprint f = randomFootprint(rng);
        EXPECT_EQ(filterAnisotropic(f.alpha2XY, f.deltaU, f.deltaV, kSigma2), filterAnisotropic(f.alpha2XY, f.deltaV, f.deltaU, kSigma2));
        EXPECT_EQ(filterAnisotropic(f.alpha2XY, f.deltaU, f.deltaV, kSigma2), filterAnisotropic(f.alpha2XY, -f.deltaU, f.deltaV, kSigma2));
        EXPECT_EQ(filterAxisAligned(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa),
                  filterAxisAligned(f.alpha2XY, f.deltaV, -f.deltaU, kSigma2, kKappa));
        EXPECT_EQ(filterKaplanyan2016Deferred(f.alpha2, f.deltaU, f.deltaV, kSigma2, kKappa),
                  filterKaplanyan2016Deferred(f.alpha2, -f.deltaV, f.deltaU, kSigma2, kKappa));
        EXPECT_EQ(filterIsotropic(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), filterIsotropic(f.alpha2, f.dndy, -f.dndx, kSigma2, kKappa));
        EXPECT_EQ(filterIsotropicMaxEigenvalue(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa),
                  filterIsotropicMaxEigenvalue(f.alpha2, -f.dndy, f.dndx, kSigma2, kKappa));
        EXPECT_EQ(filterIsotropicSumEigenvalues(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa),
                  filterIsotropicSumEigenvalues(f.alpha2, f.dndy, f.dndx, kSigma2, kKappa));
    }
}

// Rotating the screen axes by theta mixes the derivatives: (dU, dV) -> (c dU - s dV, s dU + c dV).
// The covariance sum dU dU^T + dV dV^T is invariant. Error bound: each rotated component carries
// at most 3 rounding errors (two products, one sum) relative to |dU| + |dV|, and squaring and
// summing add 4 more, so |difference| <= 16 eps (|dU|^2 + |dV|^2) with margin.
TEST_F(ModelProperties, RotatingScreenAxesChangesNothingForAnisotropicAndIsotropic)
{
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    std::uniform_real_distribution<double> angle(0.0, 2.0 * 3.14159265358979);
    for (int i = 0; i < kTrials; ++i) {
        const RandomFootprint f = randomFootprint(rng);
        const double theta = angle(rng);
        const double c = std::cos(theta), s = std::sin(theta);
        const V2 u2 = c * f.deltaU - s * f.deltaV, v2 = s * f.deltaU + c * f.deltaV;
        const V3 u3 = c * f.dndx - s * f.dndy, v3 = s * f.dndx + c * f.dndy;
        const double scale2 = 2.0 * kSigma2 * (dot(f.deltaU, f.deltaU) + dot(f.deltaV, f.deltaV));
        const M2 a = filterAnisotropic(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const M2 b = filterAnisotropic(f.alpha2XY, u2, v2, kSigma2);
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) EXPECT_NEAR(a[col][row], b[col][row], 16.0 * kEps * (scale2 + 1.0));
        }
        const double scale3 = kSigma2 * (dot(f.dndx, f.dndx) + dot(f.dndy, f.dndy));
        EXPECT_NEAR(filterIsotropic(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa), filterIsotropic(f.alpha2, u3, v3, kSigma2, kKappa),
                    16.0 * kEps * (scale3 + 1.0));
        // lambdaMax is rotation invariant too; its sqrt of a difference loses up to half the
        // digits only when the Gram matrix is nearly a multiple of I, where both sides agree to
        // sqrt(eps) of the trace.
        EXPECT_NEAR(filterIsotropicMaxEigenvalue(f.alpha2, f.dndx, f.dndy, kSigma2, kKappa),
                    filterIsotropicMaxEigenvalue(f.alpha2, u3, v3, kSigma2, kKappa), 16.0 * std::sqrt(kEps) * (2.0 * scale3 + 1.0));
    }
}

TEST(ModelOrientation, AnisotropicKernelIsTheSumOfOuterProductsNotTheGramMatrix)
{
    // Asymmetric derivatives: D D^T and D^T D differ, which is what GLSL's column-major mat2
    // gets wrong when the I3D 2019 slides' HLSL mul(transpose(delta), delta) is ported literally.
    const V2 deltaU(0.3, 0.1), deltaV(-0.05, 0.2);
    const V2 zero(0.0);
    const M2 model = filterAnisotropic(zero, deltaU, deltaV, kSigma2);
    const M2 outerProducts = 2.0 * kSigma2 * (glm::outerProduct(deltaU, deltaU) + glm::outerProduct(deltaV, deltaV));
    const M2 columnsD(deltaU, deltaV);                                                // GLSL mat2(deltaU, deltaV): columns
    const M2 portedLiterally = 2.0 * kSigma2 * (glm::transpose(columnsD) * columnsD); // the Gram matrix
    for (int col = 0; col < 2; ++col) {
        for (int row = 0; row < 2; ++row) EXPECT_DOUBLE_EQ(model[col][row], outerProducts[col][row]);
    }
    // By hand: 0.04625 against 0.05 and 0.0175 against 0.01: far beyond rounding (1e-17).
    EXPECT_GT(std::fabs(model[0][0] - portedLiterally[0][0]), 1e-3);
    EXPECT_GT(std::fabs(model[1][0] - portedLiterally[1][0]), 1e-3);
    EXPECT_EQ(model[0][1], model[1][0]); // exactly symmetric
}

TEST_F(ModelProperties, EigenvalueKernelsAreOrderedAverageMaxSum)
{
    // lambdaMin + lambdaMax = trace and lambdaMax >= trace / 2, so before the clamp
    // sigma2 trace <= 2 sigma2 lambdaMax <= 2 sigma2 trace; with kappa = 1 and alpha2 = 0 the
    // filters return the kernels. lambdaMax is computed through a square root of a cancelling
    // difference: allow 4 eps of the trace kernel.
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < kTrials; ++i) {
        RandomFootprint f = randomFootprint(rng);
        f.dndx *= 0.05;
        f.dndy *= 0.05;
        const double average = filterIsotropic(0.0, f.dndx, f.dndy, kSigma2, 1.0);
        const double maximum = filterIsotropicMaxEigenvalue(0.0, f.dndx, f.dndy, kSigma2, 1.0);
        const double sum = filterIsotropicSumEigenvalues(0.0, f.dndx, f.dndy, kSigma2, 1.0);
        if (sum >= 1.0) continue; // saturated
        EXPECT_LE(average, maximum + 4.0 * kEps * sum);
        EXPECT_LE(maximum, sum + 4.0 * kEps * sum);
        // Cross-check lambdaMax against the Gram matrix's characteristic polynomial.
        const double gxx = dot(f.dndx, f.dndx), gyy = dot(f.dndy, f.dndy), gxy = dot(f.dndx, f.dndy);
        const double lambda = maximum / (2.0 * kSigma2);
        EXPECT_NEAR((gxx - lambda) * (gyy - lambda) - gxy * gxy, 0.0, 64.0 * kEps * (gxx + gyy) * (gxx + gyy));
    }
}

TEST_F(ModelProperties, AxisAlignedOverFiltersTheAnisotropicDiagonal)
{
    // (|a| + |b|)^2 >= a^2 + b^2: the bounding rectangle is biased upward (exact in this order up
    // to one rounding of each side, 4 eps relative).
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < kTrials; ++i) {
        const RandomFootprint f = randomFootprint(rng);
        const V2 axis = filterAxisAligned(V2(0.0), f.deltaU, f.deltaV, kSigma2, 1.0);
        const M2 a = filterAnisotropic(V2(0.0), f.deltaU, f.deltaV, kSigma2);
        EXPECT_GE(axis.x, std::min(1.0, a[0][0]) * (1.0 - 4.0 * kEps));
        EXPECT_GE(axis.y, std::min(1.0, a[1][1]) * (1.0 - 4.0 * kEps));
    }
}

TEST(ModelDomains, ConversionsRoundTripAndClampNegativeInput)
{
    for (double r = 0.0; r <= 1.0; r += 1.0 / 64.0) {
        EXPECT_NEAR(perceptualRoughnessFromAlpha2(alpha2FromPerceptualRoughness(r)), r, 1e-15);
        EXPECT_NEAR(perceptualRoughnessFromAlpha(alphaFromPerceptualRoughness(r)), r, 1e-15);
        EXPECT_NEAR(alphaFromAlpha2(alpha2FromAlpha(r)), r, 1e-15);
        EXPECT_NEAR(smoothnessFromAlpha2(alpha2FromSmoothness(r)), r, 1e-15);
        EXPECT_DOUBLE_EQ(alpha2FromPerceptualRoughness(r), r * r * r * r);
        EXPECT_DOUBLE_EQ(alpha2FromSmoothness(r), alpha2FromPerceptualRoughness(1.0 - r));
    }
    EXPECT_EQ(alphaFromAlpha2(-0.5), 0.0);
    EXPECT_EQ(perceptualRoughnessFromAlpha2(-0.5), 0.0);
    EXPECT_EQ(smoothnessFromAlpha2(-0.5), 1.0);
}

TEST(ModelHalfvector, ProjectedIsBoundedWhereSlopeBlowsUp)
{
    for (double z : {1.0, 1e-2, 1e-4, 1e-8}) {
        const double xy = std::sqrt(1.0 - z * z);
        const V3 h(xy * 0.8, xy * 0.6, z);
        const V2 projected = projectedHalfvector(h);
        const V2 slope = slopeHalfvector(h);
        EXPECT_LE(glm::length(projected), 1.0 + 1e-15);
        EXPECT_NEAR(glm::length(slope), xy / z, 1e-12 * xy / z);
    }
    // The half vector from world-space directions: unit, and z = n . h.
    const V3 t(1, 0, 0), b(0, 1, 0), n(0, 0, 1), v(0, 0.6, 0.8), l(0, -0.6, 0.8);
    const V3 h = halfvectorTS(t, b, n, v, l);
    EXPECT_NEAR(h.x, 0.0, 1e-15);
    EXPECT_NEAR(h.y, 0.0, 1e-15);
    EXPECT_NEAR(h.z, 1.0, 1e-15);
}

TEST(ModelFragment, FineDifferencesFollowTheQuadLayout)
{
    const Quad<double> quad{1.0, 3.0, 10.0, 30.0}; // (x0,y0) (x1,y0) (x0,y1) (x1,y1)
    EXPECT_EQ(ddxFine(quad, {0, 0}), 2.0);
    EXPECT_EQ(ddxFine(quad, {1, 0}), 2.0);
    EXPECT_EQ(ddxFine(quad, {0, 1}), 20.0);
    EXPECT_EQ(ddyFine(quad, {0, 0}), 9.0);
    EXPECT_EQ(ddyFine(quad, {1, 1}), 27.0);
}

TEST(ModelFragment, Kaplanyan2016QuadAverageUsesHorizontalAndVerticalNeighbours)
{
    // With normals varying only along x, every pixel of the quad gets the same "average" (its
    // horizontal neighbour plus its own column's value), so its differences, and the kernel, are 0.
    Quad<V3> normal, tangent, bitangent, frameNormal;
    Quad<V2> fragCoord;
    for (int i = 0; i < 4; ++i) {
        const double x = (i & 1) + 0.5, y = (i >> 1) + 0.5;
        normal[i] = glm::normalize(V3(0.1 * x, 0.0, 1.0));
        tangent[i] = V3(1, 0, 0);
        bitangent[i] = V3(0, 1, 0);
        frameNormal[i] = V3(0, 0, 1);
        fragCoord[i] = V2(x, y);
    }
    for (int p = 0; p < 4; ++p) {
        const double filtered =
            filterKaplanyan2016DeferredFragment(0.01, normal, tangent, bitangent, frameNormal, fragCoord, QuadPixel{p & 1, p >> 1}, 0.25, 0.18);
        EXPECT_NEAR(filtered, 0.01, 1e-15);
    }
}

// ---- ray cones and ray differentials ----------------------------------------------------------

TEST(RayDifferentials, TransferLandsOnTheTangentPlaneAlongTheRay)
{
    const V3 normal = glm::normalize(V3(0.2, -0.3, 0.9));
    const V3 ray = glm::normalize(V3(0.5, 0.1, -0.8));
    const V3 offset(0.01, -0.02, 0.005);
    const V3 delta = rayDifferentialSurfaceDelta(offset, ray, normal);
    EXPECT_NEAR(glm::dot(delta, normal), 0.0, 1e-15);                      // on the plane
    EXPECT_NEAR(glm::length(glm::cross(offset - delta, ray)), 0.0, 1e-15); // moved along the ray
}

TEST(RayDifferentials, ConeFootprintStretchesByOneOverCosine)
{
    // A plane z = 0 seen at 60 degrees from its normal: the axis in the plane of incidence grows by
    // 1 / cos 60 = 2, the axis across it keeps the cone width spreadAngle * hitDistance.
    const V3 normal(0.0, 0.0, 1.0);
    const V3 ray(std::sin(std::numbers::pi / 3.0), 0.0, -std::cos(std::numbers::pi / 3.0));
    const V3 acrossAxis(0.0, 1.0, 0.0);
    const V3 inPlaneAxis = glm::cross(ray, acrossAxis);
    const double spreadAngle = 1e-3, hitDistance = 7.0;
    EXPECT_NEAR(glm::length(rayConeSurfaceDelta(acrossAxis, ray, normal, spreadAngle, hitDistance)), 7e-3, 1e-15);
    EXPECT_NEAR(glm::length(rayConeSurfaceDelta(inPlaneAxis, ray, normal, spreadAngle, hitDistance)), 14e-3, 1e-14);
    // Grazing: the stretch stops at 1 / SPECAA_MIN_COS_INCIDENCE = 64.
    const V3 grazing(1.0, 0.0, 0.0);
    EXPECT_NEAR(glm::length(rayConeSurfaceDelta(V3(0.0, 0.0, 1.0), grazing, normal, spreadAngle, hitDistance)),
                glm::length(V3(0.0, 0.0, 1.0) - grazing * 64.0) * 7e-3, 1e-12);
}

TEST(RayDifferentials, NormalDeltaMatchesASphere)
{
    // On a sphere of radius 2, a small step along the surface turns the normal by step / radius.
    const double radius = 2.0;
    const V3 normal = glm::normalize(V3(0.3, 0.4, 0.866));
    const V3 step = 1e-4 * glm::normalize(glm::cross(normal, V3(0.0, 0.0, 1.0)));
    const V3 exact = glm::normalize(radius * normal + step) - normal;
    const V3 delta = rayNormalDelta(step, normal, 1.0 / radius);
    // The linearisation drops the second-order term, |exact|^2 / 2 (the normal's turn along the
    // step is cos-like): the error must be that and no more.
    EXPECT_LT(glm::length(delta - exact), glm::dot(exact, exact));
    EXPECT_NEAR(glm::length(delta), 1e-4 / radius, 1e-15);
}

} // namespace
