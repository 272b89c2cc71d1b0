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
#include <utility>

namespace specaa {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

#if defined(__GNUC__) || defined(__clang__)
#define SPECAA_INTERVAL_INLINE [[gnu::always_inline]] inline
#else
#define SPECAA_INTERVAL_INLINE inline
#endif

// A binary floating-point format with `mantissaBits` stored fraction bits and smallest normal
// exponent `minExponent` (IEEE 754 binary32 and binary16).
// 2^exponent for exponents of normal doubles, exactly and at compile time.
constexpr double powerOfTwo(int exponent) { return std::bit_cast<double>(static_cast<std::uint64_t>(1023 + exponent) << 52); }

struct FloatFormat {
    int mantissaBits;
    int minExponent;
    int maxExponent;

    [[nodiscard]] constexpr double minNormal() const { return powerOfTwo(minExponent); }
    [[nodiscard]] constexpr double maxFinite() const { return (2.0 - powerOfTwo(-mantissaBits)) * powerOfTwo(maxExponent); }
    // Spacing of format values at |x| (the ULP of x), denormal range included; ulp(0) is the
    // smallest denormal. Read off the exponent bits of x.
    [[nodiscard]] double ulp(double x) const { return powerOfTwo(ulpExponent(x)); }
    // log2 of ulp(x).
    [[nodiscard]] int ulpExponent(double x) const
    {
        const auto bits = std::bit_cast<std::uint64_t>(x);
        const int exponent = static_cast<int>((bits >> 52) & 0x7ffU) - 1023; // |x| in [2^exponent, 2^(exponent+1))
        return std::max(exponent, minExponent) - mantissaBits;
    }
    // Largest format value <= x (residualSign < 0 means the exact value is slightly below x).
    // Inlined: it is most of the interval model's time.
    [[nodiscard]] SPECAA_INTERVAL_INLINE double roundDown(double x, int residualSign = 0) const
    {
        if (mantissaBits == 23 && minExponent == -126 && maxExponent == 127) {
            if (std::isnan(x) || std::isinf(x)) return x;
            // binary32 fast path: the host's float conversion rounds to nearest (denormals kept).
            auto down = static_cast<float>(x);
            if (static_cast<double>(down) > x || (static_cast<double>(down) == x && residualSign < 0)) {
                down = previousFloat(down);
            }
            return down;
        }
        return roundDownBits(x, residualSign);
    }
    // Any format, by clearing the double's low mantissa bits (no division, no library call).
    [[nodiscard]] double roundDownBits(double x, int residualSign) const
    {
        if (!(std::fabs(x) < std::numeric_limits<double>::infinity())) return x; // NaN, +-Inf
        const double magnitude = std::fabs(x);
        double truncated; // |x| rounded toward zero to the format's precision
        if (magnitude >= minNormal()) {
            const auto bits = std::bit_cast<std::uint64_t>(magnitude);
            truncated = std::bit_cast<double>(bits & ~((std::uint64_t{1} << (52 - mantissaBits)) - 1));
        } else {
            // Denormal range: a multiple of the smallest denormal; the scalings are exact.
            const int exponent = minExponent - mantissaBits;
            truncated = static_cast<double>(static_cast<std::int64_t>(magnitude * powerOfTwo(-exponent))) * powerOfTwo(exponent);
        }
        double down = 0.0;
        if (!std::signbit(x)) {
            down = truncated;
            if (down == x && residualSign < 0) down = x - ulp(nextDown(x));
        } else if (truncated == magnitude) {
            down = residualSign < 0 ? x - ulp(x) : x;
        } else {
            down = -(truncated + ulp(truncated)); // the next format value beyond |x|
        }
        if (down > maxFinite()) return maxFinite();
        if (down < -maxFinite()) return -std::numeric_limits<double>::infinity();
        return down;
    }
    // Smallest format value >= x.
    [[nodiscard]] SPECAA_INTERVAL_INLINE double roundUp(double x, int residualSign = 0) const { return -roundDown(-x, -residualSign); }
    // The format value nearest to x, ties to even (IEEE round to nearest); beyond the largest finite
    // value by half a spacing or more, +-Inf.
    [[nodiscard]] double roundNearest(double x) const
    {
        if (!(std::fabs(x) < std::numeric_limits<double>::infinity())) return x;
        const int exponent = ulpExponent(x);
        // |x| / spacing < 2^(mantissaBits + 2): adding and subtracting 1.5 * 2^52 rounds it to an
        // integer, ties to even, in the default rounding mode; the scalings are exact.
        const double scaled = x * powerOfTwo(-exponent);
        constexpr double kMagic = 0x1.8p52;
        const double rounded = scaled >= 0.0 ? (scaled + kMagic) - kMagic : (scaled - kMagic) + kMagic;
        // copysign: (-0 + kMagic) - kMagic is +0, and a value rounded to zero keeps its sign (IEEE).
        const double nearest = std::copysign(rounded * powerOfTwo(exponent), x);
        if (std::fabs(nearest) > maxFinite()) return std::copysign(std::numeric_limits<double>::infinity(), x);
        return nearest;
    }
    // The neighbouring doubles of a finite value (nextafter without the library call).
    static double nextUp(double x)
    {
        if (x == 0.0) return std::numeric_limits<double>::denorm_min();
        auto bits = std::bit_cast<std::uint64_t>(x);
        bits = x > 0.0 ? bits + 1 : bits - 1;
        return std::bit_cast<double>(bits);
    }
    static double nextDown(double x) { return -nextUp(-x); }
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
// Relaxed precision (RelaxedPrecision, mediump, min16float): binary16's precision, but SPIR-V only
// promises the range (-2^14, 2^14), so the largest finite value is (2 - 2^-10) 2^13.
inline constexpr FloatFormat kRelaxed16{10, -14, 13};

template <const FloatFormat& Format> class Interval {
public:
    // No member initialisers: GLM stores components in unions, which need a trivial default constructor.
    double lo;
    double hi;
    bool maybeNaN;
    // Some operand or intermediate result of the expression may be +-Inf. Without
    // SignedZeroInfNanPreserve such a value is undefined, so the gate does not apply there.
    bool reachedInfinity;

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
        reachedInfinity = false;
        admitFlush();
        reachedInfinity = containsInf();
    }
    // An input that is already a value of the format (the harness rounds inputs first): no rounding,
    // but a denormal may still be flushed.
    static Interval ofFormatValue(double value)
    {
        if (std::isnan(value)) return anything();
        Interval r = bounds(value, value);
        r.admitFlush();
        return r;
    }
    static Interval bounds(double lower, double upper, bool nan = false)
    {
        Interval r; // NOLINT: every member is set below
        r.lo = lower;
        r.hi = upper;
        r.maybeNaN = nan;
        r.reachedInfinity = std::isinf(lower) || std::isinf(upper);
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
        Interval r = bounds(std::min(lo, other.lo), std::max(hi, other.hi), maybeNaN || other.maybeNaN);
        r.reachedInfinity = reachedInfinity || other.reachedInfinity;
        return r;
    }

