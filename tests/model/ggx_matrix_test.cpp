// The matrix GGX, the eigen split and the stable filters of the model: normalisation and the weak
// white furnace by quadrature, invariance under rotation, agreement with the classic anisotropic
// and isotropic formulas, reconstruction by the eigen split, and the stable filter's promises.
// Every tolerance is derived next to its check; the quadratures are deterministic.
#include "specaa/model.hpp"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace {

using namespace specaa::model;
using V2 = Vec2<double>;
using V3 = Vec3<double>;
using V4 = Vec4<double>;
using M2 = Mat2<double>;

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A = R(theta) diag(lambda1, lambda2) R(theta)^T.
M2 rotatedMatrix(double lambda1, double lambda2, double theta)
{
    const double c = std::cos(theta), s = std::sin(theta);
    const double xx = c * c * lambda1 + s * s * lambda2, yy = s * s * lambda1 + c * c * lambda2, xy = c * s * (lambda1 - lambda2);
    return M2(V2(xx, xy), V2(xy, yy));
}

struct RandomMatrix {
    double lambda1, lambda2, theta;
    M2 matrix;
};

// Eigenvalues log-uniform in [1e-4, 1] (ratios up to 1e4), any rotation.
RandomMatrix randomMatrix(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double lambda1 = std::pow(10.0, -4.0 * unit(rng));
    const double lambda2 = std::pow(10.0, -4.0 * unit(rng));
    const double theta = kPi * unit(rng);
    return {lambda1, lambda2, theta, rotatedMatrix(lambda1, lambda2, theta)};
}

V3 randomDirectionAbove(std::mt19937_64& rng, double minZ)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double z = minZ + (1.0 - minZ) * unit(rng), phi = 2.0 * kPi * unit(rng);
    const double r = std::sqrt(1.0 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// Gauss-Legendre nodes and weights on [a, b] (Newton on the Legendre recurrence, to rounding).
std::vector<std::pair<double, double>> gaussLegendre(int n, double a, double b)
{
    std::vector<std::pair<double, double>> rule;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
        double derivative = 0.0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            derivative = n * (x * p1 - p0) / (x * x - 1.0);
            const double step = p1 / derivative;
            x -= step;
            if (std::fabs(step) < 1e-16) break;
        }
        const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
        rule.emplace_back(0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * weight);
    }
    return rule;
}

// The integral over the upper hemisphere of f(m) dw_m, taken in the slope space of the lobe:
// a micro-normal m has slope s = -m.xy / m.z, dw_m = m.z^3 ds, and s = L u with L L^T = A maps
// the lobe to a round one (ds = sqrt(det A) du); then u = tan(beta) (cos psi, sin psi), with
// Gauss-Legendre in beta over [0, pi/2) and the trapezoid rule in the periodic psi. The change
// of variables is exact for any f; it only puts the quadrature points where A's lobe is.
template <class F> double integrateOverLobe(const RandomMatrix& lobe, int betaNodes, int psiNodes, F f)
{
    const double c = std::cos(lobe.theta), s = std::sin(lobe.theta);
    const double r1 = std::sqrt(lobe.lambda1), r2 = std::sqrt(lobe.lambda2);
    const double sqrtDeterminant = r1 * r2;
    double sum = 0.0;
    for (const auto& [beta, weight] : gaussLegendre(betaNodes, 0.0, 0.5 * kPi)) {
        const double radius = std::tan(beta);
        const double radial = radius / (std::cos(beta) * std::cos(beta)); // u du/dbeta
        for (int j = 0; j < psiNodes; ++j) {
            const double psi = 2.0 * kPi * (j + 0.5) / psiNodes;
            const double ux = radius * std::cos(psi), uy = radius * std::sin(psi);
            // L = R(theta) diag(sqrt(lambda)).
            const double sx = c * r1 * ux - s * r2 * uy, sy = s * r1 * ux + c * r2 * uy;
            const double mz = 1.0 / std::sqrt(1.0 + sx * sx + sy * sy);
            const V3 m(-sx * mz, -sy * mz, mz);
            sum += weight * (2.0 * kPi / psiNodes) * radial * sqrtDeterminant * mz * mz * mz * f(m);
        }
    }
    return sum;
}

