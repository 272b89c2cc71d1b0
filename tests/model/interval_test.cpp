// The interval type: exact where the spec is exact, the spec's bound where it is not, and a float
// evaluation of the model's op sequence always inside the model's interval.
#include "specaa/interval.hpp"
#include "specaa/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using specaa::Interval32;
using specaa::kFloat32;
using namespace specaa::model;

constexpr double kUlpOfOne = 1.0 / (1 << 23);

double widthInUlps(const Interval32& interval, double at) { return (interval.hi - interval.lo) / kFloat32.ulp(at); }

TEST(Interval, ExactOperationsGivePoints)
{
    const Interval32 sum = Interval32(0.5) + Interval32(0.25);
    EXPECT_EQ(sum.lo, 0.75);
    EXPECT_EQ(sum.hi, 0.75);
    const Interval32 product = Interval32(3.0) * Interval32(0.125);
    EXPECT_EQ(product.lo, 0.375);
    EXPECT_EQ(product.hi, 0.375);
    EXPECT_FALSE(product.maybeNaN);
    const Interval32 smaller = min(Interval32(0.5), Interval32(0.25));
    EXPECT_EQ(smaller.lo, 0.25);
    EXPECT_EQ(smaller.hi, 0.25);
}

TEST(Interval, InexactAdditionAdmitsBothNeighbours)
{
    // 1 + 2^-30 lies strictly between 1 and the next float: either rounding direction is allowed.
    const Interval32 sum = Interval32(1.0) + Interval32(std::ldexp(1.0, -30));
    EXPECT_EQ(sum.lo, 1.0);
    EXPECT_EQ(sum.hi, 1.0 + kUlpOfOne);
}

TEST(Interval, DivisionAllowsTwoAndAHalfUlp)
{
    const Interval32 third = Interval32(1.0) / Interval32(3.0);
    EXPECT_TRUE(third.contains(static_cast<float>(1.0 / 3.0)));
    // [x - 2.5 ulp, x + 2.5 ulp] holds exactly 5 floats around a non-representable x.
    EXPECT_LE(widthInUlps(third, 1.0 / 3.0), 5.0);
    EXPECT_GE(widthInUlps(third, 1.0 / 3.0), 4.0);
    // A divisor outside [2^-126, 2^126] has no bound.
    const Interval32 unbounded = Interval32(1.0) / Interval32(std::ldexp(1.0, 127));
    EXPECT_TRUE(std::isinf(unbounded.lo) && std::isinf(unbounded.hi));
}

TEST(Interval, SqrtIsInheritedFromInverseSqrtAndExactAtZero)
{
    const Interval32 root = sqrt(Interval32(2.0));
    EXPECT_TRUE(root.contains(static_cast<float>(std::sqrt(2.0))));
    // inverseSqrt (2 ulp) then a division (2.5 ulp): at most about 2 * (2 + 2.5) + 1 ulp wide.
    EXPECT_LE(widthInUlps(root, std::sqrt(2.0)), 10.0);
    const Interval32 zero = sqrt(Interval32(0.0));
    EXPECT_EQ(zero.lo, 0.0);
    EXPECT_EQ(zero.hi, 0.0);
    EXPECT_TRUE(sqrt(Interval32(-1.0)).maybeNaN);
}