    friend Interval operator-(const Interval& a) { return from(bounds(-a.hi, -a.lo, a.maybeNaN), a); }
    friend Interval operator+(const Interval& a, const Interval& b) { return from(add(a, b), a, b); }
    friend Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }
    friend Interval operator*(const Interval& a, const Interval& b) { return from(multiply(a, b), a, b); }
    friend Interval operator/(const Interval& a, const Interval& b) { return from(divide(a, b), a, b); }

    friend Interval inverseSqrt(const Interval& a)
    {
        const bool nan = a.maybeNaN || a.lo < 0.0;
        if (a.hi < 0.0) return from(bounds(kInfinity, -kInfinity, true), a);
        const double lower = std::max(a.lo, 0.0);
        // Decreasing; 1/sqrt(+-0) = +Inf and 1/sqrt(Inf) = 0 exactly. 1.0 / std::sqrt is within a
        // double ULP or so of the exact value: bound it by its neighbours.
        // 1.0 / std::sqrt rounds twice: two double ULPs either side bracket the exact value. For a
        // positive v, v (1 -+ 2^-51) moves by 2 to 4 of v's ULPs (and needs no library call).
        auto below = [](double v) { return v * (1.0 - 0x1p-51); };
        auto above = [](double v) { return v * (1.0 + 0x1p-51); };
        const double smallest = std::isinf(a.hi) ? 0.0 : below(1.0 / std::sqrt(a.hi));
        const double largest = lower == 0.0 ? kInfinity : above(1.0 / std::sqrt(lower));
        auto [low, high] = ulpSlack(smallest, largest, 2.0);
        Interval r = bounds(std::isinf(a.hi) ? 0.0 : std::max(0.0, Format.roundUp(low)), lower == 0.0 ? kInfinity : Format.roundDown(high), nan);
        if (r.lo > r.hi) r = bounds(Format.roundDown(low), Format.roundUp(high), nan);
        r.admitFlush();
        // The interval does not know the sign of a zero (a negative denormal may flush to -0), and
        // 1 / sqrt(-0) is -Inf.
        if (lower == 0.0) r.lo = -kInfinity;
        return from(r, a);
    }