TEST(GgxMatrix, DistributionIsNormalisedForRandomMatrices)
{
    // The projected area of the microsurface is 1: the integral of D(m) m.z dw_m over the upper
    // hemisphere. With the substitution above the integrand of a correct D is sin(beta) cos(beta) /
    // pi exactly, which a 48-node Gauss rule integrates to rounding; a wrong normalisation (a
    // missing 1 / sqrt(det A), A in place of A^-1, a wrong power of m.z) is off by O(1) or by a
    // factor of det A. Allowed: 1e-9, a thousand times the rounding of the sum of 48 x 16 terms.
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const RandomMatrix lobe = randomMatrix(rng);
        const double area = integrateOverLobe(lobe, 48, 16, [&](const V3& m) { return ggxMatrixD(lobe.matrix, m) * m.z; });
        EXPECT_NEAR(area, 1.0, 1e-9) << "lambda " << lobe.lambda1 << ", " << lobe.lambda2 << ", theta " << lobe.theta;
    }
    // The check can fail: D without its 1 / sqrt(det A) integrates to sqrt(det A), and D with A in
    // place of A^-1 (the transposed-inverse slip) to something else again.
    const RandomMatrix lobe{0.01, 0.3, 0.7, rotatedMatrix(0.01, 0.3, 0.7)};
    const double sqrtDeterminant = std::sqrt(0.01 * 0.3);
    const double missingNormalisation =
        integrateOverLobe(lobe, 48, 16, [&](const V3& m) { return ggxMatrixD(lobe.matrix, m) * sqrtDeterminant * m.z; });
    EXPECT_NEAR(missingNormalisation, sqrtDeterminant, 1e-9);
    const M2 inverse = glm::inverse(lobe.matrix);
    const double swapped = integrateOverLobe(lobe, 48, 16, [&](const V3& m) { return ggxMatrixD(inverse, m) * m.z / (0.01 * 0.3); });
    EXPECT_GT(std::fabs(swapped - 1.0), 0.1);
}