TEST(Interval, ExpAllowsThreePlusTwiceTheOperandUlp)
{
    // exp(0) = 1 within 3 ulp either way (3 + 2 * 0). The double bracket of std::exp (2^-51 either
    // side) is rounded outward to a float, which adds at most one ulp: no wider than 4.
    const Interval32 one = exp(Interval32(0.0));
    EXPECT_TRUE(one.contains(1.0));
    EXPECT_GE(one.hi - 1.0, 3.0 * kUlpOfOne);
    EXPECT_LE(one.hi - 1.0, 4.0 * kUlpOfOne);
    // Below 1 the slack is counted in 1's ulp, the larger either side of the power of two (as for
    // inverseSqrt above), plus at most one ulp of the lower binade from the outward rounding.
    EXPECT_GE(1.0 - one.lo, 3.0 * kUlpOfOne);
    EXPECT_LE(1.0 - one.lo, 3.5 * kUlpOfOne);
    // exp(-10) within 3 + 20 ulp of the value; the CPU's expf inside.
    const Interval32 small = exp(Interval32(-10.0));
    EXPECT_TRUE(small.contains(std::exp(-10.0F)));
    EXPECT_LE(widthInUlps(small, std::exp(-10.0)), 2.0 * 23.0 + 2.0);
    EXPECT_GE(widthInUlps(small, std::exp(-10.0)), 2.0 * 23.0 - 2.0);
    // exp(-Inf) = 0 exactly; far below the range, 0 (or a flushed denormal) is allowed.
    const Interval32 zero = exp(Interval32(-std::numeric_limits<double>::infinity()));
    EXPECT_EQ(zero.lo, 0.0);
    EXPECT_EQ(zero.hi, 0.0);
    EXPECT_TRUE(exp(Interval32(-200.0)).contains(0.0));
    // fp16's bound is 1 + 2 |x| ulp of binary16, and the outward rounding adds at most one.
    const specaa::Interval16 half = exp(specaa::Interval16(0.0));
    EXPECT_GE(half.hi - 1.0, std::ldexp(1.0, -10));
    EXPECT_LE(half.hi - 1.0, std::ldexp(2.0, -10));
    // An operand reaching +Inf: the upper end is Inf, the lower end's slack is its own.
    const Interval32 upward = exp(Interval32::bounds(0.0, std::numeric_limits<double>::infinity()));
    EXPECT_EQ(upward.hi, std::numeric_limits<double>::infinity());
    EXPECT_GE(upward.lo, 1.0 - 3.5 * kUlpOfOne);
}

TEST(Interval, SlackIsTakenWhereTheUlpIsLargestAcrossAPowerOfTwo)
{
    // inverseSqrt(1) may return 1 - 2 ulp(1) = 1 - 2^-22, even inside an interval whose endpoints
    // map to values just below 1, where the ulp is half as large.
    const Interval32 operand = Interval32::bounds(1.0 - std::ldexp(1.0, -24), 1.0 + std::ldexp(1.0, -23));
    EXPECT_TRUE(inverseSqrt(operand).contains(1.0 - std::ldexp(1.0, -22)));
    // 2 / 2 may return 1 - 2.5 ulp(1), rounded inward: 1 - 2^-22.
    const Interval32 quotient = Interval32::bounds(2.0 - std::ldexp(1.0, -22), 2.0 + std::ldexp(1.0, -22)) / Interval32(2.0);
    EXPECT_TRUE(quotient.contains(1.0 - std::ldexp(1.0, -22)));
    EXPECT_TRUE(sqrt(Interval32::bounds(4.0 - std::ldexp(1.0, -21), 4.0 + std::ldexp(1.0, -21))).contains(2.0 + 4.0 * std::ldexp(1.0, -22)));
    // A quotient beyond the largest float may come back as the largest float or as Inf.
    const Interval32 overflow = Interval32(3e38) / Interval32(0.5);
    EXPECT_LE(overflow.lo, overflow.hi);
    EXPECT_TRUE(overflow.contains(std::numeric_limits<double>::infinity()));
    // Just below the largest binary16 value, 2.5 ULP may already overflow: Inf is allowed.
    const specaa::Interval16 nearOverflow = specaa::Interval16(16736.0) / specaa::Interval16(0.2548828125);
    EXPECT_TRUE(nearOverflow.contains(std::numeric_limits<double>::infinity()));
    EXPECT_TRUE(nearOverflow.contains(65504.0));
    // 0 / 3 is 0: the ulp of 0 is the smallest denormal, not 2^-24.
    const Interval32 zero = Interval32(0.0) / Interval32(3.0);
    EXPECT_LE(zero.hi, 1e-44);
    // The square root of a denormal stays finite and small (sqrt is 1 / inverseSqrt over the positive part).
    const Interval32 root = sqrt(sqrt(Interval32(1e-40)));
    EXPECT_FALSE(root.reachedInfinity);
    EXPECT_LE(root.hi, 1e-9);
}

