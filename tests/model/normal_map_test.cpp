// The normal-map terms of the model (the shader body's op-for-op twins): the vMF length mapping
// against slope distributions of known variance, its edges, the LEAN covariance, and the combined
// filters' flat-map identity.
#include "specaa/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using namespace specaa::model;
using V2 = Vec2<double>;
using V3 = Vec3<double>;
using M2 = Mat2<double>;

// The length of the average unit normal n = normalize(-b, 1) for slopes b ~ N(0, s^2 I), by
// quadrature over |b| (the direction averages out): E[1 / sqrt(1 + |b|^2)].
double averageNormalLengthOfGaussianSlopes(double s)
{
    constexpr int kSteps = 20000;
    double weighted = 0.0, total = 0.0;
    for (int i = 0; i < kSteps; ++i) {
        const double rho = (i + 0.5) / kSteps * 12.0 * s; // to 12 sigma
        const double density = rho * std::exp(-rho * rho / (2.0 * s * s));
        weighted += density / std::sqrt(1.0 + rho * rho);
        total += density;
    }
    return weighted / total;
}

TEST(NormalMap, LengthTermRecoversTheSlopeVarianceOfAGaussianMap)
{
    // alpha2 of a Beckmann-like lobe is twice its per-axis slope variance, so a map of slopes
    // N(0, s^2) must add 2 s^2. Expanding r = 1 - s^2 + 3 s^4 and the term 2 (1 - r^2) / (r (3 - r^2))
    // = 2 e - e^2 + O(e^3) in e = 1 - r gives 2 s^2 (1 - 3.5 s^2) + O(s^6), the O(s^6) term
    // positive: the term lies in [2 s^2 (1 - 3.5 s^2), 2 s^2]. Unity HDRP's 0.25 / kappaVmf, doubled
    // by its 2v, is a quarter of this and would fail.
    for (double s : {0.01, 0.03, 0.05, 0.1}) {
        const double term = normalMapVarianceAlpha2(averageNormalLengthOfGaussianSlopes(s));
        EXPECT_LE(term, 2.0 * s * s) << s;
        EXPECT_GE(term, 2.0 * s * s * (1.0 - 3.5 * s * s)) << s;
    }
}

TEST(NormalMap, LengthTermIsTheVonMisesFisherVariance)
{
    // For a vMF lobe the average normal's length is r = coth(kappa) - 1/kappa, about 1 - 1/kappa; the
    // Banerjee et al. fit then gives (3r - r^3) / (1 - r^2) = kappa (1 + 1/(2 kappa)) + O(1/kappa),
    // so term * kappa / 2 = 1 - 1/(2 kappa) + O(kappa^-2), the second-order term positive: it lies
    // in [1 - 1/(2 kappa), 1].
    for (double kappaVmf : {10.0, 30.0, 100.0, 1000.0}) {
        const double r = 1.0 / std::tanh(kappaVmf) - 1.0 / kappaVmf;
        const double ratio = normalMapVarianceAlpha2(r) * kappaVmf / 2.0;
        EXPECT_LE(ratio, 1.0) << kappaVmf;
        EXPECT_GE(ratio, 1.0 - 0.5 / kappaVmf) << kappaVmf;
    }
}

TEST(NormalMap, FlatAndQuantisedMapsAddExactlyZeroAndShortNormalsSaturate)
{
    for (float r : {1.0F, 1.0F + 1.0F / 255.0F, 1.0F + 2.0F / 127.0F, std::numeric_limits<float>::infinity()}) {
        EXPECT_EQ(normalMapVarianceAlpha2(r), 0.0F) << r;
    }
    // At and below r = 1/2 the term is 2 * 0.75 / (0.5 * 2.75) = 12/11 > 1: any alpha2 saturates.
    for (float r : {0.5F, 0.25F, 0.0F, -0.0F, -1.0F, -std::numeric_limits<float>::infinity()}) {
        EXPECT_FLOAT_EQ(normalMapVarianceAlpha2(r), 12.0F / 11.0F) << r;
    }
    // Monotone: a shorter average normal is a wider spread.
    for (double r = 0.5; r < 1.0; r += 1.0 / 64.0) EXPECT_GT(normalMapVarianceAlpha2(r), normalMapVarianceAlpha2(r + 1.0 / 64.0)) << r;
    // Near r = 1 it is Toksvig's 2 (1 - r) / r to first order, and keeps its digits (1 - r is exact).
    const float justBelowOne = 1.0F - 0x1p-24F;
    EXPECT_NEAR(normalMapVarianceAlpha2(justBelowOne) / (2.0F * 0x1p-24F), 1.0F, 1e-6F);
}