TEST(GgxMatrix, DistributionIsNormalisedInPlainSphericalCoordinates)
{
    // The same integral without the lobe's help, for lobes wide enough to resolve: Gauss-Legendre
    // in theta (256 nodes over [0, pi/2]) and the trapezoid rule in phi (256). The narrowest lobe
    // here (alpha2 = 0.05, alpha = 0.22 rad) spans dozens of nodes (spacing 0.006 rad), and D is
    // smooth in both angles, so the rule is exact to about 1e-12; allowed 1e-8. This checks that
    // the slope substitution of the test above is not what makes D look normalised.
    const std::array<M2, 4> matrices{rotatedMatrix(0.05, 0.05, 0.0), rotatedMatrix(0.05, 1.0, 0.4), rotatedMatrix(0.3, 0.1, 2.0),
                                     rotatedMatrix(1.0, 1.0, 0.0)};
    const auto thetaRule = gaussLegendre(256, 0.0, 0.5 * kPi);
    for (const M2& a : matrices) {
        double area = 0.0;
        for (const auto& [theta, weight] : thetaRule) {
            for (int j = 0; j < 256; ++j) {
                const double phi = 2.0 * kPi * (j + 0.5) / 256.0;
                const V3 m(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
                area += weight * (2.0 * kPi / 256.0) * std::sin(theta) * ggxMatrixD(a, m) * m.z;
            }
        }
        EXPECT_NEAR(area, 1.0, 1e-8);
    }
}

TEST(GgxMatrix, WeakWhiteFurnaceHolds)
{
    // G1(w) times the integral of max(0, w.m) D(m) dw_m is w.z (visible normals project to the
    // view's cosine): a check of Lambda against D. The integrand has a kink where w.m = 0, where
    // the rules above drop to second order: with 256 x 256 nodes the error is about
    // (pi/2 / 256)^2 = 4e-5 of the kink's share of the integral, measured below 1e-6 here; allowed
    // 2e-5 of w.z. Directions from 0 to 80 degrees off the normal, lobes as above.
    std::mt19937_64 rng(11);
    int wrongChecked = 0;
    for (int trial = 0; trial < 24; ++trial) {
        const RandomMatrix lobe = randomMatrix(rng);
        const V3 w = randomDirectionAbove(rng, std::cos(80.0 * kPi / 180.0));
        const double visible = integrateOverLobe(lobe, 256, 256, [&](const V3& m) { return std::max(0.0, dot(w, m)) * ggxMatrixD(lobe.matrix, m); });
        EXPECT_NEAR(ggxMatrixG1(lobe.matrix, w) * visible, w.z, 2e-5 * w.z) << "lambda " << lobe.lambda1 << ", " << lobe.lambda2;
        // The check can fail: masking from the transposed-inverse matrix breaks it wherever the
        // lobe is anisotropic across w's azimuth (here by more than 2e-5 for these lobes).
        if (std::fabs(std::log10(lobe.lambda1 / lobe.lambda2)) > 1.0 && w.z < 0.5) {
            const M2 wrong = glm::inverse(lobe.matrix) * (lobe.lambda1 * lobe.lambda2);
            EXPECT_GT(std::fabs(ggxMatrixG1(wrong, w) * visible - w.z), 2e-5 * w.z);
            ++wrongChecked;
        }
        // Lambda, G1 and G2 agree: G1 = 1 / (1 + Lambda), G2(w, w) = 1 / (1 + 2 Lambda).
        const double lambda = ggxMatrixLambda(lobe.matrix, w);
        EXPECT_NEAR(ggxMatrixG1(lobe.matrix, w), 1.0 / (1.0 + lambda), 1e-14);
        EXPECT_NEAR(ggxMatrixG2(lobe.matrix, w, w), 1.0 / (1.0 + 2.0 * lambda), 1e-14);
    }
    EXPECT_GE(wrongChecked, 3);
}

// Rotating about the normal by phi: A -> R A R^T and every vector v -> R v leave every term alone.
TEST(GgxMatrix, RotatingTheMatrixAndTheVectorsTogetherChangesNothing)
{
    // The rotated matrix and vectors are rounded (relative 1e-16); A^-1 amplifies that by at most
    // its condition number (1e4 here), and D squares the lobe: relative 1e-10 is ample.
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
    for (int trial = 0; trial < 2000; ++trial) {
        const RandomMatrix lobe = randomMatrix(rng);
        const double phi = angle(rng);
        const M2 rotated = rotatedMatrix(lobe.lambda1, lobe.lambda2, lobe.theta + phi);
        auto turn = [&](const V3& v) { return V3(std::cos(phi) * v.x - std::sin(phi) * v.y, std::sin(phi) * v.x + std::cos(phi) * v.y, v.z); };
        const V3 v = randomDirectionAbove(rng, 0.05), l = randomDirectionAbove(rng, 0.05), m = randomDirectionAbove(rng, 0.0);
        auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-10 * std::fabs(b); };
        EXPECT_PRED2(near, ggxMatrixD(rotated, turn(m)), ggxMatrixD(lobe.matrix, m));
        EXPECT_PRED2(near, ggxMatrixLambda(rotated, turn(v)), ggxMatrixLambda(lobe.matrix, v));
        EXPECT_PRED2(near, ggxMatrixG1(rotated, turn(v)), ggxMatrixG1(lobe.matrix, v));
        EXPECT_PRED2(near, ggxMatrixG2(rotated, turn(v), turn(l)), ggxMatrixG2(lobe.matrix, v, l));
        EXPECT_PRED2(near, ggxMatrixSpecular(rotated, turn(v), turn(l)), ggxMatrixSpecular(lobe.matrix, v, l));
    }
}

// The classic formulas, written the textbook way (Heitz 2014, "Understanding the masking-shadowing
// function", eqs. 85 and 86; Walter et al. 2007 for the isotropic D).
double classicAnisotropicD(double alphaX, double alphaY, const V3& m)
{
    const double cos2 = m.z * m.z;
    const double tanTerm = (m.x * m.x / (alphaX * alphaX) + m.y * m.y / (alphaY * alphaY)) / cos2;
    return 1.0 / (kPi * alphaX * alphaY * cos2 * cos2 * (1.0 + tanTerm) * (1.0 + tanTerm));
}
double classicAnisotropicLambda(double alphaX, double alphaY, const V3& w)
{
    const double a2Tan2 = (alphaX * alphaX * w.x * w.x + alphaY * alphaY * w.y * w.y) / (w.z * w.z);
    return 0.5 * (-1.0 + std::sqrt(1.0 + a2Tan2));
}
double classicIsotropicD(double alpha2, double cosine)
{
    const double t = cosine * cosine * (alpha2 - 1.0) + 1.0;
    return alpha2 / (kPi * t * t);
}