TEST(Interval, DenormalsMayBeFlushed)
{
    const Interval32 denormal(1e-40);
    EXPECT_TRUE(denormal.contains(0.0));
    EXPECT_TRUE(denormal.contains(static_cast<float>(1e-40)));
    const Interval32 underflow = Interval32(1e-20) * Interval32(1e-20);
    EXPECT_TRUE(underflow.contains(0.0));
    EXPECT_FALSE(Interval32(1e-30).contains(0.0)); // a normal value is never flushed
}

TEST(Interval, HalfRoundingAndFlushFollowBinary16)
{
    using specaa::Interval16;
    using specaa::kFloat16;
    // 1 + 2^-12 lies between 1 and 1 + 2^-10, the next binary16 value.
    const Interval16 sum = Interval16(1.0) + Interval16(std::ldexp(1.0, -12));
    EXPECT_EQ(sum.lo, 1.0);
    EXPECT_EQ(sum.hi, 1.0 + std::ldexp(1.0, -10));
    // Below the smallest denormal (2^-24) a positive value rounds to 0 or to 2^-24.
    EXPECT_EQ(kFloat16.roundDown(2.5e-8), 0.0);
    EXPECT_EQ(kFloat16.roundUp(2.5e-8), std::ldexp(1.0, -24));
    EXPECT_EQ(kFloat16.roundDown(-2.5e-8), -std::ldexp(1.0, -24));
    // Denormal (below 2^-14) results may be flushed; 65504 is the largest finite value.
    EXPECT_TRUE((Interval16(1e-3) * Interval16(1e-3)).contains(0.0));
    EXPECT_FALSE((Interval16(1e-2) * Interval16(1e-2)).contains(0.0));
    const Interval16 big = Interval16(300.0) * Interval16(300.0);
    EXPECT_TRUE(big.contains(65504.0));
    EXPECT_TRUE(big.contains(std::numeric_limits<double>::infinity()));
}

TEST(Interval, RoundingKeepsTheSignOfZero)
{
    for (const specaa::FloatFormat* format : {&specaa::kFloat32, &specaa::kFloat16}) {
        EXPECT_TRUE(std::signbit(format->roundNearest(-0.0)));
        EXPECT_FALSE(std::signbit(format->roundNearest(0.0)));
        EXPECT_TRUE(std::signbit(format->roundNearest(-1e-300)));
    }
}

TEST(Interval, Binary16RoundingAgreesWithTheCompilersFloat16)
{
    // The bit-level rounding against GCC's _Float16 conversion (round to nearest even), over
    // magnitudes from below the smallest denormal to beyond the largest finite value.
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> exponent(-30.0, 17.0);
    for (int i = 0; i < 200000; ++i) {
        const double x = (rng() & 1U ? -1.0 : 1.0) * std::exp2(exponent(rng));
        const double reference = static_cast<double>(static_cast<_Float16>(x));
        ASSERT_EQ(specaa::kFloat16.roundNearest(x), reference) << x;
        // Also the sign of a zero: below 2^-25 the value rounds to -0 or +0 as the input's sign says.
        ASSERT_EQ(std::signbit(specaa::kFloat16.roundNearest(x)), std::signbit(reference)) << x;
        const double down = specaa::kFloat16.roundDown(x), up = specaa::kFloat16.roundUp(x);
        ASSERT_LE(down, x);
        ASSERT_GE(up, x);
        ASSERT_TRUE(reference == down || reference == up) << x;
        // Neighbours: equal when x is a binary16 value, else one spacing apart (the spacing at the
        // smaller magnitude of the two).
        if (std::fabs(x) < 65504.0) {
            ASSERT_TRUE(down == up ? down == x : up - down == specaa::kFloat16.ulp(std::min(std::fabs(down), std::fabs(up)))) << x;
            // A residual below an exact value steps to the next value down.
            const double below = specaa::kFloat16.roundDown(reference, -1);
            ASSERT_LT(below, reference) << x;
            ASSERT_EQ(specaa::kFloat16.roundUp(below), below) << x;
        }
    }
}