TEST(NormalMap, CovarianceIsTwiceTheSlopeCovarianceAndPositiveSemidefinite)
{
    const V2 mean(0.1, -0.2);
    const M2 covariance(V2(0.01, 0.003), V2(0.003, 0.004));
    const V3 moments(covariance[0][0] + mean.x * mean.x, covariance[0][1] + mean.x * mean.y, covariance[1][1] + mean.y * mean.y);
    const M2 alpha2 = normalMapCovarianceAlpha2(mean, moments);
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) EXPECT_NEAR(alpha2[i][j], 2.0 * covariance[i][j], 1e-15) << i << j;
    }
    // A flat map (every texel the same slope) adds the zero matrix.
    const M2 flat = normalMapCovarianceAlpha2(mean, V3(mean.x * mean.x, mean.x * mean.y, mean.y * mean.y));
    EXPECT_EQ(flat[0][0], 0.0);
    EXPECT_EQ(flat[0][1], 0.0);
    EXPECT_EQ(flat[1][1], 0.0);
    // Rounded moments: a negative variance and a covariance beyond sqrt(varX varY) are clamped, so
    // the determinant is never negative beyond rounding: the clamped covariance squared exceeds the
    // variances' product by at most the sqrt's and the products' roundings, under 4 eps of it.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> any(-0.05, 0.05);
    for (int i = 0; i < 10000; ++i) {
        const M2 m = normalMapCovarianceAlpha2(V2(any(rng), any(rng)), V3(any(rng), any(rng), any(rng)));
        EXPECT_GE(m[0][0], 0.0);
        EXPECT_GE(m[1][1], 0.0);
        const double product = m[0][0] * m[1][1];
        EXPECT_GE(product - m[0][1] * m[1][0], -4.0 * std::numeric_limits<double>::epsilon() * product);
    }
}

TEST(NormalMap, FlatMapGivesTheGeometricFiltersExactly)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0F, 1.0F), delta(-0.5F, 0.5F);
    const Mat2<float> zero(0.0F);
    for (int i = 0; i < 10000; ++i) {
        const float alpha2 = unit(rng), sigma2 = 0.25F, kappa = 0.18F;
        const Vec3<float> dndx(delta(rng), delta(rng), delta(rng)), dndy(delta(rng), delta(rng), delta(rng));
        EXPECT_EQ(filterIsotropicNormalMapped(alpha2, dndx, dndy, 1.0F, sigma2, kappa), filterIsotropic(alpha2, dndx, dndy, sigma2, kappa));
        const Vec2<float> alpha2XY(unit(rng), unit(rng)), du(delta(rng), delta(rng)), dv(delta(rng), delta(rng));
        EXPECT_EQ(filterAnisotropicNormalMapped(alpha2XY, du, dv, zero, sigma2), filterAnisotropic(alpha2XY, du, dv, sigma2));
    }
    // kappa clamps the geometric kernel only: a wide map still widens past it.
    EXPECT_FLOAT_EQ(filterIsotropicNormalMapped(0.0F, Vec3<float>(10.0F, 0.0F, 0.0F), Vec3<float>(0.0F), 0.9F, 0.25F, 0.18F),
                    std::min(1.0F, 0.18F + normalMapVarianceAlpha2(0.9F)));
}

} // namespace