TEST(GgxMatrix, DiagonalMatrixIsClassicAnisotropicGgxAndAScaledIdentityIsotropic)
{
    // Two different orders of the same formula: relative 1e-12 covers their rounding (a few dozen
    // operations on values far from cancelling).
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b); };
    // The textbook Lambda, (sqrt(1 + x) - 1) / 2, cancels for small x: its own error is up to a few
    // eps of sqrt(1 + x), absolute (the header's s / (2 z (z + r)) does not cancel).
    auto nearLambda = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b) + 8.0 * kEps * (1.0 + b); };
    for (int trial = 0; trial < 5000; ++trial) {
        const double alpha2X = std::pow(10.0, -4.0 * unit(rng)), alpha2Y = std::pow(10.0, -4.0 * unit(rng));
        const double alphaX = std::sqrt(alpha2X), alphaY = std::sqrt(alpha2Y);
        const M2 diagonal(V2(alpha2X, 0.0), V2(0.0, alpha2Y));
        const V3 m = randomDirectionAbove(rng, 0.0), v = randomDirectionAbove(rng, 0.01), l = randomDirectionAbove(rng, 0.01);
        EXPECT_PRED2(near, ggxMatrixD(diagonal, m), classicAnisotropicD(alphaX, alphaY, m));
        const double lambdaV = classicAnisotropicLambda(alphaX, alphaY, v), lambdaL = classicAnisotropicLambda(alphaX, alphaY, l);
        EXPECT_PRED2(nearLambda, ggxMatrixLambda(diagonal, v), lambdaV);
        EXPECT_PRED2(near, ggxMatrixG1(diagonal, v), 1.0 / (1.0 + lambdaV));
        const double g2 = 1.0 / (1.0 + lambdaV + lambdaL);
        EXPECT_PRED2(near, ggxMatrixG2(diagonal, v, l), g2);
        const V3 h = glm::normalize(v + l);
        EXPECT_PRED2(near, ggxMatrixSpecular(diagonal, v, l), classicAnisotropicD(alphaX, alphaY, h) * g2 / (4.0 * v.z * l.z));
        // alpha2 I: the isotropic D, and Lambda = (sqrt(1 + alpha2 tan^2) - 1) / 2.
        const M2 isotropic(V2(alpha2X, 0.0), V2(0.0, alpha2X));
        EXPECT_PRED2(near, ggxMatrixD(isotropic, m), classicIsotropicD(alpha2X, m.z));
        const double tan2 = (1.0 - v.z * v.z) / (v.z * v.z);
        EXPECT_PRED2(nearLambda, ggxMatrixLambda(isotropic, v), 0.5 * (std::sqrt(1.0 + alpha2X * tan2) - 1.0));
    }
}

TEST(GgxMatrix, HorizonAndBelow)
{
    const M2 a = rotatedMatrix(0.04, 0.25, 0.5);
    const V3 below(0.6, 0.0, -0.8), grazing(0.8, 0.6, 0.0), up(0.0, 0.0, 1.0);
    EXPECT_EQ(ggxMatrixD(a, below), 0.0);
    EXPECT_GT(ggxMatrixD(a, grazing), 0.0); // z = 0 is on the horizon: small, not 0
    EXPECT_EQ(ggxMatrixG1(a, below), 0.0);
    EXPECT_EQ(ggxMatrixG1(a, grazing), 0.0);
    EXPECT_EQ(ggxMatrixG1(a, up), 1.0);
    EXPECT_EQ(ggxMatrixLambda(a, up), 0.0);
    EXPECT_EQ(ggxMatrixLambda(a, grazing), std::numeric_limits<double>::infinity());
    EXPECT_EQ(ggxMatrixG2(a, below, up), 0.0);
    EXPECT_EQ(ggxMatrixG2(a, grazing, grazing), 0.0);
    EXPECT_EQ(ggxMatrixSpecular(a, below, up), 0.0);
    EXPECT_EQ(ggxMatrixSpecular(a, up, grazing), 0.0);
    // D peaks at the normal at 1 / (pi sqrt(det A)).
    EXPECT_NEAR(ggxMatrixD(a, up), 1.0 / (kPi * std::sqrt(0.04 * 0.25)), 1e-13);
    // Both directions within 2^-14 of the horizon: G2 below 2^-13, as documented.
    const V3 nearHorizon(std::sqrt(1.0 - 1e-10), 0.0, 1e-5);
    EXPECT_LE(ggxMatrixG2(a, nearHorizon, nearHorizon), 0x1p-13);
    EXPECT_GE(ggxMatrixG2(a, nearHorizon, nearHorizon), 0.0);
}