    // sqrt(x) is specified as 1 / inverseSqrt(x), over the whole operand interval; sqrt(0) = 0 and
    // sqrt(Inf) = Inf are exact.
    friend Interval sqrt(const Interval& a)
    {
        const bool nan = a.maybeNaN || a.lo < 0.0;
        if (a.hi < 0.0) return from(bounds(kInfinity, -kInfinity, true), a);
        const double lower = std::max(a.lo, 0.0);
        if (lower == 0.0 && a.hi == 0.0) return from(bounds(0.0, 0.0, nan), a);
        if (std::isinf(lower)) return from(bounds(kInfinity, kInfinity, nan), a);
        // The positive part, with its endpoints at 0 and Inf replaced by the nearest format values.
        const double positiveLo = lower == 0.0 ? std::ldexp(1.0, Format.minExponent - Format.mantissaBits) : lower;
        const double positiveHi = std::isinf(a.hi) ? Format.maxFinite() : a.hi;
        Interval r = Interval(1.0) / inverseSqrt(bounds(positiveLo, positiveHi));
        if (lower == 0.0) r.lo = 0.0;
        if (std::isinf(a.hi)) r.hi = kInfinity;
        r.maybeNaN = nan;
        r.admitFlush();
        return from(r, a);
    }

    // x * x: one operand, so never negative (an interval product of x with itself would say otherwise).
    friend Interval square(const Interval& a)
    {
        if (a.lo >= 0.0 || a.hi <= 0.0 || a.maybeNaN) return a * a;
        const double magnitude = std::max(-a.lo, a.hi);
        Interval r = bounds(0.0, roundedProduct(magnitude, magnitude, true), false);
        return from(r, a);
    }

    friend Interval abs(const Interval& a)
    {
        if (a.lo >= 0.0) return a;
        if (a.hi <= 0.0) return -a;
        return from(bounds(0.0, std::max(-a.lo, a.hi), a.maybeNaN), a);
    }
    // min/max are exact. With a NaN operand GLSL and HLSL return either operand, so the other
    // operand's values (and NaN) become possible.
    friend Interval min(const Interval& a, const Interval& b)
    {
        Interval r = bounds(std::min(a.lo, b.lo), std::min(a.hi, b.hi), a.maybeNaN || b.maybeNaN);
        if (a.maybeNaN) r = r.hull(b);
        if (b.maybeNaN) r = r.hull(a);
        return from(r, a, b);
    }
    friend Interval max(const Interval& a, const Interval& b) { return -min(-a, -b); }
    // x >= threshold ? ifTrue : ifFalse; where the comparison can go either way, either side.
    // A NaN comparison is false.
    friend Interval selectIfGreaterEqual(const Interval& x, const Interval& threshold, const Interval& ifTrue, const Interval& ifFalse)
    {
        const bool canBeTrue = x.hi >= threshold.lo;
        const bool canBeFalse = x.lo < threshold.hi || x.maybeNaN || threshold.maybeNaN;
        // Only a side that can be selected passes on its history: an Inf in a discarded side is harmless.
        Interval r = (canBeTrue && canBeFalse) ? ifTrue.hull(ifFalse) : (canBeTrue ? ifTrue : ifFalse);
        return from(r, x, threshold);
    }
    friend Interval floor(const Interval& a) { return from(bounds(std::floor(a.lo), std::floor(a.hi), a.maybeNaN), a); }