// The new functions' float evaluation lies inside their interval, and so does the double one: the
// model's interval covers the executions it claims to (matrix GGX, eigen split, stable filters).
TEST(Interval, FloatEvaluationsOfTheMatrixGgxAndStableFiltersLieInside)
{
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto i32 = [](float v) { return Interval32::ofFormatValue(v); };
    for (int trial = 0; trial < 20000; ++trial) {
        const double lambda1 = std::exp2(-16.0 * unit(rng)), lambda2 = std::exp2(-16.0 * unit(rng)), theta = 3.14159 * unit(rng);
        const double c = std::cos(theta), s = std::sin(theta);
        const float xx = static_cast<float>(c * c * lambda1 + s * s * lambda2), yy = static_cast<float>(s * s * lambda1 + c * c * lambda2),
                    xy = static_cast<float>(c * s * (lambda1 - lambda2));
        const Mat2<float> a(Vec2<float>(xx, xy), Vec2<float>(xy, yy));
        const Mat2<double> aDouble(Vec2<double>(xx, xy), Vec2<double>(xy, yy));
        const Mat2<Interval32> aInterval(Vec2<Interval32>(i32(xx), i32(xy)), Vec2<Interval32>(i32(xy), i32(yy)));
        auto direction = [&] {
            const double z = 0.01 + 0.99 * unit(rng), phi = 6.28318 * unit(rng), r = std::sqrt(1.0 - z * z);
            return Vec3<float>(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), static_cast<float>(z));
        };
        const Vec3<float> v = direction(), l = direction();
        float shrink = 1.0F;
        const auto asInterval = [&](const Vec3<float>& w) { return Vec3<Interval32>(i32(w.x), i32(w.y), i32(w.z)); };
        const auto asDouble = [](const Vec3<float>& w) { return Vec3<double>(w.x, w.y, w.z); };
        auto check = [&](const Interval32& allowed, float cpu, double ideal) {
            ASSERT_TRUE(allowed.contains(cpu)) << trial << " shrink " << shrink;
            ASSERT_TRUE(allowed.contains(ideal)) << trial;
            ASSERT_FALSE(allowed.maybeNaN) << trial;
        };
        check(ggxMatrixD(aInterval, asInterval(v)), ggxMatrixD(a, v), ggxMatrixD(aDouble, asDouble(v)));
        check(ggxMatrixG1(aInterval, asInterval(v)), ggxMatrixG1(a, v), ggxMatrixG1(aDouble, asDouble(v)));
        check(ggxMatrixG2(aInterval, asInterval(v), asInterval(l)), ggxMatrixG2(a, v, l), ggxMatrixG2(aDouble, asDouble(v), asDouble(l)));
        check(ggxMatrixSpecular(aInterval, asInterval(v), asInterval(l)), ggxMatrixSpecular(a, v, l),
              ggxMatrixSpecular(aDouble, asDouble(v), asDouble(l)));
        // The two-matrix terms with a second matrix below the first (the material under its filter).
        shrink = static_cast<float>(0.125 + 0.875 * unit(rng));
        const Mat2<float> m(Vec2<float>(xx * shrink, xy * shrink), Vec2<float>(xy * shrink, yy * shrink));
        const Mat2<double> mDouble(Vec2<double>(m[0][0], m[0][1]), Vec2<double>(m[1][0], m[1][1]));
        const Mat2<Interval32> mInterval(Vec2<Interval32>(i32(m[0][0]), i32(m[0][1])), Vec2<Interval32>(i32(m[1][0]), i32(m[1][1])));
        {
            SCOPED_TRACE("specaaGgxMatrixSpecularFiltered");
            check(ggxMatrixSpecularFiltered(aInterval, mInterval, asInterval(v), asInterval(l)), ggxMatrixSpecularFiltered(a, m, v, l),
                  ggxMatrixSpecularFiltered(aDouble, mDouble, asDouble(v), asDouble(l)));
        }
        {
            SCOPED_TRACE("specaaGgxMatrixMixtureD");
            check(ggxMatrixMixtureD(aInterval, mInterval, asInterval(v)), ggxMatrixMixtureD(a, m, v),
                  ggxMatrixMixtureD(aDouble, mDouble, asDouble(v)));
        }
        {
            SCOPED_TRACE("specaaGgxMatrixSpecularFilteredMixture");
            check(ggxMatrixSpecularFilteredMixture(aInterval, mInterval, asInterval(v), asInterval(l)), ggxMatrixSpecularFilteredMixture(a, m, v, l),
                  ggxMatrixSpecularFilteredMixture(aDouble, mDouble, asDouble(v), asDouble(l)));
        }
        const Vec4<Interval32> split = eigenSplitAlpha2(aInterval);
        const Vec4<float> splitFloat = eigenSplitAlpha2(a);
        const Vec4<double> splitDouble = eigenSplitAlpha2(aDouble);
        for (int k = 0; k < 4; ++k) check(split[k], splitFloat[k], splitDouble[k]);
        const Vec2<float> alpha2(static_cast<float>(unit(rng)), static_cast<float>(unit(rng)));
        const Vec2<float> du(v.x, l.y), dv(l.x, v.y);
        const Mat2<Interval32> stable =
            filterAnisotropicStable(Vec2<Interval32>(i32(alpha2.x), i32(alpha2.y)), Vec2<Interval32>(i32(du.x), i32(du.y)),
                                    Vec2<Interval32>(i32(dv.x), i32(dv.y)), Interval32(0.25));
        const Mat2<float> stableFloat = filterAnisotropicStable(alpha2, du, dv, 0.25F);
        const Mat2<double> stableDouble = filterAnisotropicStable(Vec2<double>(alpha2), Vec2<double>(du), Vec2<double>(dv), 0.25);
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) check(stable[col][row], stableFloat[col][row], stableDouble[col][row]);
        }
    }
}

