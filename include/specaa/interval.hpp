// specaa::Interval: the set of results a conforming Vulkan implementation may return.
// SPDX-License-Identifier: MIT
//
// Each operation maps intervals of format values to the interval of every value the Vulkan spec
// ("Precision and Operation of SPIR-V Instructions") allows for some choice of operands inside them:
//   add, sub, mul      the exact result rounded either way (the direction is implementation-defined);
//   div                within 2.5 ULP of the exact quotient for |divisor| in [2^emin, 2^-emin];
//                      unbounded outside that range;
//   inverseSqrt        within 2 ULP; sqrt is inherited from 1 / inverseSqrt (so div's bound on top);
//   min, max, abs, saturate, floor   exact.
// Denormals may be flushed: any result (or constant) that can be denormal also admits 0. A fused
// multiply-add lies inside the interval of the separate multiply and add (the unrounded product is
// in the product's interval), so contraction needs no extra term; summation order is a free choice
// of the compiler, so sum3 (and dot) take the hull over the three orders. `maybeNaN` records that
// NaN is a possible result (0 * Inf, Inf - Inf, a NaN operand, ...).
// Endpoints are always values of the format (or +-Inf), held in doubles; rounding to the format uses
// the sign of the exact residual, so the bounds are exact, not padded.
#pragma once

#include "specaa/model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace specaa {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A binary floating-point format with `mantissaBits` stored fraction bits and smallest normal
// exponent `minExponent` (IEEE 754 binary32 and binary16).
struct FloatFormat {
    int mantissaBits;
    int minExponent;
    int maxExponent;

    [[nodiscard]] constexpr double minNormal() const { return std::ldexp(1.0, minExponent); }
    [[nodiscard]] double maxFinite() const { return std::ldexp(2.0 - std::ldexp(1.0, -mantissaBits), maxExponent); }
    // Spacing of format values at |x| (the ULP of x), denormal range included.
    [[nodiscard]] double ulp(double x) const
    {
        int exponent = 0;
        std::frexp(x, &exponent); // |x| = m 2^exponent, m in [0.5, 1)
        return std::ldexp(1.0, std::max(exponent - 1, minExponent) - mantissaBits);
    }
    // Largest format value <= x (residualSign < 0 means the exact value is slightly below x).
    [[nodiscard]] double roundDown(double x, int residualSign = 0) const
    {
        if (std::isnan(x) || std::isinf(x)) return x;
        if (mantissaBits == 23 && minExponent == -126 && maxExponent == 127) {
            // binary32 fast path: the host's float conversion rounds to nearest (denormals kept).
            auto down = static_cast<float>(x);
            if (static_cast<double>(down) > x || (static_cast<double>(down) == x && residualSign < 0)) {
                down = previousFloat(down);
            }
            return down;
        }
        double spacing = ulp(x);
        double down = std::floor(x / spacing) * spacing;
        if (down == x && residualSign < 0) down = x - ulp(std::nextafter(x, -kInfinity));
        if (down > maxFinite()) return maxFinite();
        if (down < -maxFinite()) return -kInfinity;
        return down;
    }
    // Smallest format value >= x.
    [[nodiscard]] double roundUp(double x, int residualSign = 0) const { return -roundDown(-x, -residualSign); }
    // The next float below a finite or +Inf value (nextafterf without the library call).
    static float previousFloat(float value)
    {
        if (value == 0.0F) return -std::numeric_limits<float>::denorm_min();
        auto bits = std::bit_cast<std::uint32_t>(value);
        bits = value > 0.0F ? bits - 1 : bits + 1;
        return std::bit_cast<float>(bits);
    }
    [[nodiscard]] bool isDenormal(double x) const { return x != 0.0 && std::fabs(x) < minNormal(); }
};

inline constexpr FloatFormat kFloat32{23, -126, 127};
inline constexpr FloatFormat kFloat16{10, -14, 15};