TEST(GgxMatrix, SmoothLimitIsADeltaAndAnUnmaskedSurface)
{
    // As alpha2 -> 0, D vanishes away from the normal and its peak grows like 1 / (pi alpha2);
    // G1 tends to 1 above the horizon.
    const V3 off(0.1, 0.0, std::sqrt(0.99)), up(0.0, 0.0, 1.0), w(0.6, 0.0, 0.8);
    for (double alpha2 : {1e-2, 1e-4, 1e-6}) {
        const M2 a(V2(alpha2, 0.0), V2(0.0, alpha2));
        EXPECT_NEAR(ggxMatrixD(a, up), 1.0 / (kPi * alpha2), 1e-12 / alpha2);
        EXPECT_LT(ggxMatrixD(a, off), 2.0 * alpha2 / (kPi * 1e-4)); // ~ alpha2 / (pi sin^4): 0 in the limit
        EXPECT_GT(ggxMatrixG1(a, w), 1.0 - alpha2);
    }
}

TEST(EigenSplit, ReconstructsTheMatrixAndFindsItsEigenvalues)
{
    // A = R diag(x', y') R^T with R the rotation (cos, sin). Closed-form eigenvalues tr/2 +- r for
    // comparison (computed another way). Rounding: the split takes about 30 operations on values
    // of size tr, so 64 eps tr per entry; near-isotropic matrices (anisotropy below 2^-14 of the
    // trace) are reproduced to 2^-14 of the trace, as documented.
    std::mt19937_64 rng(19);
    for (int trial = 0; trial < 20000; ++trial) {
        const RandomMatrix lobe = randomMatrix(rng);
        const M2& a = lobe.matrix;
        const V4 split = eigenSplitAlpha2(a);
        const double c = split.z, s = split.w;
        EXPECT_NEAR(c * c + s * s, 1.0, 4.0 * kEps);
        EXPECT_GE(c, std::sqrt(0.5) - 4.0 * kEps); // the smaller turn: |theta| <= pi/4
        const double trace = a[0][0] + a[1][1];
        const double anisotropy = std::max(std::fabs(a[0][0] - a[1][1]), 2.0 * std::fabs(a[0][1])) / trace;
        const double tolerance = (anisotropy >= 0x1p-14 ? 64.0 * kEps : 0x1p-14) * trace;
        const double xx = c * c * split.x + s * s * split.y, yy = s * s * split.x + c * c * split.y, xy = c * s * (split.x - split.y);
        EXPECT_NEAR(xx, a[0][0], tolerance);
        EXPECT_NEAR(yy, a[1][1], tolerance);
        EXPECT_NEAR(xy, a[0][1], tolerance);
        const double radius = std::hypot(0.5 * (a[0][0] - a[1][1]), a[0][1]);
        EXPECT_NEAR(std::max(split.x, split.y), 0.5 * trace + radius, tolerance);
        EXPECT_NEAR(std::min(split.x, split.y), 0.5 * trace - radius, tolerance);
        // The order: the larger first exactly when a >= d (up to the tolerance where they are close).
        if (a[0][0] >= a[1][1])
            EXPECT_GE(split.x, split.y - tolerance);
        else
            EXPECT_LE(split.x, split.y + tolerance);
    }
}

TEST(EigenSplit, DiagonalIsotropicAndDegenerateMatrices)
{
    // A diagonal matrix keeps its frame and its entries exactly.
    const V4 diagonal = eigenSplitAlpha2(M2(V2(0.01, 0.0), V2(0.0, 0.3)));
    EXPECT_EQ(diagonal, V4(0.01, 0.3, 1.0, 0.0));
    const V4 diagonalSwapped = eigenSplitAlpha2(M2(V2(0.3, 0.0), V2(0.0, 0.01)));
    EXPECT_EQ(diagonalSwapped, V4(0.3, 0.01, 1.0, 0.0));
    // Equal eigenvalues: any rotation is right; this one is the identity.
    EXPECT_EQ(eigenSplitAlpha2(M2(V2(0.2, 0.0), V2(0.0, 0.2))), V4(0.2, 0.2, 1.0, 0.0));
    EXPECT_EQ(eigenSplitAlpha2(M2(V2(0.0, 0.0), V2(0.0, 0.0))), V4(0.0, 0.0, 1.0, 0.0));
    // a = d: a quarter turn (either sign is an eigenbasis); theta takes the sign of b, so the
    // larger eigenvalue a + |b| comes first for either sign of b (a sign-blind rule would put the
    // smaller first for one of them).
    for (const double b : {0.1, -0.1}) {
        const V4 diagonalEqual = eigenSplitAlpha2(M2(V2(0.2, b), V2(b, 0.2)));
        EXPECT_NEAR(diagonalEqual.w, std::copysign(std::sqrt(0.5), b), 1e-15);
        EXPECT_NEAR(diagonalEqual.x, 0.3, 1e-15);
        EXPECT_NEAR(diagonalEqual.y, 0.1, 1e-15);
    }
    // Rank one: eigenvalues 0.5 and 0 (clamped, never negative).
    const V4 rankOne = eigenSplitAlpha2(M2(V2(0.25, 0.25), V2(0.25, 0.25)));
    EXPECT_NEAR(std::max(rankOne.x, rankOne.y), 0.5, 1e-15);
    EXPECT_GE(std::min(rankOne.x, rankOne.y), 0.0);
    EXPECT_LE(std::min(rankOne.x, rankOne.y), 1e-15);
}