TEST(Interval, NaNWhereTheOperationsMakeIt)
{
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_TRUE((Interval32(0.0) * Interval32(inf)).maybeNaN);
    EXPECT_TRUE((Interval32(inf) - Interval32(inf)).maybeNaN);
    EXPECT_FALSE((Interval32(2.0) * Interval32(inf)).maybeNaN);
    // min with a NaN operand may return either operand.
    const Interval32 either = min(Interval32(std::nan("")), Interval32(0.5));
    EXPECT_TRUE(either.maybeNaN);
    EXPECT_TRUE(either.contains(0.5));
    // Overflow rounds to the largest float or to +Inf.
    const Interval32 big = Interval32(1e30) * Interval32(1e30);
    EXPECT_TRUE(big.contains(std::numeric_limits<double>::infinity()));
    EXPECT_TRUE(big.contains(std::numeric_limits<float>::max()));
}

TEST(Interval, ThreeTermSumsCoverEveryAssociation)
{
    const double a = 1.0, b = std::ldexp(1.0, -24), c = std::ldexp(1.0, -24);
    const Interval32 sum = sum3(Interval32(a), Interval32(b), Interval32(c));
    const float leftToRight = (1.0F + std::ldexp(1.0F, -24)) + std::ldexp(1.0F, -24); // ties to even: 1
    const float rightFirst = 1.0F + (std::ldexp(1.0F, -24) + std::ldexp(1.0F, -24));  // 1 + 2^-23
    EXPECT_TRUE(sum.contains(leftToRight));
    EXPECT_TRUE(sum.contains(rightFirst));
}