template <const FloatFormat& Format> class Interval {
public:
    // No member initialisers: GLM stores components in unions, which need a trivial default constructor.
    double lo;
    double hi;
    bool maybeNaN;

    Interval() = default;
    // A constant or an input: every format value the compiler may round it to, flushed or not.
    Interval(double value) // NOLINT(google-explicit-constructor): model code writes T(2), T(0.5)
    {
        if (std::isnan(value)) {
            *this = anything();
            return;
        }
        lo = Format.roundDown(value);
        hi = Format.roundUp(value);
        maybeNaN = false;
        admitFlush();
    }
    static Interval bounds(double lower, double upper, bool nan = false)
    {
        Interval r; // NOLINT: every member is set below
        r.lo = lower;
        r.hi = upper;
        r.maybeNaN = nan;
        return r;
    }
    static Interval anything() { return bounds(-kInfinity, kInfinity, true); }

    [[nodiscard]] bool contains(double value) const
    {
        if (std::isnan(value)) return maybeNaN;
        return lo <= value && value <= hi;
    }
    [[nodiscard]] Interval hull(const Interval& other) const
    {
        return bounds(std::min(lo, other.lo), std::max(hi, other.hi), maybeNaN || other.maybeNaN);
    }

    friend Interval operator-(const Interval& a) { return bounds(-a.hi, -a.lo, a.maybeNaN); }

    friend Interval operator+(const Interval& a, const Interval& b)
    {
        bool nan = a.maybeNaN || b.maybeNaN || (a.lo == -kInfinity && b.hi == kInfinity) || (a.hi == kInfinity && b.lo == -kInfinity);
        if (a.empty() || b.empty()) return bounds(kInfinity, -kInfinity, nan);
        Interval r = bounds(roundedSum(a.lo, b.lo, false), roundedSum(a.hi, b.hi, true), nan);
        if (std::isnan(r.lo) || std::isnan(r.hi)) return anything();
        r.admitFlush();
        return r;
    }
    friend Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }

    friend Interval operator*(const Interval& a, const Interval& b)
    {
        bool nan = a.maybeNaN || b.maybeNaN || (a.containsZero() && b.containsInf()) || (a.containsInf() && b.containsZero());
        if (a.empty() || b.empty()) return bounds(kInfinity, -kInfinity, nan);
        if (a.lo >= 0.0 && b.lo >= 0.0 && !nan) { // common case: the corners are (lo, lo) and (hi, hi)
            Interval r = bounds(roundedProduct(a.lo, b.lo, false), roundedProduct(a.hi, b.hi, true), false);
            r.admitFlush();
            return r;
        }
        double lower = kInfinity;
        double upper = -kInfinity;
        for (double x : {a.lo, a.hi}) {
            for (double y : {b.lo, b.hi}) {
                if ((x == 0.0 && std::isinf(y)) || (std::isinf(x) && y == 0.0)) continue; // NaN, flagged above
                double product = x * y;
                int residual = std::isinf(product) ? 0 : sign(std::fma(x, y, -product));
                lower = std::min(lower, Format.roundDown(product, residual));
                upper = std::max(upper, Format.roundUp(product, residual));
            }
        }
        if (lower > upper) { // only 0 * Inf combinations: the result is NaN alone
            lower = 0.0;
            upper = 0.0;
        }
        // Signed zero aside, 0 lies between the corner products whenever an operand spans it.
        Interval r = bounds(lower, upper, nan);
        r.admitFlush();
        return r;
    }

    friend Interval operator/(const Interval& a, const Interval& b)
    {
        bool nan = a.maybeNaN || b.maybeNaN || (a.containsZero() && b.containsZero()) || (a.containsInf() && b.containsInf());
        if (a.empty() || b.empty()) return bounds(kInfinity, -kInfinity, nan);
        double bound = Format.minNormal();
        double magnitudeLo = b.containsZero() ? 0.0 : std::min(std::fabs(b.lo), std::fabs(b.hi));
        double magnitudeHi = std::max(std::fabs(b.lo), std::fabs(b.hi));
        // Divisors outside [2^emin, 2^-emin] have no precision requirement at all.
        if (magnitudeLo < bound || magnitudeHi > 1.0 / bound) return anything();
        double lower = kInfinity;
        double upper = -kInfinity;
        for (double x : {a.lo, a.hi}) {
            for (double y : {b.lo, b.hi}) {
                double quotient = x / y; // finite y here; x may be infinite
                if (std::isinf(quotient)) {
                    lower = std::min(lower, quotient);
                    upper = std::max(upper, quotient);
                    continue;
                }
                // 2.5 ULP of the exact quotient; quotient is within one double ULP of it, so the
                // bound is taken from the double neighbours outward (never narrower than the spec).
                double slack = 2.5 * Format.ulp(quotient);
                lower = std::min(lower, Format.roundUp(std::nextafter(quotient, -kInfinity) - slack));
                upper = std::max(upper, Format.roundDown(std::nextafter(quotient, kInfinity) + slack));
            }
        }
        Interval r = bounds(lower, upper, nan);
        r.admitFlush();
        return r;
    }

    friend Interval inverseSqrt(const Interval& a)
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const bool nan = a.maybeNaN || a.lo < 0.0;
        if (a.hi < 0.0) return bounds(kInf, -kInf, true);
        // Decreasing: the upper bound comes from the smallest operand. 1/sqrt(+-0) = +Inf exactly.
        auto bound = [](double x, bool upper) -> double {
            if (x == 0.0) return kInf;
            if (std::isinf(x)) return 0.0;
            const double value = 1.0 / std::sqrt(x); // within ~1 double ULP of the exact value
            const double slack = 2.0 * Format.ulp(value);
            return upper ? Format.roundDown(std::nextafter(value, kInf) + slack)
                         : Format.roundUp(std::nextafter(value, -kInf) - slack);
        };
        Interval r = bounds(bound(a.hi, false), bound(std::max(a.lo, 0.0), true), nan);
        r.admitFlush();
        return r;
    }

    // sqrt(x) is specified as 1 / inverseSqrt(x); sqrt(0) = 0 and sqrt(Inf) = Inf are exact.
    friend Interval sqrt(const Interval& a)
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const bool nan = a.maybeNaN || a.lo < 0.0;
        if (a.hi < 0.0) return bounds(kInf, -kInf, true);
        auto bound = [](double x, bool upper) -> double {
            if (x == 0.0 || std::isinf(x)) return x;
            const Interval inherited = Interval(1.0) / inverseSqrt(bounds(x, x));
            return upper ? inherited.hi : inherited.lo;
        };
        Interval r = bounds(bound(std::max(a.lo, 0.0), false), bound(a.hi, true), nan);
        r.admitFlush();
        return r;
    }

    friend Interval abs(const Interval& a)
    {
        if (a.lo >= 0.0) return a;
        if (a.hi <= 0.0) return -a;
        return bounds(0.0, std::max(-a.lo, a.hi), a.maybeNaN);
    }
    // min/max are exact. With a NaN operand GLSL and HLSL return either operand, so the other
    // operand's values (and NaN) become possible.
    friend Interval min(const Interval& a, const Interval& b)
    {
        Interval r = bounds(std::min(a.lo, b.lo), std::min(a.hi, b.hi), a.maybeNaN || b.maybeNaN);
        if (a.maybeNaN) r = r.hull(b);
        if (b.maybeNaN) r = r.hull(a);
        return r;
    }
    friend Interval max(const Interval& a, const Interval& b) { return -min(-a, -b); }
    friend Interval floor(const Interval& a) { return bounds(std::floor(a.lo), std::floor(a.hi), a.maybeNaN); }

    // Any association order of a + b + c (a compiler may reassociate a dot product).
    friend Interval sum3(const Interval& a, const Interval& b, const Interval& c)
    {
        return ((a + b) + c).hull((a + c) + b).hull((b + c) + a);
    }
    // v / length(v) as the specification defines it, or v * inverseSqrt(dot(v, v)) as GPUs run it.
    friend model::Vec3<Interval> normalize(const model::Vec3<Interval>& v)
    {
        Interval squaredLength = model::dot(v, v);
        Interval length = sqrt(squaredLength);
        Interval inverseLength = inverseSqrt(squaredLength);
        return {(v.x / length).hull(v.x * inverseLength), (v.y / length).hull(v.y * inverseLength),
                (v.z / length).hull(v.z * inverseLength)};
    }