TEST(EigenSplit, FloatEvaluationStaysFiniteForHugeTinyAndDenormalEntries)
{
    // In float, as the shader runs: no NaN or Inf for entries from denormal to 1e37, and the
    // rotation stays a unit vector.
    using F2 = Vec2<float>;
    using F4 = Vec4<float>;
    for (float scale : {1e-40F, 1e-30F, 1e-10F, 1.0F, 1e10F, 1e30F, 1e37F}) {
        for (const auto& [xx, xy, yy] : std::array<std::array<float, 3>, 5>{
                 {{1.0F, 0.0F, 1.0F}, {1.0F, 0.5F, 2.0F}, {1.0F, 1.0F, 1.0F}, {1.0F, 1e-7F, 1.0F}, {2.0F, -0.3F, 0.1F}}}) {
            const F4 split = eigenSplitAlpha2(Mat2<float>(F2(xx * scale, xy * scale), F2(xy * scale, yy * scale)));
            for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::isfinite(split[i])) << scale << " " << xx << " " << xy << " " << yy;
            EXPECT_NEAR(split.z * split.z + split.w * split.w, 1.0F, 1e-6F);
            EXPECT_GE(split.x, 0.0F);
            EXPECT_GE(split.y, 0.0F);
        }
    }
}

TEST(EigenSplit, ShadingInTheRotatedFrameEqualsTheMatrixGgx)
{
    // An engine with axis-aligned anisotropic GGX only: turn the tangent frame by the split's
    // rotation, express v and l in it, and shade with diag(alpha2X', alpha2Y'). The result is the
    // matrix GGX's, to the split's rounding amplified by the lobe's condition number (1e4 here):
    // relative 1e-9.
    std::mt19937_64 rng(23);
    const V3 tangent(1.0, 0.0, 0.0), bitangent(0.0, 1.0, 0.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const RandomMatrix lobe = randomMatrix(rng);
        const V4 split = eigenSplitAlpha2(lobe.matrix);
        const V2 cosSin(split.z, split.w);
        const V3 t = rotatedTangent(tangent, bitangent, cosSin), b = rotatedBitangent(tangent, bitangent, cosSin);
        EXPECT_NEAR(glm::dot(t, b), 0.0, 1e-15);
        EXPECT_NEAR(glm::cross(t, b).z, 1.0, 1e-15); // handedness kept
        const V3 v = randomDirectionAbove(rng, 0.05), l = randomDirectionAbove(rng, 0.05);
        auto inFrame = [&](const V3& w) { return V3(glm::dot(t, w), glm::dot(b, w), w.z); };
        const M2 axisAligned(V2(split.x, 0.0), V2(0.0, split.y));
        const double reference = ggxMatrixSpecular(lobe.matrix, v, l);
        EXPECT_NEAR(ggxMatrixSpecular(axisAligned, inFrame(v), inFrame(l)), reference, 1e-9 * reference);
    }
}

// ---- stable filters ---------------------------------------------------------------------------

struct Footprint {
    V2 alpha2XY, deltaU, deltaV;
};

Footprint randomFootprint(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto derivative = [&] { return (unit(rng) < 0.5 ? -1.0 : 1.0) * std::exp2(-12.0 + 14.0 * unit(rng)); };
    return {{unit(rng), unit(rng)}, {derivative(), derivative()}, {derivative(), derivative()}};
}