    // exp(x), increasing. The Vulkan specification's precision table allows 3 + 2 |x| ULP for a
    // 32-bit result and 1 + 2 |x| ULP for a 16-bit one (relaxed precision: the 16-bit bound); the
    // largest |x| of the operand sets the slack. exp(-Inf) = 0 and exp(Inf) = Inf are exact.
    friend Interval exp(const Interval& a)
    {
        if (a.lo > a.hi) return from(bounds(kInfinity, -kInfinity, a.maybeNaN), a);
        if (a.hi == -kInfinity) return from(bounds(0.0, 0.0, a.maybeNaN), a);
        if (a.lo == kInfinity) return from(bounds(kInfinity, kInfinity, a.maybeNaN), a);
        // exp(x) (1 + (3 + 2 |x|) ulp) grows with x, so the slack at each end is that end's; the larger
        // of the two serves both. An infinite end has an exact result (0 or Inf) and sets none.
        auto finiteMagnitude = [](double x) { return std::isinf(x) ? 0.0 : std::fabs(x); };
        const double magnitude = std::max(finiteMagnitude(a.lo), finiteMagnitude(a.hi));
        const double ulps = (Format.mantissaBits > 10 ? 3.0 : 1.0) + 2.0 * magnitude;
        // std::exp is within a double ULP or so of the exact value: two either side bracket it.
        const double smallest = std::exp(a.lo) * (1.0 - 0x1p-51);
        const double largest = std::exp(a.hi) * (1.0 + 0x1p-51);
        auto [low, high] = ulpSlack(smallest, largest, ulps);
        const double lower = std::max(0.0, Format.roundDown(low));
        const double upper = (std::isinf(largest) || high > Format.maxFinite()) ? kInfinity : Format.roundUp(high);
        Interval r = bounds(lower, upper, a.maybeNaN);
        r.admitFlush();
        return from(r, a);
    }