private:
    [[nodiscard]] bool empty() const { return lo > hi; }
    [[nodiscard]] bool containsZero() const { return lo <= 0.0 && hi >= 0.0; }
    [[nodiscard]] bool containsInf() const { return std::isinf(lo) || std::isinf(hi); }
    static int sign(double x) { return (x > 0.0) - (x < 0.0); }

    static double roundedProduct(double x, double y, bool upper)
    {
        const double product = x * y;
        const int residual = std::isinf(product) ? 0 : sign(std::fma(x, y, -product));
        return upper ? Format.roundUp(product, residual) : Format.roundDown(product, residual);
    }

    static double roundedSum(double x, double y, bool upper)
    {
        double sum = x + y;
        if (std::isnan(sum)) return sum;
        int residual = 0;
        if (!std::isinf(sum)) { // TwoSum: the exact rounding error of x + y
            double yVirtual = sum - x;
            double error = (x - (sum - yVirtual)) + (y - yVirtual);
            residual = sign(error);
        }
        return upper ? Format.roundUp(sum, residual) : Format.roundDown(sum, residual);
    }

    // A denormal result may be flushed to zero: admit 0 when the interval reaches the denormal range.
    void admitFlush()
    {
        double minNormal = Format.minNormal();
        if (lo > 0.0 && lo < minNormal) lo = 0.0;
        if (hi < 0.0 && hi > -minNormal) hi = 0.0;
    }
};

using Interval32 = Interval<kFloat32>;
using Interval16 = Interval<kFloat16>;

} // namespace specaa
