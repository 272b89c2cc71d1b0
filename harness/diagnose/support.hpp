// specaa diagnose, inside: what the derivative and normal-map kinds share (the roughness domains,
// the sweep of roughness, the tolerance a verdict allows, numbers as printed, the catalogue check).
#pragma once

#include "diagnose/diagnose.hpp"

#include <array>
#include <string>
#include <vector>

namespace specaa::diagnosis {

[[nodiscard]] const char* domainName(RoughnessDomain domain);
[[nodiscard]] const char* kindName(PortKind kind);
// alpha2 from a roughness in a domain, and back (alpha2 below 0 is taken as 0 on the way back).
[[nodiscard]] double toAlpha2(RoughnessDomain domain, double x);
[[nodiscard]] double fromAlpha2(RoughnessDomain domain, double alpha2);
// The upper median (what the fits take of their ratios); empty gives NaN, which no fit accepts.
[[nodiscard]] double upperMedian(std::vector<double> values);
// x rounded to the port's precision (binary32 or binary16).
[[nodiscard]] double roundTo(Precision precision, double x);

extern const std::vector<double> kAlpha2Sweep;

[[nodiscard]] inline double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// How close a port's output must come to a hypothesis to be explained by it, relative to the value
// (plus a floor for values near 0). fp32: 2^-12, 4096 ulp: a port of these filters is a handful of
// operations, each within 3 ulp by the Vulkan precision table except pow and exp2/log2-based domain
// conversions (exp2: 3 + 2|x| ulp, |x| <= 4 |log2 alpha| ~ 80 for the smallest alpha2 here), so a
// faithful port stays below ~300 ulp; every bug class moves the output by a factor (2, 1/2, a
// square, a square root) wherever it shows, far beyond 2^-12. fp16: 2^-5, 32 fp16 ulp for the same
// handful of operations at 2^-11 each, and a floor of 2^-12 (four flushed or subnormal intermediates
// of at most 2^-14, the smallest normal binary16, each).
struct Tolerance {
    double relative;
    double floor;
};
[[nodiscard]] Tolerance toleranceOf(Precision precision);

// A number as verdicts print it: 4 significant digits, NaN and Inf spelled out.
[[nodiscard]] std::string number(double x);

// Every verdict line's tag is one of the catalogue's (diagnose/classes.cpp): a new class is added
// there, with its meaning and its fixture, or the run stops with an internal error.
void requireCatalogued(const std::vector<std::string>& words);

} // namespace specaa::diagnosis