// The direct formula: P = diag(alpha2 / (1 - alpha2)) + K, A = P (I + P)^-1, with GLM's inverse.
M2 directStableFilter(const Footprint& f, double sigma2)
{
    const M2 kernel = 2.0 * sigma2 * (glm::outerProduct(f.deltaU, f.deltaU) + glm::outerProduct(f.deltaV, f.deltaV));
    const M2 projected = M2(V2(f.alpha2XY.x / (1.0 - f.alpha2XY.x), 0.0), V2(0.0, f.alpha2XY.y / (1.0 - f.alpha2XY.y))) + kernel;
    return projected * glm::inverse(M2(1.0) + projected);
}

constexpr double kSigma2 = 0.5 * std::numbers::inv_pi;
constexpr double kKappa = 0.18;

TEST(StableFilter, EqualsTheDirectProjectedSpaceRoundTrip)
{
    // For alpha2 <= 0.99 the direct formula is well conditioned (1 / (1 - alpha2) <= 100); the two
    // orders differ by rounding amplified by that and by I + P's condition: relative 1e-12 of 1.
    std::mt19937_64 rng(29);
    for (int trial = 0; trial < 20000; ++trial) {
        Footprint f = randomFootprint(rng);
        f.alpha2XY *= 0.99;
        const M2 stable = filterAnisotropicStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const M2 direct = directStableFilter(f, kSigma2);
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) EXPECT_NEAR(stable[col][row], direct[col][row], 1e-12);
        }
        EXPECT_EQ(stable[0][1], stable[1][0]);
    }
}

TEST(StableFilter, ZeroKernelReturnsTheInputAndAlpha2OneStaysOne)
{
    std::mt19937_64 rng(31);
    const V2 zero(0.0);
    for (int trial = 0; trial < 20000; ++trial) {
        const Footprint f = randomFootprint(rng);
        // Exactly: with K = 0 every kernel term is 0 and the denominator is 1.
        EXPECT_EQ(filterAnisotropicStable(f.alpha2XY, zero, zero, kSigma2), M2(V2(f.alpha2XY.x, 0.0), V2(0.0, f.alpha2XY.y)));
        EXPECT_EQ(filterAxisAlignedStable(f.alpha2XY, zero, zero, kSigma2, kKappa), f.alpha2XY);
        EXPECT_EQ(filterAxisAlignedStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, 0.0), f.alpha2XY);
        // alpha2 = 1 on an axis: exactly 1 there and 0 off the diagonal, whatever the footprint
        // (numerator and denominator are the same sums).
        const M2 roughX = filterAnisotropicStable(V2(1.0, f.alpha2XY.y), f.deltaU, f.deltaV, kSigma2);
        EXPECT_EQ(roughX[0][0], 1.0);
        EXPECT_EQ(roughX[0][1], 0.0);
        const M2 roughY = filterAnisotropicStable(V2(f.alpha2XY.x, 1.0), f.deltaU, f.deltaV, kSigma2);
        EXPECT_EQ(roughY[1][1], 1.0);
        EXPECT_EQ(filterAnisotropicStable(V2(1.0, 1.0), f.deltaU, f.deltaV, kSigma2), M2(1.0));
        EXPECT_EQ(filterAxisAlignedStable(V2(1.0, 1.0), f.deltaU, f.deltaV, kSigma2, kKappa), V2(1.0));
    }
}

// Eigenvalues of a symmetric 2x2 matrix, smaller first.
V2 eigenvalues(const M2& a)
{
    const double halfTrace = 0.5 * (a[0][0] + a[1][1]), radius = std::hypot(0.5 * (a[0][0] - a[1][1]), a[0][1]);
    return {halfTrace - radius, halfTrace + radius};
}