// The float CPU evaluation of the same op sequence is one of the executions the spec allows, so
// it must lie in the interval; so must the ideal (real) value, approximated by double. The width
// check guards against a gate that accepts everything: ~12 roundings of positive terms (each at
// most 1 ulp of the running value, which never exceeds the result), plus the hull over the three
// summation orders of each dot, stay below 32 ulp of the result.
TEST(Interval, FloatEvaluationsOfTheFiltersLieInsideNarrowIntervals)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<float> unit(0.0F, 1.0F);
    std::uniform_real_distribution<float> derivative(-0.3F, 0.3F);
    for (int trial = 0; trial < 20000; ++trial) {
        const float alpha2 = unit(rng), sigma2 = 0.25F, kappa = 1.0F;
        const Vec3<float> dndx(derivative(rng), derivative(rng), derivative(rng)), dndy(derivative(rng), derivative(rng), derivative(rng));
        const auto asInterval = [](const Vec3<float>& v) { return Vec3<Interval32>(Interval32(v.x), Interval32(v.y), Interval32(v.z)); };
        const auto asDouble = [](const Vec3<float>& v) { return Vec3<double>(v.x, v.y, v.z); };

        const Interval32 allowed = filterIsotropic(Interval32(alpha2), asInterval(dndx), asInterval(dndy), Interval32(sigma2), Interval32(kappa));
        const float cpu = filterIsotropic(alpha2, dndx, dndy, sigma2, kappa);
        const double ideal = filterIsotropic<double>(alpha2, asDouble(dndx), asDouble(dndy), sigma2, kappa);
        ASSERT_TRUE(allowed.contains(cpu)) << trial;
        ASSERT_TRUE(allowed.contains(ideal)) << trial;
        if (ideal < 1.0) {
            EXPECT_LE(widthInUlps(allowed, ideal), 32.0) << trial;
        }

        const Interval32 allowedMax =
            filterIsotropicMaxEigenvalue(Interval32(alpha2), asInterval(dndx), asInterval(dndy), Interval32(sigma2), Interval32(kappa));
        ASSERT_TRUE(allowedMax.contains(filterIsotropicMaxEigenvalue(alpha2, dndx, dndy, sigma2, kappa))) << trial;
        ASSERT_TRUE(allowedMax.contains(filterIsotropicMaxEigenvalue<double>(alpha2, asDouble(dndx), asDouble(dndy), sigma2, kappa)));

        const Vec2<float> du(dndx.x, dndx.y), dv(dndy.x, dndy.y), a2(alpha2, unit(rng));
        const Vec2<Interval32> duI(Interval32(du.x), Interval32(du.y)), dvI(Interval32(dv.x), Interval32(dv.y)),
            a2I(Interval32(a2.x), Interval32(a2.y));
        const Mat2<Interval32> allowedA = filterAnisotropic(a2I, duI, dvI, Interval32(sigma2));
        const Mat2<float> cpuA = filterAnisotropic(a2, du, dv, sigma2);
        for (int col = 0; col < 2; ++col) {
            for (int row = 0; row < 2; ++row) ASSERT_TRUE(allowedA[col][row].contains(cpuA[col][row])) << trial;
        }
    }
}

TEST(Interval, NormalizeCoversDivisionAndInverseSqrtForms)
{
    const Vec3<float> v(0.3F, -1.7F, 2.2F);
    const Vec3<Interval32> allowed = normalize(Vec3<Interval32>(Interval32(v.x), Interval32(v.y), Interval32(v.z)));
    const float squared = (v.x * v.x + v.y * v.y) + v.z * v.z;
    const Vec3<float> divided = v / std::sqrt(squared);
    const Vec3<float> multiplied = v * (1.0F / std::sqrt(squared));
    for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(allowed[i].contains(divided[i]));
        EXPECT_TRUE(allowed[i].contains(multiplied[i]));
    }
}

} // namespace