    // x1 y1 - x2 y2 as specaaDifferenceOfProducts computes it: Dekker's error-free products in
    // fp32, every step `precise` (NoContraction), then one conversion to the format. Unlike the
    // operations above this is not op by op (rounding each step either way, an error-free
    // transform is not exact, and det A could come out <= 0): it assumes that fp32 add, sub and
    // mul round to nearest, the Vulkan default without RoundingModeRTZ. Then, with E the exact
    // value, M = |x1 y1| + |x2 y2| and u = 2^-24: product + error == x y exactly (Dekker, while
    // the products' errors are normal), so only hi = fl(p1 - p2), lo = fl(e1 - e2) and their sum
    // round. Where p1 and p2 are within a factor 2 (Sterbenz) hi is exact and
    // |r - E| <= u |E| + (1 + u) u^2 M; elsewhere |p1 - p2| >= M (1 - u) / 4, so
    // |r - E| <= u |E| (2 + 9 u). Both are inside (2 u + 16 u^2) |E| + 2 u^2 M. A flushed or
    // inexact error term (products below 2^-100) adds at most 2^-126 per step: 2^-122 in all.
    // A device that rounds otherwise can fall outside: the gate then fails, naming this bound.
    friend Interval differenceOfProducts(const Interval& x1, const Interval& y1, const Interval& x2, const Interval& y2)
    {
        Interval direct = x1 * y1 - x2 * y2;
        if (model::gProductsForm == model::ProductsForm::Direct) return direct;
        // No gate where a product overflows, but a NaN is possible as well as the direct form's Inf:
        // the split (4097 x) or the error terms then subtract Inf from Inf.
        if (direct.maybeNaN || direct.reachedInfinity) {
            direct.maybeNaN = true;
            return direct;
        }
        // The exact products' ranges: endpoints are format values (<= 24 significant bits), whose
        // products are exact in double.
        auto productRange = [](const Interval& a, const Interval& b) {
            const double corners[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
            return std::pair{std::min({corners[0], corners[1], corners[2], corners[3]}), std::max({corners[0], corners[1], corners[2], corners[3]})};
        };
        const auto [product1Lo, product1Hi] = productRange(x1, y1);
        const auto [product2Lo, product2Hi] = productRange(x2, y2);
        const double magnitude = std::max(std::fabs(product1Lo), std::fabs(product1Hi)) + std::max(std::fabs(product2Lo), std::fabs(product2Hi));
        // E's range, rounded outward (the double difference may round).
        const double exactLo = FloatFormat::nextDown(product1Lo - product2Hi);
        const double exactHi = FloatFormat::nextUp(product1Hi - product2Lo);
        constexpr double u = 0x1p-24;
        const double relative = 2.0 * u + 16.0 * u * u;
        const double absolute = 2.0 * u * u * magnitude + 0x1p-122;
        // E - c |E| is increasing in E (c < 1): the bounds come from the ends of E's range.
        const double lower = FloatFormat::nextDown(exactLo - relative * std::fabs(exactLo) - absolute);
        const double upper = FloatFormat::nextUp(exactHi + relative * std::fabs(exactHi) + absolute);
        // The fp32 result, then its conversion to the format (either way).
        Interval r = bounds(Format.roundDown(kFloat32.roundDown(lower)), Format.roundUp(kFloat32.roundUp(upper)), false);
        r.admitFlush();
        r = from(from(r, x1, y1), x2, y2);
        return model::gProductsForm == model::ProductsForm::Either ? r.hull(direct) : r;
    }

    // Any association order of a + b + c (a compiler may reassociate a dot product).
    friend Interval sum3(const Interval& a, const Interval& b, const Interval& c) { return ((a + b) + c).hull((a + c) + b).hull((b + c) + a); }
    // v / length(v) as the specification defines it, or v * inverseSqrt(dot(v, v)) as GPUs run it.
    friend model::Vec3<Interval> normalize(const model::Vec3<Interval>& v)
    {
        Interval squaredLength = model::dotSelf(v);
        Interval length = sqrt(squaredLength);
        Interval inverseLength = inverseSqrt(squaredLength);
        return {(v.x / length).hull(v.x * inverseLength), (v.y / length).hull(v.y * inverseLength), (v.z / length).hull(v.z * inverseLength)};
    }

private:
    [[nodiscard]] bool empty() const { return lo > hi; }
    [[nodiscard]] bool containsZero() const { return lo <= 0.0 && hi >= 0.0; }
    [[nodiscard]] bool containsInf() const { return std::isinf(lo) || std::isinf(hi); }
    static int sign(double x) { return (x > 0.0) - (x < 0.0); }

    // A result remembers whether anything it was computed from reached infinity.
    static Interval from(Interval r, const Interval& a)
    {
        r.reachedInfinity = r.reachedInfinity || a.reachedInfinity || r.containsInf();
        return r;
    }
    static Interval from(Interval r, const Interval& a, const Interval& b) { return from(from(r, a), b); }

    static Interval add(const Interval& a, const Interval& b)
    {
        bool nan = a.maybeNaN || b.maybeNaN || (a.lo == -kInfinity && b.hi == kInfinity) || (a.hi == kInfinity && b.lo == -kInfinity);
        if (a.empty() || b.empty()) return bounds(kInfinity, -kInfinity, nan);
        Interval r = bounds(roundedSum(a.lo, b.lo, false), roundedSum(a.hi, b.hi, true), nan);
        if (std::isnan(r.lo) || std::isnan(r.hi)) return anything();
        r.admitFlush();
        return r;
    }

    static Interval multiply(const Interval& a, const Interval& b)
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
                lower = std::min(lower, roundedProduct(x, y, false));
                upper = std::max(upper, roundedProduct(x, y, true));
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

    static Interval divide(const Interval& a, const Interval& b)
    {
        bool nan = a.maybeNaN || b.maybeNaN || (a.containsZero() && b.containsZero()) || (a.containsInf() && b.containsInf());
        if (a.empty() || b.empty()) return bounds(kInfinity, -kInfinity, nan);
        const double bound = Format.minNormal();
        const double magnitudeLo = b.containsZero() ? 0.0 : std::min(std::fabs(b.lo), std::fabs(b.hi));
        const double magnitudeHi = std::max(std::fabs(b.lo), std::fabs(b.hi));
        // Divisors outside [2^emin, 2^-emin] have no precision requirement at all.
        if (magnitudeLo < bound || magnitudeHi > 1.0 / bound) return anything();
        // 2.5 ULP of the exact quotient. Division is monotone in each operand here (the divisor has
        // one sign), so the quotients lie between the corners'; each corner quotient is within a
        // double ULP of the exact one, so its neighbours bound it.
        double smallest = kInfinity;
        double largest = -kInfinity;
        for (double x : {a.lo, a.hi}) {
            for (double y : {b.lo, b.hi}) {
                const double quotient = x / y; // finite y here; x may be infinite
                smallest = std::min(smallest, std::isinf(quotient) ? quotient : FloatFormat::nextDown(quotient));
                largest = std::max(largest, std::isinf(quotient) ? quotient : FloatFormat::nextUp(quotient));
            }
        }
        auto [low, high] = ulpSlack(smallest, largest, 2.5);
        double lower = std::isinf(smallest) ? smallest : Format.roundUp(low);
        double upper = std::isinf(largest) ? largest : Format.roundDown(high);
        // Beyond the largest finite value a result may overflow to Inf (roundDown stops at the
        // largest finite value, so widen explicitly).
        if (high > Format.maxFinite()) upper = kInfinity;
        if (low < -Format.maxFinite()) lower = -kInfinity;
        Interval r = bounds(lower, upper, nan);
        r.admitFlush();
        return r;
    }

    // [lowest, highest] of v -+ k ulp(v) over every v in [smallest, largest]. The ULP doubles at each
    // power of two, so a value just above one reaches lower than smallest - k ulp(smallest) can.
    static std::pair<double, double> ulpSlack(double smallest, double largest, double k)
    {
        auto lowest = [k](double from, double to) {
            if (std::isinf(from)) return from;
            double result = from - k * Format.ulp(from);
            if (from > 0.0) {
                // The smallest power of two above `from` (a normal double: format values are).
                const int exponent = static_cast<int>((std::bit_cast<std::uint64_t>(from) >> 52) & 0x7ffU) - 1023 + 1;
                const double power = powerOfTwo(exponent);
                if (power <= to) result = std::min(result, power - k * Format.ulp(power));
            }
            return result; // for v <= 0, v - k ulp(v) grows with v
        };
        return {lowest(smallest, largest), -lowest(-largest, -smallest)};
    }

    static double roundedProduct(double x, double y, bool upper)
    {
        const double product = x * y;
        // Endpoints are format values: with at most 26 significant bits each, their product is exact
        // in double (and cannot leave its range), so there is no residual to find.
        if constexpr (Format.mantissaBits <= 25) return upper ? Format.roundUp(product) : Format.roundDown(product);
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
using IntervalRelaxed = Interval<kRelaxed16>;

} // namespace specaa