TEST(StableFilter, GrowsWithTheKernelAndStaysBelowOne)
{
    // Larger footprints (the derivatives scaled by t > 1) give A'(t) - A'(1) positive semidefinite:
    // A' = I - (I + P)^-1 and P grows. The eigenvalues lie in [min alpha2, 1): below 1 without a
    // saturate. Tolerances: 16 eps on entries of size <= 1 (a dozen roundings each).
    std::mt19937_64 rng(37);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 20000; ++trial) {
        Footprint f = randomFootprint(rng);
        f.alpha2XY *= 0.999;
        const double t = 1.0 + 4.0 * unit(rng);
        const M2 small = filterAnisotropicStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const M2 large = filterAnisotropicStable(f.alpha2XY, t * f.deltaU, t * f.deltaV, kSigma2);
        const V2 growth = eigenvalues(large - small);
        EXPECT_GE(growth.x, -16.0 * kEps);
        const V2 lambda = eigenvalues(large);
        EXPECT_LT(lambda.y, 1.0);
        EXPECT_GE(lambda.x, std::min(f.alpha2XY.x, f.alpha2XY.y) - 16.0 * kEps);
        // A' - diag(alpha2) is positive semidefinite: filtering never sharpens.
        EXPECT_GE(eigenvalues(small - M2(V2(f.alpha2XY.x, 0.0), V2(0.0, f.alpha2XY.y))).x, -16.0 * kEps);
        const V2 axisSmall = filterAxisAlignedStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa);
        const V2 axisLarge = filterAxisAlignedStable(f.alpha2XY, t * f.deltaU, t * f.deltaV, kSigma2, kKappa);
        EXPECT_GE(axisLarge.x, axisSmall.x);
        EXPECT_GE(axisLarge.y, axisSmall.y);
        EXPECT_GE(axisSmall.x, f.alpha2XY.x);
        EXPECT_LT(axisLarge.x, 1.0);
        EXPECT_LE(axisLarge.x - f.alpha2XY.x, kKappa); // the clamp bounds the contribution
    }
}

TEST(StableFilter, MeetsThePracticalFilterForSmallKernels)
{
    // A'_stable = diag(alpha2) + B K (I + B K)^-1 B with B = I - diag(alpha2), so against the
    // practical diag(alpha2) + K every entry differs by at most ||K|| (2 max(alpha2) + ||K||)
    // (spectral norm, bounded by the trace): zero to first order when alpha2 and K are small.
    std::mt19937_64 rng(41);
    for (int trial = 0; trial < 20000; ++trial) {
        Footprint f = randomFootprint(rng);
        f.deltaU *= 0.05;
        f.deltaV *= 0.05;
        f.alpha2XY *= 0.01;
        const M2 stable = filterAnisotropicStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const M2 practical = filterAnisotropic(f.alpha2XY, f.deltaU, f.deltaV, kSigma2);
        const double kernelTrace = (practical[0][0] - f.alpha2XY.x) + (practical[1][1] - f.alpha2XY.y);
        const double bound = kernelTrace * (2.0 * std::max(f.alpha2XY.x, f.alpha2XY.y) + kernelTrace) + 16.0 * kEps;
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) EXPECT_LE(std::fabs(stable[col][row] - practical[col][row]), bound);
        }
        // Per axis likewise: |alpha2' - (alpha2 + k)| = k (alpha2 (2 - alpha2) + k (1 - alpha2)) / (1 + k (1 - alpha2)).
        const V2 axisStable = filterAxisAlignedStable(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa);
        const V2 axisPractical = filterAxisAligned(f.alpha2XY, f.deltaU, f.deltaV, kSigma2, kKappa);
        for (int i = 0; i < 2; ++i) {
            const double k = axisPractical[i] - f.alpha2XY[i];
            EXPECT_LE(std::fabs(axisStable[i] - axisPractical[i]), k * (2.0 * f.alpha2XY[i] + k) + 16.0 * kEps);
        }
    }
}

TEST(StableFilter, FloatEvaluationIsFiniteAcrossTheContract)
{
    // In float, alpha2 in [0, 1] (1 included) and derivatives up to the contract's
    // (largest / 64)^(1/4) = 1.5e9: finite, symmetric, eigenvalues within [0, 1].
    using F2 = Vec2<float>;
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<float> unit(0.0F, 1.0F);
    const float limit = std::sqrt(std::sqrt(std::numeric_limits<float>::max() / 64.0F));
    for (int trial = 0; trial < 100000; ++trial) {
        auto derivative = [&] { return (unit(rng) < 0.5F ? -1.0F : 1.0F) * limit * std::exp2(-40.0F * unit(rng)); };
        const F2 alpha2(trial % 7 == 0 ? 1.0F : unit(rng), trial % 11 == 0 ? 1.0F : unit(rng));
        const Mat2<float> a = filterAnisotropicStable(alpha2, F2(derivative(), derivative()), F2(derivative(), derivative()), 0.5F);
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) ASSERT_TRUE(std::isfinite(a[col][row]));
        }
        EXPECT_EQ(a[0][1], a[1][0]);
        EXPECT_LE(a[0][0], 1.0F);
        EXPECT_LE(a[1][1], 1.0F);
        EXPECT_GE(a[0][0], 0.0F);
    }
}

} // namespace
