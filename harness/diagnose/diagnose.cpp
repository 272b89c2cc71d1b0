#include "diagnose/diagnose.hpp"
#include "diagnose/classes.hpp"

#include "common/error.hpp"
#include "conform/eval.hpp"
#include "conform/functions.hpp"
#include "gpu/device.hpp"
#include "gpu/options.hpp"
#include "gpu/spirv.hpp"
#include "specaa/half.hpp"
#include "specaa/model.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <thread>
#include <mutex>
#include <iostream>
#include <condition_variable>
#include <chrono>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace specaa {

namespace {

// ---- roughness domains ---------------------------------------------------------------------------

const char* domainName(RoughnessDomain domain)
{
    switch (domain) {
    case RoughnessDomain::Alpha2: return "alpha2";
    case RoughnessDomain::Alpha: return "alpha";
    case RoughnessDomain::PerceptualRoughness: return "perceptual roughness";
    case RoughnessDomain::Smoothness: return "smoothness";
    case RoughnessDomain::Projected: return "projected alpha2";
    }
    return "?";
}

const char* kindName(PortKind kind)
{
    return kind == PortKind::Isotropic ? "isotropic" : kind == PortKind::AxisAligned ? "axis-aligned" : kind == PortKind::Anisotropic ? "anisotropic" : "normal-map";
}

double toAlpha2(RoughnessDomain domain, double x)
{
    switch (domain) {
    case RoughnessDomain::Alpha2: return x;
    case RoughnessDomain::Alpha: return x * x;
    case RoughnessDomain::PerceptualRoughness: return (x * x) * (x * x);
    case RoughnessDomain::Smoothness: return ((1 - x) * (1 - x)) * ((1 - x) * (1 - x));
    case RoughnessDomain::Projected: return x / (1 + x);
    }
    return x;
}

double fromAlpha2(RoughnessDomain domain, double alpha2)
{
    const double a = std::max(alpha2, 0.0);
    switch (domain) {
    case RoughnessDomain::Alpha2: return alpha2;
    case RoughnessDomain::Alpha: return std::sqrt(a);
    case RoughnessDomain::PerceptualRoughness: return std::sqrt(std::sqrt(a));
    case RoughnessDomain::Smoothness: return 1 - std::sqrt(std::sqrt(a));
    case RoughnessDomain::Projected: return a < 1 ? a / (1 - a) : HUGE_VAL;
    }
    return alpha2;
}

// The upper median (what the fits take of their ratios); empty gives NaN, which no fit accepts.
double upperMedian(std::vector<double> values)
{
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
}

double roundTo(Precision precision, double x)
{
    return precision == Precision::Fp16 ? static_cast<double>(Half(x)) : static_cast<double>(static_cast<float>(x));
}

// ---- the sweep ------------------------------------------------------------------------------------

// The contract's probes: a base sample's derivatives swapped (every filter is symmetric in them),
// rotated (isotropic: one rotation of both vectors in 3D; anisotropic: the pair mixed by a rotation
// of the screen, which keeps dU dU^T + dV dV^T; axis-aligned bounds have no such invariance) and
// doubled (no filter narrows as the normal varies more).
enum class Probe { None, Swapped, Rotated, Doubled };

struct Sample {
    std::vector<float> portInputs;    // what the port reads, in its roughness domain
    std::vector<float> shippedInputs; // the shipped function's arguments (alpha2 domain)
    std::array<double, 2> alpha2{};   // the alpha2 the port's (rounded) roughness stands for, per axis
    std::array<double, 3> du{}, dv{}; // derivatives: dndx, dndy (isotropic) or deltaU, deltaV (xy)
    Probe probe = Probe::None;        // a contract probe of base sample `base`, never fitted
    std::size_t base = 0;

    [[nodiscard]] bool zeroDerivatives() const
    {
        return du == std::array<double, 3>{} && dv == std::array<double, 3>{};
    }
};

// alpha2 from smooth to fully rough; 0 shows a kernel alone, which tells the domains apart.
const std::vector<double> kAlpha2Sweep{0, 1e-6, 1e-4, 1e-3, 0.01, 0.04, 0.1, 0.2, 0.3, 0.5, 0.8, 1};
// Derivative magnitudes per pixel: below, around and beyond where the clamp sets in (k ~ kappa at
// |d| ~ 1), then large ones where only the clamp and the saturate act. fp16's contract stops at 64.
const std::vector<double> kMagnitudes{0, 1e-3, 3e-3, 0.01, 0.03, 0.1, 0.2, 0.35, 0.5, 0.75, 1, 1.5, 2, 4, 16, 64, 1024, 1e6};
// The second derivative's length relative to the first.
const std::vector<double> kRatios{0, 0.5, 1, 2};

// The base samples followed by their contract probes (every base sample with a derivative), each
// the base's inputs with new derivatives rounded to the precision.
std::vector<Sample> withProbes(const DiagnoseOptions& o, std::vector<Sample> samples, double limit)
{
    const std::size_t bases = samples.size();
    const int axes = o.kind == PortKind::Isotropic ? 1 : 2, width = o.kind == PortKind::Isotropic ? 3 : 2;
    auto add = [&](std::size_t b, Probe probe, const std::array<double, 3>& du, const std::array<double, 3>& dv) {
        Sample p = samples[b];
        p.probe = probe;
        p.base = b;
        for (int c = 0; c < 3; ++c) {
            p.du[c] = roundTo(o.precision, du[c]);
            p.dv[c] = roundTo(o.precision, dv[c]);
        }
        for (int c = 0; c < width; ++c) {
            for (auto* inputs : {&p.portInputs, &p.shippedInputs}) {
                (*inputs)[std::size_t(axes + c)] = static_cast<float>(p.du[c]);
                (*inputs)[std::size_t(axes + width + c)] = static_cast<float>(p.dv[c]);
            }
        }
        samples.push_back(std::move(p));
    };
    // An exact rotation of 3-space (rows of 3-4-5 and 12-16-20 triangles, orthonormal in binary
    // to within rounding) and the screen rotation by the angle with cosine 0.6.
    const std::array<std::array<double, 3>, 3> rotation{{{0.36, 0.48, -0.8}, {-0.8, 0.6, 0}, {0.48, 0.64, 0.6}}};
    auto rotated = [&](const std::array<double, 3>& v) {
        std::array<double, 3> r{};
        for (int i = 0; i < 3; ++i) r[i] = rotation[i][0] * v[0] + rotation[i][1] * v[1] + rotation[i][2] * v[2];
        return r;
    };
    for (std::size_t b = 0; b < bases; ++b) {
        const Sample& s = samples[b];
        if (s.zeroDerivatives()) continue;
        const std::array<double, 3> du = s.du, dv = s.dv;
        add(b, Probe::Swapped, dv, du);
        if (o.kind == PortKind::Isotropic) add(b, Probe::Rotated, rotated(du), rotated(dv));
        if (o.kind == PortKind::Anisotropic) {
            add(b, Probe::Rotated, {0.6 * du[0] + 0.8 * dv[0], 0.6 * du[1] + 0.8 * dv[1], 0}, {-0.8 * du[0] + 0.6 * dv[0], -0.8 * du[1] + 0.6 * dv[1], 0});
        }
        double largest = 0;
        for (int c = 0; c < 3; ++c) largest = std::max({largest, std::abs(du[c]), std::abs(dv[c])});
        if (2 * largest <= limit) add(b, Probe::Doubled, {2 * du[0], 2 * du[1], 2 * du[2]}, {2 * dv[0], 2 * dv[1], 2 * dv[2]});
    }
    return samples;
}

std::vector<Sample> makeSweep(const DiagnoseOptions& o, double sigma2, double kappa)
{
    const double limit = o.precision == Precision::Fp16 ? 64.0 : 4.0e18; // the contract's |d| (specaa_body.h banner)
    std::vector<Sample> samples;
    auto finish = [&](Sample& s, int axes) {
        // Port inputs: roughness in its domain, rounded to the precision; the alpha2 it stands for.
        s.portInputs.clear();
        s.shippedInputs.clear();
        for (int a = 0; a < axes; ++a) {
            const double in = roundTo(o.precision, fromAlpha2(o.domainIn, s.alpha2[a]));
            s.portInputs.push_back(static_cast<float>(in));
            s.alpha2[a] = toAlpha2(o.domainIn, in);
            s.shippedInputs.push_back(static_cast<float>(roundTo(o.precision, s.alpha2[a])));
        }
        const int width = o.kind == PortKind::Isotropic ? 3 : 2;
        for (const auto* d : {&s.du, &s.dv}) {
            for (int c = 0; c < width; ++c) {
                s.portInputs.push_back(static_cast<float>((*d)[c]));
                s.shippedInputs.push_back(static_cast<float>((*d)[c]));
            }
        }
        if (o.takesParameters) {
            s.portInputs.push_back(static_cast<float>(roundTo(o.precision, sigma2)));
            if (o.kind != PortKind::Anisotropic) s.portInputs.push_back(static_cast<float>(roundTo(o.precision, kappa)));
        }
        s.shippedInputs.push_back(static_cast<float>(roundTo(o.precision, sigma2)));
        if (o.kind != PortKind::Anisotropic) s.shippedInputs.push_back(static_cast<float>(roundTo(o.precision, kappa)));
        samples.push_back(s);
    };
    if (o.kind == PortKind::Isotropic) {
        // Unit directions away from the axes (3-4-5 and 12-16-20 triangles: exact in binary).
        const std::array<std::array<double, 3>, 6> directions{{{0.6, 0.8, 0},
                                                               {0, 0.6, -0.8},
                                                               {0.48, -0.6, 0.64},
                                                               {-0.36, 0.48, 0.8},
                                                               {1, 0, 0},
                                                               {0, 0, 1}}};
        for (double alpha2 : kAlpha2Sweep) {
            for (double m : kMagnitudes) {
                for (std::size_t i = 0; i < directions.size(); ++i) {
                    for (double ratio : kRatios) {
                        if (m * std::max(ratio, 1.0) > limit || (m == 0 && (ratio != 0 || i != 0)) || (ratio == 0 && i % 2)) continue;
                        Sample s;
                        s.alpha2 = {alpha2, alpha2};
                        for (int c = 0; c < 3; ++c) {
                            s.du[c] = roundTo(o.precision, m * directions[i][c]);
                            s.dv[c] = roundTo(o.precision, m * ratio * directions[(i + 2) % directions.size()][c]);
                        }
                        finish(s, 1);
                    }
                }
            }
        }
        return withProbes(o, std::move(samples), limit);
    }
    const double pi = 3.14159265358979323846;
    for (std::size_t r = 0; r < kAlpha2Sweep.size(); ++r) {
        for (double m : kMagnitudes) {
            for (int k = 0; k < 8; ++k) {
                for (double spread : {pi / 2, pi / 3}) {
                    for (double ratio : kRatios) {
                        if (m * std::max(ratio, 1.0) > limit || (m == 0 && (ratio != 0 || k)) || (ratio == 0 && spread != pi / 2)) continue;
                        Sample s;
                        // Unequal axes (x from the sweep, y five steps on) show swapped axes.
                        s.alpha2 = {kAlpha2Sweep[r], kAlpha2Sweep[(r + 5) % kAlpha2Sweep.size()]};
                        const double theta = k * pi / 8 + 0.1;
                        s.du = {roundTo(o.precision, m * std::cos(theta)), roundTo(o.precision, m * std::sin(theta)), 0};
                        s.dv = {roundTo(o.precision, m * ratio * std::cos(theta + spread)),
                                roundTo(o.precision, m * ratio * std::sin(theta + spread)), 0};
                        finish(s, 2);
                    }
                }
            }
        }
    }
    return withProbes(o, std::move(samples), limit);
}

// ---- hypotheses: the shipped filter and the known ways ports get it wrong, in double -------------

enum class Shape { Correct, FirstTwice, SecondTwice, SwappedAxes, Transposed, MissingAbs };

// What the kernel is a function of (isotropic ports): the shipped quadratic, c (|dndx|^2 + |dndy|^2);
// a power law c m^p of the sum or of the larger of the two squared lengths; linear in the length,
// c sqrt(|dndx|^2 + |dndy|^2); or linear in the largest component of max(|dndx|, |dndy|).
enum class KernelForm { Quadratic, PowerOfSum, PowerOfLarger, Length, ComponentMax };

struct Hypothesis {
    RoughnessDomain domain = RoughnessDomain::Alpha2; // where the kernel is added
    double coefficient = 0;                           // the kernel's factor on |d|^2
    std::string coefficientWords;                     // empty: the shipped one
    std::optional<double> clamp;                      // on the kernel (or on the sum)
    std::string clampWords;                           // empty: the shipped one
    bool clampOnSum = false;
    bool saturate = true;
    Shape shape = Shape::Correct;
    KernelForm form = KernelForm::Quadratic;
    double exponent = 1;                              // a power law's p
    std::string formWords;                            // empty: the quadratic kernel
    bool maxCombine = false;                          // max(roughness, kernel) in the domain, not the sum
    std::optional<double> floor;                      // a minimum roughness in the domain (fitted)
    bool floorOnInput = false;                        // raised before the kernel is added, or the result after

    [[nodiscard]] int deviations() const
    {
        return (domain != RoughnessDomain::Alpha2) + !coefficientWords.empty() + !clampWords.empty() + clampOnSum + (shape != Shape::Correct) +
               (form != KernelForm::Quadratic) + (form == KernelForm::PowerOfLarger) + maxCombine + floor.has_value();
    }
};

double addKernel(const Hypothesis& h, double alpha2, double kernel, bool saturate)
{
    double x = fromAlpha2(h.domain, alpha2);
    if (h.floor && h.floorOnInput) x = std::max(x, *h.floor);
    // The clamp bounds the kernel's size (a subtracted kernel's too).
    if (h.clamp && !h.clampOnSum) kernel = kernel < 0 ? -std::min(-kernel, *h.clamp) : std::min(kernel, *h.clamp);
    double sum = h.maxCombine ? std::max(x, kernel) : x + kernel;
    if (h.clamp && h.clampOnSum) sum = std::min(sum, *h.clamp);
    if (saturate) sum = std::clamp(sum, 0.0, 1.0);
    if (h.floor && !h.floorOnInput) sum = std::max(sum, *h.floor);
    return toAlpha2(h.domain, sum);
}

double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The kernel before its coefficient: q (the shipped |dndx|^2 + |dndy|^2, or a shape's version of it)
// for the quadratic form, else the form's measure of the sample's derivatives.
double kernelMeasure(KernelForm form, double exponent, double q, const Sample& s)
{
    switch (form) {
    case KernelForm::Quadratic: return q;
    case KernelForm::PowerOfSum: return std::pow(dot3(s.du, s.du) + dot3(s.dv, s.dv), exponent);
    case KernelForm::PowerOfLarger: return std::pow(std::max(dot3(s.du, s.du), dot3(s.dv, s.dv)), exponent);
    case KernelForm::Length: return std::sqrt(dot3(s.du, s.du) + dot3(s.dv, s.dv));
    case KernelForm::ComponentMax: {
        double m = 0;
        for (int c = 0; c < 3; ++c) m = std::max({m, std::abs(s.du[c]), std::abs(s.dv[c])});
        return m;
    }
    }
    return q;
}

// The prediction in alpha2: 1 value (isotropic), 2 (axis-aligned) or 3 (xx, xy, yy).
std::array<double, 3> predict(PortKind kind, const Hypothesis& h, const Sample& s)
{
    const auto& du = s.du;
    const auto& dv = s.dv;
    if (kind == PortKind::Isotropic) {
        const double q = h.shape == Shape::FirstTwice ? 2 * dot3(du, du) : h.shape == Shape::SecondTwice ? 2 * dot3(dv, dv) : dot3(du, du) + dot3(dv, dv);
        return {addKernel(h, s.alpha2[0], h.coefficient * kernelMeasure(h.form, h.exponent, q, s), h.saturate), 0, 0};
    }
    if (kind == PortKind::AxisAligned) {
        std::array<double, 2> r{std::abs(du[0]) + std::abs(dv[0]), std::abs(du[1]) + std::abs(dv[1])};
        if (h.shape == Shape::SwappedAxes) std::swap(r[0], r[1]);
        if (h.shape == Shape::Transposed) r = {std::abs(du[0]) + std::abs(du[1]), std::abs(dv[0]) + std::abs(dv[1])};
        if (h.shape == Shape::MissingAbs) r = {du[0] + dv[0], du[1] + dv[1]};
        // The bound's form: quadratic (shipped), a power law of its square, or linear in it.
        auto measure = [&](double bound) {
            return h.form == KernelForm::PowerOfSum ? std::pow(bound * bound, h.exponent) : h.form == KernelForm::Length ? std::abs(bound) : bound * bound;
        };
        return {addKernel(h, s.alpha2[0], h.coefficient * measure(r[0]), h.saturate), addKernel(h, s.alpha2[1], h.coefficient * measure(r[1]), h.saturate), 0};
    }
    std::array<double, 3> m{du[0] * du[0] + dv[0] * dv[0], du[0] * du[1] + dv[0] * dv[1], du[1] * du[1] + dv[1] * dv[1]};
    if (h.shape == Shape::Transposed) m = {du[0] * du[0] + du[1] * du[1], du[0] * dv[0] + du[1] * dv[1], dv[0] * dv[0] + dv[1] * dv[1]};
    if (h.shape == Shape::SwappedAxes) std::swap(m[0], m[2]);
    if (h.domain == RoughnessDomain::Projected) {
        // The kernel added to P = A (I - A)^-1 and A' = P' (I + P')^-1 (the stable form, Tokuyoshi and
        // Kaplanyan 2021); alpha2 1 stands for a P too large to change.
        auto projected = [](double a) { return a < 1 ? a / (1 - a) : 1e150; };
        const double p = projected(s.alpha2[0]) + h.coefficient * m[0], q = h.coefficient * m[1], r = projected(s.alpha2[1]) + h.coefficient * m[2];
        const double det = (1 + p) * (1 + r) - q * q;
        return {(p + p * r - q * q) / det, q / det, (r + p * r - q * q) / det};
    }
    return {s.alpha2[0] + h.coefficient * m[0], h.coefficient * m[1], s.alpha2[1] + h.coefficient * m[2]};
}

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
Tolerance toleranceOf(Precision precision)
{
    return precision == Precision::Fp16 ? Tolerance{0x1p-5, 0x1p-12} : Tolerance{0x1p-12, 0x1p-100};
}

struct PortOutput {
    std::array<double, 3> alpha2{}; // the port's output in alpha2 (xx, xy, yy for a matrix)
    bool finite = true;
    bool negative = false;
};

// Relative to the prediction, or to the input roughness where that is larger: a kernel subtracted
// from the roughness cancels, and the port's rounding error is the input's size, not the result's.
bool explains(PortKind kind, const std::array<double, 3>& predicted, const PortOutput& y, const Tolerance& t, const Sample& s)
{
    if (kind == PortKind::Anisotropic) {
        const double scale = std::max(std::abs(predicted[0]), std::abs(predicted[2]));
        for (int e = 0; e < 3; ++e) {
            if (std::abs(y.alpha2[e] - predicted[e]) > t.relative * scale + t.floor) return false;
        }
        return true;
    }
    const int n = kind == PortKind::Isotropic ? 1 : 2;
    for (int e = 0; e < n; ++e) {
        if (std::abs(y.alpha2[e] - predicted[e]) > t.relative * std::max(std::abs(predicted[e]), s.alpha2[e]) + t.floor) return false;
    }
    return true;
}

std::string number(double x)
{
    if (std::isnan(x)) return "NaN";
    if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
    std::ostringstream s;
    s << std::setprecision(4) << x;
    return s.str();
}

struct Candidates {
    std::vector<Hypothesis> all;
    Hypothesis shipped;
};

// Kernels engines ship that are not quadratic in |d| (isotropic ports): each form's constants fitted
// from the smooth (alpha2 = 0) inputs in each domain, where the output is the kernel itself whether
// it is added or combined by max, from the unsaturated outputs (a power law by least squares in
// log-log, a linear one by the median ratio); then each fit added, combined by max, with and without
// the saturate, and with no clamp on the kernel.
void addOtherKernelForms(PortKind kind, const std::vector<Sample>& samples, const std::vector<PortOutput>& outputs, const Hypothesis& shipped,
                         std::vector<Hypothesis>& all)
{
    // Axis-aligned ports: the same forms of each axis's bound b = |deltaU.x| + |deltaV.x| (a power
    // law of b^2, linear in b), fitted on the x axis.
    const bool axis = kind == PortKind::AxisAligned;
    const char* measureNames[] = {"", axis ? "(|deltaU.x| + |deltaV.x|)^2 per axis" : "|dndx|^2 + |dndy|^2", "max(|dndx|^2, |dndy|^2)", "", ""};
    auto measureOf = [&](KernelForm form, const Sample& s) {
        if (!axis) return kernelMeasure(form, 1, 0, s);
        const double bound = std::abs(s.du[0]) + std::abs(s.dv[0]);
        return form == KernelForm::Length ? bound : bound * bound;
    };
    // Linear before the power laws: a power law at exponent 1/2 is the linear form, named as such.
    const std::vector<KernelForm> forms = axis ? std::vector<KernelForm>{KernelForm::Length, KernelForm::PowerOfSum}
                                               : std::vector<KernelForm>{KernelForm::Length, KernelForm::ComponentMax, KernelForm::PowerOfSum, KernelForm::PowerOfLarger};
    for (RoughnessDomain domain : {RoughnessDomain::Alpha2, RoughnessDomain::Alpha, RoughnessDomain::PerceptualRoughness}) {
        // A floor: the output where the roughness is 0 and nothing varies, if it is above 0.
        std::optional<double> floor;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const Sample& s = samples[i];
            if (s.probe == Probe::None && s.zeroDerivatives() && s.alpha2[0] == 0 && outputs[i].finite) {
                const double f = fromAlpha2(domain, outputs[i].alpha2[0]);
                if (f > 1e-4 && f < 0.5) floor = f;
            }
        }
        // The shipped kernel with a floor on its input or its result.
        if (floor) {
            for (bool onInput : {false, true}) {
                Hypothesis h = shipped;
                h.domain = domain;
                h.floor = floor;
                h.floorOnInput = onInput;
                all.push_back(h);
            }
        }
        // Each form fitted from the smoothest inputs: the kernel is the output less the input there
        // (alpha2 0, or with a floor on the input the floor itself), from unsaturated outputs.
        for (KernelForm form : forms) {
            for (bool floorOnInput : floor ? std::vector<bool>{false, true} : std::vector<bool>{false}) {
                std::vector<std::pair<double, double>> points; // (measure at exponent 1, kernel)
                for (std::size_t i = 0; i < samples.size(); ++i) {
                    const Sample& s = samples[i];
                    if (s.probe != Probe::None || !outputs[i].finite || s.alpha2[0] != 0 || s.zeroDerivatives()) continue;
                    const double out = fromAlpha2(domain, outputs[i].alpha2[0]);
                    const double kernel = floorOnInput ? out - *floor : out;
                    const double measure = measureOf(form, s);
                    if (floor && !floorOnInput && out <= *floor * (1 + 1e-3)) continue; // raised to the floor: no kernel shows
                    if (kernel > 0 && out < 0.999 && measure > 0 && std::isfinite(kernel)) points.emplace_back(measure, kernel);
                }
                if (points.size() < 3) continue;
                double coefficient = 0, exponent = 1;
                if (form == KernelForm::PowerOfSum || form == KernelForm::PowerOfLarger) {
                    double sx = 0, sy = 0, sxx = 0, sxy = 0;
                    for (const auto& [m, k] : points) {
                        const double x = std::log(m), y = std::log(k);
                        sx += x, sy += y, sxx += x * x, sxy += x * y;
                    }
                    const double n = double(points.size()), denominator = n * sxx - sx * sx;
                    if (!(std::abs(denominator) > 0)) continue;
                    exponent = (n * sxy - sx * sy) / denominator;
                    coefficient = std::exp((sy - exponent * sx) / n);
                } else {
                    std::vector<double> ratios;
                    for (const auto& [m, k] : points) ratios.push_back(k / m);
                    coefficient = upperMedian(std::move(ratios));
                }
                if (!std::isfinite(coefficient) || !(coefficient > 0) || !std::isfinite(exponent) || !(exponent > 0)) continue;
                std::string words;
                if (form == KernelForm::PowerOfSum || form == KernelForm::PowerOfLarger) {
                    words = "power law: k = " + number(coefficient) + " m^" + number(exponent) + " of m = " + measureNames[int(form)] +
                            (axis ? " (fitted), not quadratic" : " (fitted), not sigma2 (|dndx|^2 + |dndy|^2)");
                } else if (form == KernelForm::Length) {
                    words = axis ? "linear in the bound: k = " + number(coefficient) + " (|deltaU.x| + |deltaV.x|) per axis (fitted), not quadratic"
                                 : "linear in |d|: k = " + number(coefficient) + " sqrt(|dndx|^2 + |dndy|^2) (fitted), not quadratic";
                } else {
                    words = "linear in the largest derivative component: k = " + number(coefficient) +
                            " max over x, y, z of max(|dndx|, |dndy|) (fitted), not quadratic in |d| (and not invariant under rotation)";
                }
                for (bool maxCombine : {false, true}) {
                    for (bool saturate : {true, false}) {
                        for (bool floored : floor ? std::vector<bool>{false, true} : std::vector<bool>{false}) {
                            if (floorOnInput && !floored) continue;
                            Hypothesis h;
                            h.domain = domain;
                            h.coefficient = coefficient;
                            h.form = form;
                            h.exponent = exponent;
                            h.formWords = words;
                            h.maxCombine = maxCombine;
                            h.saturate = saturate;
                            h.clampWords = "missing clamp: no clamp on the kernel, which grows with the derivatives until alpha2 saturates at 1";
                            if (floored) {
                                h.floor = floor;
                                h.floorOnInput = floorOnInput;
                            }
                            all.push_back(std::move(h));
                        }
                    }
                }
            }
        }
    }
}

Candidates makeCandidates(const DiagnoseOptions& o, double sigma2, double kappa, const std::vector<Sample>& samples,
                          const std::vector<PortOutput>& outputs)
{
    const bool iso = o.kind == PortKind::Isotropic;
    const bool aniso = o.kind == PortKind::Anisotropic;
    const double shippedCoefficient = iso ? sigma2 : 2 * sigma2;
    const std::string kernelName = iso ? "the average kernel (sigma2 (|dndx|^2 + |dndy|^2))" : "the shipped kernel (2 sigma2 |d|^2)";
    struct Tagged {
        double value;
        std::string words;
    };
    std::vector<Tagged> coefficients{{shippedCoefficient, ""},
                                     {2 * shippedCoefficient, "2x " + kernelName + (iso ? ": the sum-of-eigenvalues kernel, a factor 2 (min(2 * variance, ...)) on top of sigma2" : "")},
                                     {0.5 * shippedCoefficient, "1/2 " + kernelName},
                                     {4 * shippedCoefficient, "4x " + kernelName},
                                     {0.25 * shippedCoefficient, "1/4 " + kernelName},
                                     {0, "no kernel: the roughness comes back unchanged, whatever the derivatives"},
                                     {-shippedCoefficient, "negative kernel: " + kernelName + " is subtracted (a sign error), so the lobe narrows as the normal varies"}};
    std::vector<std::optional<double>> clampValues;
    std::vector<std::string> clampWords;
    if (!aniso) {
        clampValues = {kappa, kappa * kappa, std::sqrt(kappa), 2 * kappa, 0.5 * kappa, std::nullopt};
        clampWords = {"",
                      "threshold squared: the kernel is clamped at kappa^2 = " + number(kappa * kappa) + ", not at kappa = " + number(kappa) +
                          " (a threshold on alpha is squared once; kappa is already the clamp on alpha2)",
                      "threshold not squared: the kernel is clamped at sqrt(kappa) = " + number(std::sqrt(kappa)) + ", not at kappa = " +
                          number(kappa) + " (a threshold on alpha used as the clamp on alpha2 without squaring it)",
                      "misplaced clamp: the kernel is clamped at 2 kappa = " + number(2 * kappa) + " (the clamp applied before the factor 2)",
                      "misplaced clamp: the kernel is clamped at kappa/2 = " + number(0.5 * kappa),
                      "missing clamp: no clamp on the kernel, which grows with the derivatives until alpha2 saturates at 1"};
    } else {
        clampValues = {std::nullopt};
        clampWords = {""};
    }
    // Coefficient and clamp as fitted from the smooth (alpha2 = 0) samples, per domain, for ports
    // whose constants are none of the above.
    std::vector<Tagged> fittedCoefficients;
    std::vector<Tagged> fittedClamps;
    for (RoughnessDomain domain : {RoughnessDomain::Alpha2, RoughnessDomain::Alpha, RoughnessDomain::PerceptualRoughness}) {
        if (aniso && domain != RoughnessDomain::Alpha2) continue;
        std::vector<std::pair<double, double>> kernelByQuantity; // (|d|^2 quantity, added kernel)
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const Sample& s = samples[i];
            if (s.probe != Probe::None || !outputs[i].finite || (!aniso && s.alpha2[0] != 0)) continue; // the x axis alone for axis-aligned ports
            const double q = iso ? dot3(s.du, s.du) + dot3(s.dv, s.dv)
                                 : aniso ? (s.du[0] * s.du[0] + s.dv[0] * s.dv[0] + s.du[1] * s.du[1] + s.dv[1] * s.dv[1])
                                         : std::pow(std::abs(s.du[0]) + std::abs(s.dv[0]), 2);
            const double added = aniso ? outputs[i].alpha2[0] + outputs[i].alpha2[2] - s.alpha2[0] - s.alpha2[1]
                                       : fromAlpha2(domain, outputs[i].alpha2[0]);
            if (q > 0) kernelByQuantity.emplace_back(q, added);
        }
        if (kernelByQuantity.size() < 3) continue;
        std::sort(kernelByQuantity.begin(), kernelByQuantity.end());
        std::vector<double> ratios;
        for (std::size_t i = 0; i < std::max<std::size_t>(3, kernelByQuantity.size() / 5); ++i) {
            ratios.push_back(kernelByQuantity[i].second / kernelByQuantity[i].first);
        }
        const double fitted = upperMedian(std::move(ratios));
        if (std::isfinite(fitted) && fitted > 0) fittedCoefficients.push_back({fitted, "coefficient " + number(fitted) + " on |d|^2 where the shipped filter has " + number(shippedCoefficient)});
        const double plateau = kernelByQuantity.back().second;
        if (!aniso && std::isfinite(plateau) && plateau > 0 && plateau < 0.999) {
            fittedClamps.push_back({plateau, "clamp: the kernel is clamped at " + number(plateau) + ", not at kappa = " + number(kappa)});
        }
    }
    for (const Tagged& t : fittedCoefficients) {
        if (std::none_of(coefficients.begin(), coefficients.end(), [&](const Tagged& c) { return std::abs(c.value - t.value) <= 1e-3 * t.value; })) {
            coefficients.push_back(t);
        }
    }
    for (const Tagged& t : fittedClamps) {
        if (std::none_of(clampValues.begin(), clampValues.end(), [&](const std::optional<double>& c) { return c && std::abs(*c - t.value) <= 1e-3 * *c; })) {
            clampValues.push_back(t.value);
            clampWords.push_back(t.words);
        }
    }

    Candidates result;
    result.shipped.coefficient = shippedCoefficient;
    result.shipped.clamp = aniso ? std::nullopt : std::optional<double>(kappa);
    result.shipped.saturate = !aniso;
    const std::vector<RoughnessDomain> domains =
        aniso ? std::vector<RoughnessDomain>{RoughnessDomain::Alpha2, RoughnessDomain::Projected}
              : std::vector<RoughnessDomain>{RoughnessDomain::Alpha2, RoughnessDomain::Alpha, RoughnessDomain::PerceptualRoughness, RoughnessDomain::Projected};
    const std::vector<Shape> shapes = iso ? std::vector<Shape>{Shape::Correct, Shape::FirstTwice, Shape::SecondTwice}
                                          : aniso ? std::vector<Shape>{Shape::Correct, Shape::SwappedAxes, Shape::Transposed}
                                                  : std::vector<Shape>{Shape::Correct, Shape::SwappedAxes, Shape::Transposed, Shape::MissingAbs};
    for (RoughnessDomain domain : domains) {
        for (const Tagged& c : coefficients) {
            for (std::size_t k = 0; k < clampValues.size(); ++k) {
                for (bool onSum : {false, true}) {
                    if (onSum && (!clampValues[k] || !clampWords[k].empty())) continue; // a sum clamp at kappa only
                    for (bool saturate : {true, false}) {
                        if (aniso && saturate) continue;
                        for (Shape shape : shapes) {
                            Hypothesis h;
                            h.domain = domain;
                            h.coefficient = c.value;
                            h.coefficientWords = c.words;
                            h.clamp = clampValues[k];
                            h.clampWords = clampWords[k];
                            h.clampOnSum = onSum;
                            h.saturate = saturate;
                            h.shape = shape;
                            result.all.push_back(std::move(h));
                        }
                    }
                }
            }
        }
    }
    if (!aniso) addOtherKernelForms(o.kind, samples, outputs, result.shipped, result.all);
    return result;
}

std::vector<std::string> deviationWords(PortKind kind, const Hypothesis& h, bool shippedSaturates, RoughnessDomain portDomain)
{
    std::vector<std::string> words;
    if (h.domain == RoughnessDomain::Alpha) {
        words.push_back(h.maxCombine ? "[domain] kernel taken in alpha (GGX roughness), not in alpha2: alpha' = max(alpha, k)"
                                     : "[domain] kernel added to alpha (GGX roughness), not to alpha2: alpha' = alpha + k, so alpha2' = (sqrt(alpha2) + k)^2");
    }
    if (h.domain == RoughnessDomain::Projected) {
        words.push_back(kind == PortKind::Anisotropic
                            ? std::string("[domain] kernel added in projected space, P' = P + K with P = A (I - A)^-1 and A' = P' (I + P')^-1 (the stable "
                                          "form of Tokuyoshi and Kaplanyan 2021: specaaFilterAnisotropicStable's, not specaaFilterAnisotropic's)")
                            : std::string("[domain] kernel added in projected space, p' = p + k with p = alpha2 / (1 - alpha2) (the stable form of "
                                          "Tokuyoshi and Kaplanyan 2021)") +
                                  (h.saturate ? ", and the saturate on p: alpha2' never exceeds 1/2" : ""));
    }
    if (h.domain == RoughnessDomain::PerceptualRoughness) {
        words.push_back(h.maxCombine ? "[domain] kernel taken in perceptual roughness, not in alpha2: r' = max(r, k)"
                                     : "[domain] kernel added to perceptual roughness, not to alpha2: r' = r + k, so alpha2' = (alpha2^(1/4) + k)^4");
    }
    if (h.floor) {
        words.push_back("[floor] a minimum roughness: " + std::string(domainName(h.domain)) + " raised to at least " + number(*h.floor) +
                        (h.floorOnInput ? " before the kernel is added" : " after the kernel") + " (fitted), where a filter returns its input");
    }
    if (h.maxCombine) words.push_back("[combine] combined by max(roughness, kernel) in that domain, not added to it");
    if (!h.formWords.empty()) {
        std::string form = h.formWords;
        // max() commutes with the domains' monotone conversions: the same law in the port's own roughness.
        const bool power = h.form == KernelForm::PowerOfSum || h.form == KernelForm::PowerOfLarger;
        if (power && h.maxCombine && h.domain == RoughnessDomain::Alpha2 && (portDomain == RoughnessDomain::Alpha || portDomain == RoughnessDomain::PerceptualRoughness)) {
            const double root = portDomain == RoughnessDomain::Alpha ? 0.5 : 0.25;
            form += "; in the port's " + std::string(domainName(portDomain)) + ": k = " + number(std::pow(h.coefficient, root)) + " m^" + number(h.exponent * root);
        }
        words.push_back("[kernel] " + form);
    }
    if (h.form == KernelForm::PowerOfLarger) words.push_back("[derivatives] the larger of |dndx|^2 and |dndy|^2, not their sum");
    if (!h.coefficientWords.empty()) words.push_back("[coefficient] " + h.coefficientWords);
    if (!h.clampWords.empty()) words.push_back("[clamp] " + h.clampWords);
    if (h.clampOnSum) {
        words.push_back("[clamp] misplaced clamp: kappa clamps alpha2 + kernel instead of the kernel alone, so rough materials lose "
                        "roughness (alpha2 above kappa comes out as kappa)");
    }
    if (shippedSaturates && !h.saturate) words.push_back("[clamp] missing saturate: the result is not clamped to [0, 1] and leaves it");
    if (h.shape == Shape::FirstTwice) words.push_back("[derivatives] only dndx is used (|dndx|^2 twice); dndy is ignored");
    if (h.shape == Shape::SecondTwice) words.push_back("[derivatives] only dndy is used (|dndy|^2 twice); dndx is ignored");
    if (h.shape == Shape::SwappedAxes) {
        words.push_back("[derivatives] swapped axes: x is widened by the y components of deltaU and deltaV and y by the x components");
    }
    if (h.shape == Shape::MissingAbs) {
        words.push_back("[derivatives] missing abs(): the bounds are deltaU + deltaV per axis, not |deltaU| + |deltaV|, so derivatives of "
                        "opposite signs cancel and the kernel vanishes where the normal varies most across the pixel");
    }
    if (h.shape == Shape::Transposed) {
        words.push_back(kind == PortKind::Anisotropic
                            ? "[derivatives] transposed delta matrix: the kernel is D D^T (dot products of deltaU and deltaV) instead of "
                              "D^T D = dU dU^T + dV dV^T (HLSL's mul(transpose(delta), delta) with delta = {deltaU, deltaV}, "
                              "ported to GLSL's column-major mat2)"
                            : "[derivatives] transposed delta matrix: x is widened by |deltaU.x| + |deltaU.y| and y by deltaV, "
                              "instead of x by |deltaU.x| + |deltaV.x|");
    }
    return words;
}

// ---- the port's wrapper ---------------------------------------------------------------------------

std::string readPortFile(const std::filesystem::path& path)
{
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throw Error("cannot read " + quoteBounded(path.string(), 200) + ": no such file");
    if (!std::filesystem::is_regular_file(path, error)) throw Error("cannot read " + quoteBounded(path.string(), 200) + ": not a file");
    if (std::filesystem::file_size(path, error) > (std::uintmax_t{1} << 20)) throw Error(quoteBounded(path.string(), 200) + " is over 1 MiB: not a shader function");
    std::ifstream file(path, std::ios::binary);
    std::ostringstream text;
    text << file.rdbuf();
    if (!file && !file.eof()) throw Error("cannot read " + quoteBounded(path.string(), 200));
    return text.str();
}

// The FunctionSpec of the port's signature: what the wrapper generator needs (name, arguments,
// result). It has no model: diagnose compares it with the shipped function instead.
FunctionSpec portSpec(const DiagnoseOptions& o)
{
    FunctionSpec spec;
    spec.name = o.entry;
    if (o.kind == PortKind::NormalMap) {
        spec.args = {{"roughness", 1, Domain::UnitInterval}, {"averageNormalLength", 1, Domain::UnitInterval}};
        spec.resultWidth = 1;
        return spec;
    }
    if (o.kind == PortKind::Isotropic) {
        spec.args = {{"roughness", 1, Domain::UnitInterval}, {"dndx", 3, Domain::Derivative}, {"dndy", 3, Domain::Derivative}};
        spec.resultWidth = 1;
    } else {
        spec.args = {{"roughnessXY", 2, Domain::UnitInterval}, {"deltaU", 2, Domain::Derivative}, {"deltaV", 2, Domain::Derivative}};
        spec.resultWidth = o.kind == PortKind::AxisAligned ? 2 : 4;
        spec.resultIsMatrix = o.kind == PortKind::Anisotropic;
    }
    if (o.takesParameters) {
        spec.args.push_back({"sigma2", 1, Domain::Sigma2});
        if (o.kind != PortKind::Anisotropic) spec.args.push_back({"kappa", 1, Domain::Kappa});
    }
    return spec;
}

std::string signatureText(const DiagnoseOptions& o)
{
    const FunctionSpec spec = portSpec(o);
    std::string text = shaderTypeName(o.language, o.precision, spec.resultWidth, spec.resultIsMatrix) + " " + o.entry + "(";
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        text += (i ? ", " : "") + shaderTypeName(o.language, o.precision, spec.args[i].width) + " " + spec.args[i].name;
    }
    return text + ")";
}

// The wrapper the conformance run generates for the port's signature, with the port's file pasted
// after the shipped header's include (so the port may call specaa* helpers).
std::string withPort(const std::string& wrapper, const std::string& portText, Language language)
{
    const std::string include = language == Language::Glsl ? "#include \"specaa.glsl\"\n" : "#include \"specaa.hlsl\"\n";
    const std::size_t at = wrapper.find(include);
    if (at == std::string::npos) throw Error("internal: the wrapper has no header include");
    const std::size_t after = at + include.size();
    // A GLSL file's own #version line is the wrapper's to set: it becomes a comment (same line count).
    // Plain scans, not std::regex: libstdc++'s regex recurses per character and a long run of
    // blanks (the file may be 1 MiB) would overflow the stack.
    std::string text;
    text.reserve(portText.size() + 64);
    for (std::size_t lineStart = 0; lineStart < portText.size();) {
        std::size_t lineEnd = portText.find('\n', lineStart);
        if (lineEnd == std::string::npos) lineEnd = portText.size();
        std::size_t i = lineStart;
        while (i < lineEnd && (portText[i] == ' ' || portText[i] == '\t')) ++i;
        std::size_t j = i < lineEnd && portText[i] == '#' ? i + 1 : lineEnd;
        while (j < lineEnd && (portText[j] == ' ' || portText[j] == '\t')) ++j;
        const bool versionLine = language == Language::Glsl && j < lineEnd && portText.compare(j, 7, "version") == 0;
        if (versionLine) text += "// ";
        text.append(portText, lineStart, lineEnd - lineStart);
        if (lineEnd < portText.size()) text += '\n';
        lineStart = lineEnd + 1;
    }
    return wrapper.substr(0, after) + "#line 1\n" + text + "\n#line 100000\n" + wrapper.substr(after);
}

// Line numbers the compiler gives past the port's own lines (the wrapper after it starts at 100000)
// are its end: "NAME:100001:" becomes "NAME:<last line + 1> (end of file):".
std::string mapWrapperLines(std::string message, const std::string& portText)
{
    const std::size_t lines = static_cast<std::size_t>(std::count(portText.begin(), portText.end(), '\n')) + 1;
    for (std::size_t at = message.find(":1000"); at != std::string::npos; at = message.find(":1000", at + 1)) {
        std::size_t end = at + 1;
        while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
        if (end - at - 1 != 6 || end >= message.size() || message[end] != ':') continue;
        const std::string replacement = ":" + std::to_string(lines + 1) + " (end of file)";
        message.replace(at, end - at, replacement);
        at += replacement.size() - 1;
    }
    return message;
}

// The entry must not be a name the wrapper itself declares (its locals and buffers: a port called
// `invocation` would be shadowed, not called) or one the language reserves (gl_ in GLSL, and a
// leading __ in both): said as such, not as a signature mismatch.
void refuseReservedEntry(const DiagnoseOptions& o, const FunctionSpec& spec)
{
    const std::string shown = quoteBounded(o.entry);
    if (o.entry.rfind("gl_", 0) == 0 && o.language == Language::Glsl) throw Error(shown + ": names beginning gl_ are reserved in GLSL: rename the function");
    if (o.entry.rfind("__", 0) == 0) throw Error(shown + ": names beginning with two underscores are reserved: rename the function");
    FunctionSpec placeholder = spec;
    placeholder.name = "specaaDiagnosePortEntry";
    const std::string wrapper = computeWrapperSource(placeholder, o.language, o.precision);
    const std::string include = o.language == Language::Glsl ? "#include \"specaa.glsl\"\n" : "#include \"specaa.hlsl\"\n";
    const std::string own = wrapper.substr(wrapper.find(include) + include.size());
    auto isWordChar = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = own.find(o.entry); at != std::string::npos; at = own.find(o.entry, at + 1)) {
        const bool starts = at == 0 || (!isWordChar(own[at - 1]) && own[at - 1] != '.'); // not a swizzle or member
        const bool ends = at + o.entry.size() == own.size() || !isWordChar(own[at + o.entry.size()]);
        if (starts && ends) throw Error(shown + " is a name the harness's wrapper uses for its own variables: rename the function for the check");
    }
}

// A port takes its inputs as arguments and returns its result: a buffer, image or push constant of
// its own could read or overwrite the wrapper's (set 0, bindings 0 and 1). Its module must hold
// exactly the wrapper's two bindings and no push constants.
// What the port may not do (resources of its own, too much local storage): said as such, not
// rewrapped as a signature mismatch.
struct PortRefused : Error {
    using Error::Error;
};
void refusePortResources(const DiagnoseOptions& o, const std::vector<std::uint32_t>& module)
{
    int bindings = 0;
    bool pushConstant = false;
    std::uint32_t foreignBinding = 0, foreignSet = 0;
    spirv::forEachInstruction(module, [&](const spirv::Instruction& instruction) {
        if (instruction.opcode == spv::OpDecorate && instruction.wordCount >= 4) {
            if (instruction.words[2] == spv::DecorationBinding) {
                ++bindings;
                if (instruction.words[3] > 1) foreignBinding = instruction.words[3];
            }
            if (instruction.words[2] == spv::DecorationDescriptorSet && instruction.words[3] != 0) foreignSet = instruction.words[3];
        }
        if (instruction.opcode == spv::OpVariable && instruction.wordCount >= 4 && instruction.words[3] == spv::StorageClassPushConstant) {
            pushConstant = true;
        }
    });
    if (bindings > 2 || foreignBinding || foreignSet || pushConstant) {
        throw PortRefused(quoteBounded(o.file.string(), 200) + " declares resources of its own (" +
                            (pushConstant ? std::string("push constants") : std::to_string(bindings - 2) + " more binding(s)") +
                            "): a filter port takes its inputs as arguments and binds nothing, or it could change the harness's buffers");
    }
}

// The most scalars a port may hold in function-local or private arrays: a filter needs a handful,
// and a driver's compiler was measured past 120 s and 3.3 GB on a 4,000,000-element local array
// (lavapipe, LLVM 15), so a large one is refused before the device sees it.
constexpr std::uint64_t kMaxPortLocalScalars = std::uint64_t{1} << 16;

void refuseLargeLocalStorage(const DiagnoseOptions& o, const std::vector<std::uint32_t>& module)
{
    std::map<std::uint32_t, std::uint64_t> constants, scalars; // id -> value; type id -> scalars it holds
    std::map<std::uint32_t, std::uint32_t> pointee;            // pointer type id -> pointee type id
    std::uint64_t total = 0;
    auto scalarsOf = [&](std::uint32_t type) { const auto found = scalars.find(type); return found == scalars.end() ? std::uint64_t{1} : found->second; };
    spirv::forEachInstruction(module, [&](const spirv::Instruction& in) {
        const std::uint32_t* w = in.words;
        switch (in.opcode) {
        case spv::OpConstant:
            if (in.wordCount >= 4) constants[w[2]] = w[3];
            break;
        case spv::OpTypeVector:
        case spv::OpTypeMatrix:
            if (in.wordCount >= 4) scalars[w[1]] = scalarsOf(w[2]) * w[3];
            break;
        case spv::OpTypeArray:
            if (in.wordCount >= 4) scalars[w[1]] = std::min(scalarsOf(w[2]) * (constants.count(w[3]) ? constants[w[3]] : 1), std::uint64_t{1} << 40);
            break;
        case spv::OpTypeStruct: {
            std::uint64_t sum = 0;
            for (std::uint32_t k = 2; k < in.wordCount; ++k) sum = std::min(sum + scalarsOf(w[k]), std::uint64_t{1} << 40);
            scalars[w[1]] = sum;
            break;
        }
        case spv::OpTypePointer:
            if (in.wordCount >= 4) pointee[w[1]] = w[3];
            break;
        case spv::OpVariable:
            if (in.wordCount >= 4 && (w[3] == spv::StorageClassFunction || w[3] == spv::StorageClassPrivate || w[3] == spv::StorageClassWorkgroup)) {
                total = std::min(total + scalarsOf(pointee[w[1]]), std::uint64_t{1} << 40);
            }
            break;
        default: break;
        }
    });
    if (total > kMaxPortLocalScalars) {
        throw PortRefused(quoteBounded(o.file.string(), 200) + " holds " + std::to_string(total) + " scalars of local storage (more than " +
                    std::to_string(kMaxPortLocalScalars) + "): a filter port needs a handful, and a driver may not finish compiling such a shader");
    }
}

// The port's pipeline and dispatch run under a deadline: a loop without end (or a compile that
// does not finish) on a CPU driver never returns, and on a GPU ends in a lost device. Past it the
// process says so in one line and exits 2 (a device call cannot be abandoned from another thread).
constexpr std::chrono::seconds kPortDeadline{60};

class Deadline {
public:
    Deadline(const DiagnoseOptions& o, std::size_t inputs)
        : message_(quoteBounded(o.file.string(), 200) + ": the device did not finish compiling and running " + quoteBounded(o.entry) + " on " +
                   std::to_string(inputs) + " inputs within " + std::to_string(kPortDeadline.count()) +
                   " s (a loop without end, or a shader its compiler cannot finish)"),
          thread_([this] { watch(); })
    {
    }
    Deadline(const Deadline&) = delete;
    Deadline& operator=(const Deadline&) = delete;
    ~Deadline()
    {
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            done_ = true;
        }
        wake_.notify_one();
        thread_.join();
    }

private:
    void watch()
    {
        std::unique_lock<std::mutex> lock(mutex_);
        if (wake_.wait_for(lock, kPortDeadline, [this] { return done_; })) return;
        std::cerr << "specaa: error: " << message_ << std::endl;
        std::_Exit(2);
    }
    std::string message_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool done_ = false;
    std::thread thread_;
};

// Throws one line for a file that does not compile, lacks the entry, or has another signature.
std::vector<std::uint32_t> compilePort(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::string& portText)
{
    const FunctionSpec spec = portSpec(o);
    const std::string wrapper = computeWrapperSource(spec, o.language, o.precision);
    ShaderSource source;
    source.language = o.language;
    source.stage = Stage::Compute;
    source.name = o.file.filename().string();
    source.includeDirs = {o.file.parent_path().empty() ? std::filesystem::path(".") : o.file.parent_path()};
    source.enable16BitTypes = o.precision == Precision::Fp16;
    // First the file on its own (an empty entry point after it): its own errors come first.
    const std::string mainMarker = o.language == Language::Glsl ? "layout(local_size_x" : "[[vk::binding(0, 0)]]";
    const std::size_t mainAt = wrapper.find(mainMarker);
    if (mainAt == std::string::npos) throw Error("internal: the wrapper has no entry point");
    source.text = withPort(wrapper.substr(0, mainAt), portText, o.language) +
                  (o.language == Language::Glsl ? "layout(local_size_x = 1) in;\nvoid main() {}\n" : "[numthreads(1, 1, 1)]\nvoid main() {}\n");
    try {
        (void)recipe.compile(source);
    } catch (const Error& e) {
        throw Error(quoteBounded(o.file.string(), 200) + " does not compile: " + boundedLine(mapWrapperLines(e.what(), portText), 400));
    }
    auto isWordChar = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    // The entry as a whole word followed by blanks and "(" (a call or a definition).
    auto namesEntry = [&] {
        for (std::size_t at = portText.find(o.entry); at != std::string::npos; at = portText.find(o.entry, at + 1)) {
            if (at > 0 && isWordChar(portText[at - 1])) continue;
            std::size_t k = at + o.entry.size();
            while (k < portText.size() && std::isspace(static_cast<unsigned char>(portText[k]))) ++k;
            if (k < portText.size() && portText[k] == '(') return true;
        }
        return false;
    };
    if (o.entry.empty() || !std::all_of(o.entry.begin(), o.entry.end(), isWordChar) || !namesEntry()) {
        throw Error("no function " + quoteBounded(o.entry) + " in " + quoteBounded(o.file.string(), 200));
    }
    refuseReservedEntry(o, spec);
    source.text = withPort(wrapper, portText, o.language);
    try {
        std::vector<std::uint32_t> module = recipe.compile(source);
        refusePortResources(o, module);
        refuseLargeLocalStorage(o, module);
        return module;
    } catch (const PortRefused&) {
        throw;
    } catch (const Error& e) {
        // The wrapper's own line numbers mean nothing to the user: keep the compiler's words only.
        std::string reason = e.what();
        const std::string prefix = "shader compile error: ";
        if (reason.compare(0, prefix.size(), prefix) == 0) {
            // "shader compile error: NAME:LINE: message" -> "message"
            const std::size_t colon = reason.find(':', prefix.size());
            std::size_t digits = colon == std::string::npos ? colon : colon + 1;
            while (digits != std::string::npos && digits < reason.size() && std::isdigit(static_cast<unsigned char>(reason[digits]))) ++digits;
            if (colon != std::string::npos && digits > colon + 1 && reason.compare(digits, 2, ": ") == 0) reason.erase(0, digits + 2);
        }
        throw Error(quoteBounded(o.entry) + " does not have the signature of " + (o.kind == PortKind::NormalMap ? "a " : "an ") +
                    std::string(kindName(o.kind)) + " port, " + signatureText(o) + " (" + boundedLine(reason, 300) + ")");
    }
}

const char* shippedName(PortKind kind)
{
    return kind == PortKind::Isotropic ? "specaaFilterIsotropic" : kind == PortKind::AxisAligned ? "specaaFilterAxisAligned" : "specaaFilterAnisotropic";
}

// One input as a user reads it: the roughness in the port's domain and the derivatives.
std::string describeInput(const DiagnoseOptions& o, const Sample& s)
{
    std::ostringstream t;
    const char* in = domainName(o.domainIn);
    if (o.kind == PortKind::Isotropic) {
        t << in << " " << number(s.portInputs[0]) << ", |dndx| " << number(std::sqrt(dot3(s.du, s.du))) << ", |dndy| "
          << number(std::sqrt(dot3(s.dv, s.dv)));
    } else {
        t << in << " (" << number(s.portInputs[0]) << ", " << number(s.portInputs[1]) << "), deltaU (" << number(s.du[0]) << ", "
          << number(s.du[1]) << "), deltaV (" << number(s.dv[0]) << ", " << number(s.dv[1]) << ")";
    }
    return t.str();
}

std::string describeValues(const DiagnoseOptions& o, const float* values)
{
    if (o.kind == PortKind::Isotropic) return number(values[0]);
    if (o.kind == PortKind::AxisAligned) return "(" + number(values[0]) + ", " + number(values[1]) + ")";
    return "[" + number(values[0]) + " " + number(values[1]) + "; " + number(values[2]) + " " + number(values[3]) + "]";
}

// Whether two outputs agree within the tolerance (relative to the larger, plus the floor); a
// matrix compares entries against its larger diagonal entry.
bool sameOutput(PortKind kind, const PortOutput& a, const PortOutput& b, const Tolerance& t, double inputScale = 0)
{
    const int n = kind == PortKind::Isotropic ? 1 : kind == PortKind::AxisAligned ? 2 : 3;
    const double matrixScale = std::max({std::abs(a.alpha2[0]), std::abs(a.alpha2[2]), std::abs(b.alpha2[0]), std::abs(b.alpha2[2])});
    for (int e = 0; e < n; ++e) {
        // A result that cancels below its input keeps the input's rounding: the scale is at least the input's.
        const double scale = std::max(kind == PortKind::Anisotropic ? matrixScale : std::max(std::abs(a.alpha2[e]), std::abs(b.alpha2[e])), inputScale);
        if (std::abs(a.alpha2[e] - b.alpha2[e]) > t.relative * scale + t.floor) return false;
    }
    return true;
}

// The port's output is its input (per axis; a matrix: the input's diagonal, no off-diagonal term).
bool unchanged(PortKind kind, const Sample& s, const PortOutput& y, const Tolerance& t)
{
    PortOutput input;
    input.alpha2 = kind == PortKind::Isotropic ? std::array<double, 3>{s.alpha2[0], 0, 0}
                   : kind == PortKind::AxisAligned ? std::array<double, 3>{s.alpha2[0], s.alpha2[1], 0}
                                                   : std::array<double, 3>{s.alpha2[0], 0, s.alpha2[1]};
    return sameOutput(kind, input, y, t);
}

// Every output component at alpha2 1 (the saturate), within the tolerance.
bool saturated(PortKind kind, const PortOutput& y, const Tolerance& t)
{
    const int n = kind == PortKind::Isotropic ? 1 : 2;
    for (int e = 0; e < n; ++e) {
        if (y.alpha2[e] < 1 - t.relative - t.floor) return false;
    }
    return true;
}

// The output is below the input roughness: per axis, and for a matrix A' - diag(alpha2) not
// positive semidefinite (a negative diagonal entry or determinant beyond the tolerance).
bool belowInput(PortKind kind, const Sample& s, const PortOutput& y, const Tolerance& t)
{
    if (kind == PortKind::Anisotropic) {
        const double scale = std::max({std::abs(y.alpha2[0]), std::abs(y.alpha2[2]), s.alpha2[0], s.alpha2[1]});
        const double slack = t.relative * scale + t.floor;
        const double xx = y.alpha2[0] - s.alpha2[0], yy = y.alpha2[2] - s.alpha2[1], xy = y.alpha2[1];
        return xx < -slack || yy < -slack || xx * yy - xy * xy < -slack * scale;
    }
    const int n = kind == PortKind::Isotropic ? 1 : 2;
    for (int e = 0; e < n; ++e) {
        if (y.alpha2[e] < s.alpha2[e] - (t.relative * s.alpha2[e] + t.floor)) return true;
    }
    return false;
}

// The contract every filter of the kind keeps, whatever its constants; each broken clause is one
// [contract] line with the count and the first input that shows it.
// A probe is judged only where the shipped filter itself keeps the clause on the same inputs
// (`shipped`, its device outputs in alpha2): at extreme derivatives a rank-one kernel makes the stable
// forms ill-conditioned in fp32, and the probes' own rounding then moves any faithful port.
std::vector<std::string> contractViolations(const DiagnoseOptions& o, const std::vector<Sample>& samples, const std::vector<PortOutput>& outputs,
                                            const std::vector<PortOutput>& shipped, const Tolerance& t)
{
    struct Clause {
        explicit Clause(std::string text) : words(std::move(text)) {}
        std::string words;
        std::size_t count = 0, of = 0;
        std::string example;
    };
    const char* pair = o.kind == PortKind::Isotropic ? "dndx and dndy" : "deltaU and deltaV";
    Clause identity{"changes the roughness where both derivatives are zero (a filter returns its input there: a floor, a bias or a cap is not a kernel)"};
    Clause widens{"returns less than its input roughness (a filter only widens the lobe: a cap, a clamp on the sum or a sign error narrows it)"};
    Clause symmetric{std::string("is not symmetric in ") + pair + " (swapping them changes the output; the pixel's two axes are alike)"};
    Clause rotation{o.kind == PortKind::Isotropic ? "is not invariant under rotating both derivative vectors (an isotropic kernel depends on their lengths only)"
                                                  : "is not invariant under rotating the screen axes (mixing deltaU and deltaV by a rotation keeps dU dU^T + dV dV^T)"};
    Clause monotone{"is not monotone in the derivatives: doubling them lowers the output (a wider spread of normals never narrows the lobe)"};
    auto record = [&](Clause& c, bool violated, const std::string& example) {
        ++c.of;
        if (!violated) return;
        if (c.count++ == 0) c.example = example;
    };
    auto values = [&](const PortOutput& y) {
        if (o.kind == PortKind::Isotropic) return "alpha2 " + number(y.alpha2[0]);
        if (o.kind == PortKind::AxisAligned) return "alpha2 (" + number(y.alpha2[0]) + ", " + number(y.alpha2[1]) + ")";
        return "alpha2 [" + number(y.alpha2[0]) + " " + number(y.alpha2[1]) + "; " + number(y.alpha2[1]) + " " + number(y.alpha2[2]) + "]";
    };
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        const PortOutput& y = outputs[i];
        if (!y.finite) continue; // said as [nan-inf]
        if (s.probe == Probe::None) {
            if (s.zeroDerivatives()) record(identity, !unchanged(o.kind, s, y, t), describeInput(o, s) + ": yours " + values(y));
            record(widens, belowInput(o.kind, s, y, t), describeInput(o, s) + ": yours " + values(y));
            continue;
        }
        const PortOutput& base = outputs[s.base];
        if (!base.finite) continue;
        const std::string example = describeInput(o, samples[s.base]) + ": yours " + values(base) + "; ";
        const double inputScale = std::max(s.alpha2[0], s.alpha2[1]);
        const bool shippedKeepsIt = s.probe == Probe::Doubled || sameOutput(o.kind, shipped[s.base], shipped[i], t, inputScale);
        if (!shippedKeepsIt) continue;
        if (s.probe == Probe::Swapped) record(symmetric, !sameOutput(o.kind, base, y, t, inputScale), example + "swapped, " + values(y));
        if (s.probe == Probe::Rotated) record(rotation, !sameOutput(o.kind, base, y, t, inputScale), example + "rotated, " + values(y));
        if (s.probe == Probe::Doubled) {
            // Lower than the base's output beyond the tolerance, in any component (a matrix: its trace).
            bool lower = false;
            if (o.kind == PortKind::Anisotropic) {
                const double a = base.alpha2[0] + base.alpha2[2], b = y.alpha2[0] + y.alpha2[2];
                lower = b < a - (t.relative * std::abs(a) + t.floor);
            } else {
                for (int e = 0; e < (o.kind == PortKind::Isotropic ? 1 : 2); ++e) {
                    lower = lower || y.alpha2[e] < base.alpha2[e] - (t.relative * std::abs(base.alpha2[e]) + t.floor);
                }
            }
            record(monotone, lower, example + "doubled, " + values(y));
        }
    }
    std::vector<std::string> words;
    for (const Clause* c : {&identity, &widens, &symmetric, &rotation, &monotone}) {
        if (c->count) {
            words.push_back("[contract] " + c->words + ": on " + std::to_string(c->count) + " of " + std::to_string(c->of) + " inputs, e.g. " + c->example);
        }
    }
    return words;
}

// A port explained by the shipped shape with only its coefficient and clamp changed (the kernel in
// alpha2, the saturate kept) is the shipped filter at other constants: the sigma2 and kappa at
// which it matches, and the command that confirms it. Empty otherwise, or where they fall outside
// the filters' contract.
std::vector<std::string> matchingConstants(const DiagnoseOptions& o, const Hypothesis& h, const Hypothesis& shipped)
{
    if (h.shape != Shape::Correct || h.domain != RoughnessDomain::Alpha2 || h.clampOnSum || h.saturate != shipped.saturate || h.form != KernelForm::Quadratic ||
        h.maxCombine || h.floor) {
        return {};
    }
    if (h.coefficientWords.empty() && h.clampWords.empty()) return {};
    const double matchingSigma2 = o.kind == PortKind::Isotropic ? h.coefficient : h.coefficient / 2;
    const std::optional<double> matchingKappa = h.clamp;
    if (!(matchingSigma2 >= 1.0 / 256 && matchingSigma2 <= 1)) return {};
    if (o.kind != PortKind::Anisotropic && !(matchingKappa && *matchingKappa > 0 && *matchingKappa <= 1)) return {};
    std::string constants = "--sigma2 " + number(matchingSigma2);
    if (o.kind != PortKind::Anisotropic) constants += " --kappa " + number(*matchingKappa);
    const char* kind = kindName(o.kind);
    std::string command = "specaa diagnose " + o.file.string() + " --entry " + o.entry + " --kind " + kind + " " + constants;
    if (o.domainIn != RoughnessDomain::Alpha2) command += std::string(" --roughness-in ") + (o.domainIn == RoughnessDomain::Alpha ? "alpha" : o.domainIn == RoughnessDomain::Smoothness ? "smoothness" : "perceptual-roughness");
    if (o.domainOut != RoughnessDomain::Alpha2) command += std::string(" --roughness-out ") + (o.domainOut == RoughnessDomain::Alpha ? "alpha" : o.domainOut == RoughnessDomain::Smoothness ? "smoothness" : "perceptual-roughness");
    if (o.precision == Precision::Fp16) command += " --precision fp16";
    return {"it is " + std::string(shippedName(o.kind)) + " at " + constants + ": confirm with `" + command + "`"};
}

// Every verdict line's tag is one of the catalogue's (diagnose/classes.cpp): a new class is added
// there, with its meaning and its fixture, or the run stops here.
void requireCatalogued(const std::vector<std::string>& words)
{
    for (const std::string& w : words) {
        const std::size_t end = w.find(']');
        if (w.empty() || w.front() != '[' || end == std::string::npos || !isDeviationTag(w.substr(1, end - 1))) {
            throw Error("internal: a verdict line without a catalogued tag: " + boundedLine(w, 120));
        }
    }
}

// ---- normal-map ports ------------------------------------------------------------------------------
// A map term on the filtered normal's length r, R NAME(R roughness, T averageNormalLength), against
// saturate(alpha2 + specaaNormalMapVarianceAlpha2(r)) (specaaFilterIsotropicNormalMapped with no
// derivatives). The hypotheses: the vMF term 2 (1 - r^2) / (r (3 - r^2)) or Toksvig's (1 - r) / r
// (equal to it to first order in 1 - r at twice its constant), either at the shipped constant, a
// half, a quarter, twice or the fitted one; added in alpha2, alpha or perceptual roughness;
// clamped at kappa, kappa^2, the fitted plateau or not at all (the shipped term is not clamped:
// kappa bounds only the geometric kernel); with or without the saturate.

enum class MapTerm { VonMisesFisher, Toksvig };

struct MapHypothesis {
    RoughnessDomain domain = RoughnessDomain::Alpha2;
    MapTerm term = MapTerm::VonMisesFisher;
    double constant = 2;                 // the shipped vMF term is 2 (1 - r^2) / (r (3 - r^2))
    std::optional<double> clamp;
    std::string clampWords;
    bool saturate = true;

    [[nodiscard]] int deviations() const
    {
        return (domain != RoughnessDomain::Alpha2) + (term != MapTerm::VonMisesFisher) + (std::abs(constant - 2) > 1e-9) + clamp.has_value() + !saturate;
    }
};

// The term's shape at r, the length floored at 1/2 as the shipped function floors it, 0 at r >= 1.
double mapShape(MapTerm term, double r)
{
    if (!(r < 1)) return 0;
    const double length = std::max(r, 0.5);
    return term == MapTerm::VonMisesFisher ? (1 - length * length) / (length * (3 - length * length)) : (1 - length) / length;
}

double predictMap(const MapHypothesis& h, double alpha2, double r)
{
    double term = h.constant * mapShape(h.term, r);
    if (h.clamp) term = std::min(term, *h.clamp);
    double sum = fromAlpha2(h.domain, alpha2) + term;
    if (h.saturate) sum = std::clamp(sum, 0.0, 1.0);
    return toAlpha2(h.domain, sum);
}

std::vector<std::string> mapDeviationWords(const MapHypothesis& h)
{
    std::vector<std::string> words;
    if (h.domain == RoughnessDomain::Alpha) words.push_back("[domain] map term added to alpha (GGX roughness), not to alpha2");
    if (h.domain == RoughnessDomain::PerceptualRoughness) words.push_back("[domain] map term added to perceptual roughness, not to alpha2");
    if (h.term == MapTerm::Toksvig) {
        words.push_back("[term] Toksvig's (1 - r) / r, not the vMF fit (1 - r^2) / (r (3 - r^2)) (equal to first order in 1 - r at twice the constant)");
    }
    // The constant against the shipped term's (2 on the vMF shape; on Toksvig's, 2 is its first-order equal).
    const double ratio = h.constant / 2;
    if (std::abs(ratio - 1) > 1e-9) {
        const char* named = std::abs(ratio - 0.25) < 1e-9 ? " (a quarter)" : std::abs(ratio - 0.5) < 1e-9 ? " (a half)" : std::abs(ratio - 2) < 1e-9 ? " (twice)" : "";
        words.push_back("[constant] the term's constant is " + number(h.constant) + ", " + number(ratio) + " times the shipped " + "2" + named);
    }
    if (h.clamp) words.push_back("[clamp] " + h.clampWords + " (the shipped map term is not clamped: kappa bounds only the geometric kernel)");
    if (!h.saturate) words.push_back("[clamp] missing saturate: the result is not clamped to [0, 1] and leaves it");
    return words;
}

int runNormalMapDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::vector<std::uint32_t>& portSpirv, double sigma2, double kappa,
                         std::ostream& out)
{
    const FunctionSpec* shipped = findFunction("specaaFilterIsotropicNormalMapped");
    if (!shipped) throw Error("internal: no specaaFilterIsotropicNormalMapped");
    VulkanContext context({o.run.device, o.run.validation});
    if (o.precision == Precision::Fp16 && !context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16");
    // The sweep: alpha2 from smooth to rough, r from above 1 (rounding of a flat map) through the
    // shipped floor of 1/2 to 0, the lengths a mip chain holds.
    const std::vector<double> lengths{1.02, 1, 0.9999, 0.999, 0.995, 0.99, 0.98, 0.95, 0.9, 0.85, 0.8, 0.7, 0.6, 0.5, 0.4, 0.25, 0};
    struct MapSample {
        double alpha2, r;
        float roughnessIn, rIn;
    };
    std::vector<MapSample> samples;
    std::vector<float> portInputs, shippedInputs;
    for (double a : kAlpha2Sweep) {
        for (double r : lengths) {
            const double in = roundTo(o.precision, fromAlpha2(o.domainIn, a));
            const double length = roundTo(o.precision, r);
            MapSample m{toAlpha2(o.domainIn, in), length, static_cast<float>(in), static_cast<float>(length)};
            samples.push_back(m);
            portInputs.insert(portInputs.end(), {m.roughnessIn, m.rIn});
            shippedInputs.insert(shippedInputs.end(), {static_cast<float>(roundTo(o.precision, m.alpha2)), 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, m.rIn,
                                                       static_cast<float>(sigma2), static_cast<float>(kappa)});
        }
    }
    std::vector<float> portOutputs;
    {
        const Deadline deadline(o, samples.size());
        portOutputs = evaluateSpirvOnDevice(context, portSpirv, 2, 1, portInputs);
    }
    const std::vector<float> shippedOutputs = evaluateOnDevice(context, *shipped, o.language, o.precision, recipe, shippedInputs);
    context.device().waitIdle();
    const std::vector<std::string> messages = context.validationMessages();

    const Tolerance t = toleranceOf(o.precision);
    const FloatFormat& format = formatOf(o.precision);
    std::vector<double> outAlpha2(samples.size()), model(samples.size());
    std::vector<char> finite(samples.size(), 1);
    double portUlp = 0, shippedUlp = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const float y = portOutputs[i];
        finite[i] = std::isfinite(y);
        outAlpha2[i] = toAlpha2(o.domainOut, y);
        double in[10] = {samples[i].alpha2, 0, 0, 0, 0, 0, 0, samples[i].r, sigma2, kappa}, ideal[4] = {};
        shipped->evaluateDouble(in, ideal);
        model[i] = ideal[0];
        const double expected = fromAlpha2(o.domainOut, ideal[0]);
        if (finite[i]) portUlp = std::max(portUlp, std::abs(y - expected) / format.ulp(std::abs(expected)));
        double shippedIn[10] = {double(shippedInputs[10 * i]), 0, 0, 0, 0, 0, 0, double(shippedInputs[10 * i + 7]), sigma2, kappa}, shippedIdeal[4] = {};
        shipped->evaluateDouble(shippedIn, shippedIdeal);
        if (std::isfinite(shippedOutputs[i])) shippedUlp = std::max(shippedUlp, std::abs(shippedOutputs[i] - shippedIdeal[0]) / format.ulp(std::abs(shippedIdeal[0])));
    }
    auto close = [&](double a, double b, double scale) { return std::abs(a - b) <= t.relative * scale + t.floor; };
    auto describe = [&](std::size_t i) {
        return std::string(domainName(o.domainIn)) + " " + number(samples[i].roughnessIn) + ", r " + number(samples[i].rIn);
    };

    out << "specaa diagnose: " << o.file.filename().string() << " " << o.entry << " (normal-map, " << domainName(o.domainIn) << " -> " << domainName(o.domainOut)
        << ", " << languageName(o.language) << " " << precisionName(o.precision) << ") against saturate(alpha2 + specaaNormalMapVarianceAlpha2(r)) on "
        << context.info().name << ", " << samples.size() << " inputs\n";

    std::vector<std::string> words;
    std::size_t nonFinite = std::count(finite.begin(), finite.end(), 0);
    if (nonFinite) words.push_back("[nan-inf] NaN or Inf outputs on " + std::to_string(nonFinite) + " of " + std::to_string(samples.size()) + " inputs");
    // The contract: a flat map (r >= 1) leaves the roughness alone; the term never narrows; a shorter
    // average normal (more spread) never lowers the output.
    struct Clause {
        explicit Clause(const char* text) : words(text) {}
        const char* words;
        std::size_t count = 0;
        std::string example;
    };
    Clause flat{"changes the roughness where the map is flat (r >= 1: a map term is 0 there)"};
    Clause widens{"returns less than its input roughness (a map term only widens the lobe)"};
    Clause monotone{"is not monotone in r: a shorter average normal (more spread) lowers the output"};
    auto record = [](Clause& c, bool violated, const std::string& example) {
        if (violated && c.count++ == 0) c.example = example;
    };
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (!finite[i]) continue;
        const double a = samples[i].alpha2;
        const std::string example = describe(i) + ": yours alpha2 " + number(outAlpha2[i]);
        if (samples[i].r >= 1) record(flat, !close(outAlpha2[i], a, a), example);
        record(widens, outAlpha2[i] < a - (t.relative * a + t.floor), example);
        if (i > 0 && samples[i - 1].alpha2 == a && samples[i].r < samples[i - 1].r && finite[i - 1]) {
            record(monotone, outAlpha2[i] < outAlpha2[i - 1] - (t.relative * outAlpha2[i - 1] + t.floor),
                   example + "; at r " + number(samples[i - 1].rIn) + ", alpha2 " + number(outAlpha2[i - 1]));
        }
    }
    for (const Clause* c : {&flat, &widens, &monotone}) {
        if (c->count) words.push_back(std::string("[contract] ") + c->words + ": on " + std::to_string(c->count) + " inputs, e.g. " + c->example);
    }

    // The hypotheses, with constants and a plateau fitted per domain and shape from the smooth
    // (alpha2 = 0) inputs with 1/2 <= r < 1 and an unsaturated output.
    std::vector<MapHypothesis> hypotheses;
    for (RoughnessDomain domain : {RoughnessDomain::Alpha2, RoughnessDomain::Alpha, RoughnessDomain::PerceptualRoughness}) {
        for (MapTerm term : {MapTerm::VonMisesFisher, MapTerm::Toksvig}) {
            std::vector<double> ratios;
            double plateau = 0;
            for (std::size_t i = 0; i < samples.size(); ++i) {
                if (!finite[i] || samples[i].alpha2 != 0 || samples[i].r >= 1 || samples[i].r < 0.5) continue;
                const double value = fromAlpha2(domain, outAlpha2[i]);
                plateau = std::max(plateau, value);
                if (value < 0.999 && mapShape(term, samples[i].r) > 0) ratios.push_back(value / mapShape(term, samples[i].r));
            }
            std::vector<double> constants{2, 1, 0.5, 4};
            const double fitted = upperMedian(std::move(ratios));
            if (std::isfinite(fitted) && fitted > 0) constants.push_back(fitted);
            std::vector<std::pair<std::optional<double>, std::string>> clamps{{std::nullopt, ""},
                                                                              {kappa, "the term is clamped at kappa = " + number(kappa)},
                                                                              {kappa * kappa, "the term is clamped at kappa^2 = " + number(kappa * kappa)}};
            if (plateau > 0 && plateau < 0.999) clamps.push_back({plateau, "the term is clamped at " + number(plateau) + " (fitted)"});
            for (double constant : constants) {
                for (const auto& [clamp, clampWords] : clamps) {
                    for (bool saturate : {true, false}) {
                        MapHypothesis h;
                        h.domain = domain;
                        h.term = term;
                        h.constant = constant;
                        h.clamp = clamp;
                        h.clampWords = clampWords;
                        h.saturate = saturate;
                        hypotheses.push_back(h);
                    }
                }
            }
        }
    }
    const std::size_t finiteCount = samples.size() - nonFinite;
    const MapHypothesis* best = nullptr;
    std::size_t bestExplained = 0;
    for (const MapHypothesis& h : hypotheses) {
        std::size_t explained = 0;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const double predicted = predictMap(h, samples[i].alpha2, samples[i].r);
            if (finite[i] && close(outAlpha2[i], predicted, std::max(std::abs(predicted), samples[i].alpha2))) ++explained;
        }
        if (!best || explained > bestExplained || (explained == bestExplained && h.deviations() < best->deviations())) {
            best = &h;
            bestExplained = explained;
        }
    }
    const std::vector<std::string> bugs = mapDeviationWords(*best);
    if (bestExplained == finiteCount) {
        words.insert(words.end(), bugs.begin(), bugs.end());
    } else {
        words.push_back("[unexplained] no known map term explains every output: the closest explains " + std::to_string(bestExplained) + " of " +
                        std::to_string(finiteCount));
    }
    if (!messages.empty()) words.push_back("[validation] " + std::to_string(messages.size()) + " validation messages, the first: " + boundedLine(messages.front(), 300));
    if (words.empty()) {
        out << "matches within " << static_cast<long long>(std::ceil(portUlp)) << " ulp of the double-precision model (the shipped function on this device: "
            << static_cast<long long>(std::ceil(shippedUlp)) << " ulp)\n";
        return kExitPassed;
    }
    requireCatalogued(words);
    out << "deviates from saturate(alpha2 + specaaNormalMapVarianceAlpha2(r)):\n";
    for (const std::string& w : words) out << "  " << w << "\n";
    if (bestExplained != finiteCount) {
        for (const std::string& c : bugs.empty() ? std::vector<std::string>{"the shipped term"} : bugs) {
            out << "    closest: " << (c.front() == '[' ? c.substr(c.find("] ") + 2) : c) << "\n";
        }
    }
    // The inputs that show it: the largest departures from the shipped term, one per roughness.
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto departure = [&](std::size_t i) { return finite[i] ? std::abs(outAlpha2[i] - model[i]) / (std::abs(model[i]) + t.floor) : HUGE_VAL; };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return departure(a) > departure(b); });
    out << "shown by:\n";
    std::vector<double> shownRoughness;
    for (std::size_t i : order) {
        if (shownRoughness.size() == 4 || departure(i) <= t.relative) break;
        if (std::find(shownRoughness.begin(), shownRoughness.end(), samples[i].alpha2) != shownRoughness.end()) continue;
        shownRoughness.push_back(samples[i].alpha2);
        out << "  " << describe(i) << ": shipped " << number(fromAlpha2(o.domainOut, model[i])) << ", yours " << number(portOutputs[i]) << "\n";
    }
    return kExitFailed;
}

} // namespace

int runDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, std::ostream& out)
{
    const double sigma2 = o.sigma2.value_or(model::kDefaultSigma2);
    const double kappa = o.kappa.value_or(model::kDefaultKappa);
    if (!(sigma2 >= 1.0 / 256 && sigma2 <= 1)) throw Error("--sigma2 must lie in [1/256, 1] (the filters' contract), not " + number(sigma2));
    if (!(kappa > 0 && kappa <= 1)) throw Error("--kappa must lie in (0, 1], not " + number(kappa));
    if (o.kind == PortKind::Anisotropic && (o.domainIn != RoughnessDomain::Alpha2 || o.domainOut != RoughnessDomain::Alpha2)) {
        throw Error("an anisotropic port takes and returns alpha2 (its result is a matrix in alpha2): --roughness-in and --roughness-out alpha2");
    }
    if (o.kind == PortKind::NormalMap && o.takesParameters) throw Error("--parameters is for the derivative kinds: a normal-map port takes (roughness, averageNormalLength)");
    const std::string portText = readPortFile(o.file);
    const std::vector<std::uint32_t> portSpirv = compilePort(o, recipe, portText);
    if (o.kind == PortKind::NormalMap) return runNormalMapDiagnose(o, recipe, portSpirv, sigma2, kappa, out);
    const FunctionSpec* shipped = findFunction(shippedName(o.kind));
    if (!shipped) throw Error("internal: no shipped function for the kind");

    VulkanContext context({o.run.device, o.run.validation});
    if (o.precision == Precision::Fp16 && !context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16");
    const std::vector<Sample> samples = makeSweep(o, sigma2, kappa);
    const FunctionSpec port = portSpec(o);
    const std::size_t width = static_cast<std::size_t>(port.resultWidth);
    std::vector<float> portInputs, shippedInputs;
    for (const Sample& s : samples) {
        portInputs.insert(portInputs.end(), s.portInputs.begin(), s.portInputs.end());
        shippedInputs.insert(shippedInputs.end(), s.shippedInputs.begin(), s.shippedInputs.end());
    }
    std::vector<float> portOutputs;
    {
        const Deadline deadline(o, samples.size());
        portOutputs = evaluateSpirvOnDevice(context, portSpirv, static_cast<std::size_t>(port.inputStride()), width, portInputs);
    }
    const std::vector<float> shippedOutputs = evaluateOnDevice(context, *shipped, o.language, o.precision, recipe, shippedInputs);
    context.device().waitIdle();
    const std::vector<std::string> messages = context.validationMessages();

    // The port's outputs in alpha2, and the shipped model (double) at the port's inputs.
    const FloatFormat& format = formatOf(o.precision);
    std::vector<PortOutput> outputs(samples.size());
    std::vector<std::array<double, 4>> model(samples.size());
    double portUlp = 0, shippedUlp = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        const float* y = portOutputs.data() + i * width;
        PortOutput& p = outputs[i];
        for (std::size_t e = 0; e < width; ++e) p.finite = p.finite && std::isfinite(y[e]);
        if (o.kind == PortKind::Anisotropic) {
            p.alpha2 = {y[0], y[1], y[3]};
            p.finite = p.finite && y[1] == y[2]; // a symmetric matrix, as the shipped one is exactly
        } else {
            for (std::size_t e = 0; e < width; ++e) {
                p.alpha2[e] = toAlpha2(o.domainOut, y[e]);
                p.negative = p.negative || y[e] < 0;
            }
        }
        // The shipped model at the port's own roughness (in alpha2, unrounded) and derivatives.
        std::vector<double> in(s.shippedInputs.begin(), s.shippedInputs.end());
        for (std::size_t a = 0; a < (o.kind == PortKind::Isotropic ? 1u : 2u); ++a) in[a] = s.alpha2[a];
        std::array<double, 4> ideal{};
        shipped->evaluateDouble(in.data(), ideal.data());
        model[i] = ideal;
        // ulp of the port's output against the model in the port's output domain (a matrix: in
        // ulp of its largest diagonal entry); the shipped function's against the model at its inputs.
        std::vector<double> shippedIn(s.shippedInputs.begin(), s.shippedInputs.end());
        std::array<double, 4> shippedIdeal{};
        shipped->evaluateDouble(shippedIn.data(), shippedIdeal.data());
        const float* z = shippedOutputs.data() + i * width;
        for (std::size_t e = 0; e < width; ++e) {
            const bool matrix = o.kind == PortKind::Anisotropic;
            const double expected = matrix ? ideal[e] : fromAlpha2(o.domainOut, ideal[e]);
            const double scale = matrix ? std::max(std::abs(ideal[0]), std::abs(ideal[3])) : std::abs(expected);
            if (p.finite) portUlp = std::max(portUlp, std::abs(y[e] - expected) / format.ulp(scale));
            const double shippedScale = matrix ? std::max(std::abs(shippedIdeal[0]), std::abs(shippedIdeal[3])) : std::abs(shippedIdeal[e]);
            if (std::isfinite(z[e])) shippedUlp = std::max(shippedUlp, std::abs(z[e] - shippedIdeal[e]) / format.ulp(shippedScale));
        }
    }

    const auto bases = static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [](const Sample& s) { return s.probe == Probe::None; }));
    out << "specaa diagnose: " << o.file.filename().string() << " " << o.entry << " ("
        << kindName(o.kind) << ", "
        << domainName(o.domainIn) << " -> " << domainName(o.domainOut) << ", " << languageName(o.language) << " " << precisionName(o.precision)
        << ") against " << shipped->name << " (sigma2 " << number(sigma2) << (o.kind == PortKind::Anisotropic ? "" : ", kappa " + number(kappa))
        << ") on " << context.info().name << ", " << bases << " inputs and " << samples.size() - bases << " contract probes\n";

    const Tolerance tolerance = toleranceOf(o.precision);
    const Candidates candidates = makeCandidates(o, sigma2, kappa, samples, outputs);
    std::vector<std::string> closest; // an unexplained port's nearest hypothesis, in words (not tagged)
    std::size_t finiteCount = 0;
    std::vector<std::size_t> nonFinite, negative;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (samples[i].probe != Probe::None) continue;
        if (!outputs[i].finite) nonFinite.push_back(i);
        else ++finiteCount;
        if (outputs[i].negative) negative.push_back(i);
    }
    std::vector<std::string> words;
    if (!nonFinite.empty()) {
        words.push_back("[nan-inf] NaN or Inf outputs on " + std::to_string(nonFinite.size()) + " of " + std::to_string(finiteCount + nonFinite.size()) +
                        " inputs inside the contract (the shipped filter is finite on all of them)");
    }
    if (!negative.empty()) words.push_back("[range] negative outputs on " + std::to_string(negative.size()) + " inputs");

    // The contract, before any fit: what every filter of this kind does, whatever its constants.
    // The shipped filter's device outputs in alpha2, for the contract's probes.
    std::vector<PortOutput> shippedAlpha2(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const float* z = shippedOutputs.data() + i * width;
        shippedAlpha2[i].alpha2 = o.kind == PortKind::Anisotropic ? std::array<double, 3>{z[0], z[1], z[3]}
                                  : o.kind == PortKind::AxisAligned ? std::array<double, 3>{z[0], z[1], 0}
                                                                    : std::array<double, 3>{z[0], 0, 0};
        for (std::size_t e = 0; e < width; ++e) shippedAlpha2[i].finite = shippedAlpha2[i].finite && std::isfinite(z[e]);
    }
    const std::vector<std::string> contract = contractViolations(o, samples, outputs, shippedAlpha2, tolerance);
    words.insert(words.end(), contract.begin(), contract.end());

    // Inputs whose outputs carry information about the kernel: a derivative, an output that
    // changed and is not saturated at 1 (where every unclamped kernel agrees).
    std::vector<char> informative(samples.size(), 0);
    std::size_t informativeCount = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        if (s.probe != Probe::None || !outputs[i].finite || s.zeroDerivatives()) continue;
        if (unchanged(o.kind, s, outputs[i], tolerance) || (o.kind != PortKind::Anisotropic && saturated(o.kind, outputs[i], tolerance))) continue;
        informative[i] = 1;
        ++informativeCount;
    }
    // A hypothesis is named only if it explains every finite output; among those, the one with the
    // fewest deviations. Failing that, the one that explains the most informative outputs is shown
    // as the closest, never as the deviation.
    const Hypothesis* best = nullptr;
    std::size_t bestExplained = 0, bestInformative = 0;
    int bestDeviations = 0;
    auto deviationsOf = [&](const Hypothesis& h) { return h.deviations() + (h.saturate != candidates.shipped.saturate); };
    // First the hypotheses that explain every finite output, each tried until its first miss (most
    // miss within a few inputs); only when none does are all of them counted in full.
    for (const Hypothesis& h : candidates.all) {
        bool all = true;
        for (std::size_t i = 0; i < samples.size() && all; ++i) {
            if (samples[i].probe != Probe::None || !outputs[i].finite) continue;
            all = explains(o.kind, predict(o.kind, h, samples[i]), outputs[i], tolerance, samples[i]);
        }
        if (all && (!best || deviationsOf(h) < bestDeviations)) {
            best = &h;
            bestExplained = finiteCount;
            bestInformative = informativeCount;
            bestDeviations = deviationsOf(h);
        }
    }
    if (!best) {
        for (const Hypothesis& h : candidates.all) {
            std::size_t explained = 0, explainedInformative = 0;
            for (std::size_t i = 0; i < samples.size(); ++i) {
                if (samples[i].probe != Probe::None || !outputs[i].finite) continue;
                if (explains(o.kind, predict(o.kind, h, samples[i]), outputs[i], tolerance, samples[i])) {
                    ++explained;
                    explainedInformative += informative[i];
                }
            }
            const int deviations = deviationsOf(h);
            const bool better = !best || explainedInformative > bestInformative || (explainedInformative == bestInformative && deviations < bestDeviations);
            if (better) {
                best = &h;
                bestExplained = explained;
                bestInformative = explainedInformative;
                bestDeviations = deviations;
            }
        }
    }
    const bool explainedAll = best && bestExplained == finiteCount;
    std::vector<std::size_t> unexplained;
    std::vector<std::string> matching; // the constants at which a port that differs only in them matches
    if (best) {
        for (std::size_t i = 0; i < samples.size(); ++i) {
            if (samples[i].probe == Probe::None && outputs[i].finite && !explains(o.kind, predict(o.kind, *best, samples[i]), outputs[i], tolerance, samples[i])) {
                unexplained.push_back(i);
            }
        }
        const std::vector<std::string> bugs = deviationWords(o.kind, *best, candidates.shipped.saturate, o.domainOut);
        const bool shippedShape = bugs.empty();
        if (explainedAll) {
            words.insert(words.end(), bugs.begin(), bugs.end());
            matching = matchingConstants(o, *best, candidates.shipped);
        } else if (o.precision == Precision::Fp16 && shippedShape && bestInformative * 2 > informativeCount) {
            // The shipped formula, lost to fp16 arithmetic on some inputs: a precision failure.
            words.push_back("[fp16] fp16 failure: it follows the shipped filter except on " + std::to_string(unexplained.size()) + " of " +
                            std::to_string(finiteCount) + " inputs, where its output is off by more than 2^-5 relative");
        } else {
            words.push_back("[unexplained] no known deviation explains every output: the closest explains " + std::to_string(bestInformative) +
                            " of the " + std::to_string(informativeCount) + " informative inputs (a derivative, a changed and unsaturated output) and " +
                            std::to_string(bestExplained) + " of all " + std::to_string(finiteCount));
            closest = bugs.empty() ? std::vector<std::string>{"the shipped filter"} : bugs;
        }
        if (o.precision == Precision::Fp16 && !nonFinite.empty() && bugs.empty() && explainedAll) {
            words.insert(words.begin(), "[fp16] fp16 failure: NaN or Inf where fp32 arithmetic would be finite");
        }
    }
    if (!messages.empty()) words.push_back("[validation] " + std::to_string(messages.size()) + " validation messages, the first: " + boundedLine(messages.front(), 300));

    if (words.empty()) {
        out << "matches within " << static_cast<long long>(std::ceil(portUlp)) << " ulp of the double-precision model of " << shipped->name
            << " (the shipped function on this device: " << static_cast<long long>(std::ceil(shippedUlp)) << " ulp)\n";
        return kExitPassed;
    }
    requireCatalogued(words);
    out << "deviates from " << shipped->name << ":\n";
    for (const std::string& w : words) out << "  " << w << "\n";
    for (const std::string& c : closest) out << "    closest: " << (c.front() == '[' ? c.substr(c.find("] ") + 2) : c) << "\n";
    for (const std::string& m : matching) out << m << "\n";
    // The inputs that show it: non-finite outputs first, then the largest departures from the
    // shipped model, at most one per roughness, then per derivative magnitude.
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto departure = [&](std::size_t i) {
        if (!outputs[i].finite) return HUGE_VAL;
        const std::array<double, 4>& m = model[i];
        const std::array<double, 3> shippedAlpha2 = o.kind == PortKind::Anisotropic ? std::array<double, 3>{m[0], m[1], m[3]}
                                                                                      : std::array<double, 3>{m[0], m[1], 0};
        double worst = 0;
        const double scale = o.kind == PortKind::Anisotropic ? std::max(std::abs(m[0]), std::abs(m[3])) : 0;
        for (int e = 0; e < 3; ++e) {
            const double denominator = (o.kind == PortKind::Anisotropic ? scale : std::abs(shippedAlpha2[e])) + tolerance.floor;
            worst = std::max(worst, std::abs(outputs[i].alpha2[e] - shippedAlpha2[e]) / denominator);
        }
        // Unexplained inputs (the fp16 failures) come before those every deviation explains.
        if (std::find(unexplained.begin(), unexplained.end(), i) != unexplained.end()) worst += 1e6;
        return worst;
    };
    std::vector<double> departures(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) departures[i] = departure(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return departures[a] > departures[b]; });
    out << "shown by:\n";
    int shown = 0;
    std::vector<float> roughnessShown;
    for (std::size_t i : order) {
        if (shown == 4 || departures[i] <= tolerance.relative) break;
        if (samples[i].probe != Probe::None) continue;
        if (std::find(roughnessShown.begin(), roughnessShown.end(), samples[i].portInputs[0]) != roughnessShown.end()) continue;
        roughnessShown.push_back(samples[i].portInputs[0]);
        std::array<float, 4> shippedValues{};
        for (std::size_t e = 0; e < width; ++e) {
            shippedValues[e] = static_cast<float>(o.kind == PortKind::Anisotropic ? model[i][e] : fromAlpha2(o.domainOut, model[i][e]));
        }
        out << "  " << describeInput(o, samples[i]) << ": shipped " << describeValues(o, shippedValues.data()) << ", yours "
            << describeValues(o, portOutputs.data() + i * width) << "\n";
        ++shown;
    }
    return kExitFailed;
}

Command addDiagnoseCommand(CLI::App& app)
{
    struct State {
        DiagnoseOptions diagnose;
        ShaderOptions shaders;
        std::string language, kind, domainIn = "alpha2", domainOut = "alpha2", precision = "fp32";
        double sigma2 = 0, kappa = 0;
    };
    auto state = std::make_shared<State>();
    CLI::App* command = app.add_subcommand(
        "diagnose",
        "run your port of a specaa filter beside the shipped one and name how it deviates (docs/porting.md). Signatures (GLSL; HLSL "
        "float3/float2/float2x2, fp16 f16vec/half types): isotropic float NAME(float roughness, vec3 dndx, vec3 dndy); axis-aligned "
        "vec2 NAME(vec2 roughnessXY, vec2 deltaU, vec2 deltaV); anisotropic mat2 NAME(vec2 alpha2XY, vec2 deltaU, vec2 deltaV) "
        "returning the alpha2 matrix; with --parameters each ends in (float sigma2, float kappa) (anisotropic: sigma2 only); normal-map "
        "float NAME(float roughness, float averageNormalLength), the roughness with a map term on the filtered normal's length added");
    command->add_flag_callback(
               "--classes", [] {
                   std::cout << deviationClassesTable();
                   throw CLI::Success();
               },
               "print the classes of deviation it can name (tag, ports, meaning, fixture) and exit")
        ->trigger_on_parse();
    command->add_option("--device", state->diagnose.run.device, "Vulkan device: index or part of its name (default: the first)")->check(nonEmpty());
    command->add_flag("--validation", state->diagnose.run.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    addShaderOptions(*command, state->shaders);
    command->add_option("file", state->diagnose.file, "the GLSL (.glsl) or HLSL (.hlsl) file holding the function (and what it calls; no main; a #version line is ignored)")
        ->required()
        ->check(nonEmpty());
    command->add_option("--entry", state->diagnose.entry, "the function's name")->required()->check(nonEmpty());
    command->add_option("--kind", state->kind, "isotropic, axis-aligned, anisotropic, or normal-map (a map term on the filtered normal's length)")
        ->required()
        ->check(CLI::IsMember({"isotropic", "axis-aligned", "anisotropic", "normal-map"}));
    const auto domains = CLI::IsMember({"alpha2", "alpha", "perceptual-roughness", "smoothness"});
    command->add_option("--roughness-in", state->domainIn, "the roughness it takes: alpha2 (default), alpha, perceptual-roughness or smoothness (1 - perceptual roughness)")->check(domains);
    command->add_option("--roughness-out", state->domainOut, "the roughness it returns: alpha2 (default), alpha, perceptual-roughness or smoothness")->check(domains);
    command->add_option("--sigma2", state->sigma2, "the pixel-filter variance the port means, in [1/256, 1] (default 1/(2 pi), SPECAA_DEFAULT_SIGMA2)");
    command->add_option("--kappa", state->kappa, "the clamp on the kernel's alpha2 the port means, in (0, 1] (default 0.18)");
    command->add_flag("--parameters", state->diagnose.takesParameters, "the function takes sigma2 and kappa as its last arguments");
    command->add_option("--language", state->language, "glsl or hlsl (default: from the file's extension)")->check(CLI::IsMember({"glsl", "hlsl"}));
    command->add_option("--precision", state->precision, "fp32 (default) or fp16 (the function takes and returns float16_t / half types)")
        ->check(CLI::IsMember({"fp32", "fp16"}));
    return {command, [state, command] {
                DiagnoseOptions& o = state->diagnose;
                if (command->count("--sigma2")) o.sigma2 = state->sigma2;
                if (command->count("--kappa")) o.kappa = state->kappa;
                o.kind = state->kind == "isotropic"      ? PortKind::Isotropic
                         : state->kind == "axis-aligned" ? PortKind::AxisAligned
                         : state->kind == "normal-map"   ? PortKind::NormalMap
                                                         : PortKind::Anisotropic;
                auto domain = [](const std::string& d) {
                    return d == "alpha"                  ? RoughnessDomain::Alpha
                           : d == "perceptual-roughness" ? RoughnessDomain::PerceptualRoughness
                           : d == "smoothness"           ? RoughnessDomain::Smoothness
                                                         : RoughnessDomain::Alpha2;
                };
                o.domainIn = domain(state->domainIn);
                o.domainOut = domain(state->domainOut);
                o.precision = state->precision == "fp16" ? Precision::Fp16 : Precision::Fp32;
                if (!state->language.empty()) {
                    o.language = state->language == "hlsl" ? Language::Hlsl : Language::Glsl;
                } else {
                    const std::string extension = o.file.extension().string();
                    if (extension != ".glsl" && extension != ".hlsl") {
                        throw Error("cannot tell the language of " + quoteBounded(o.file.string(), 200) + " (not .glsl or .hlsl): pass --language");
                    }
                    o.language = extension == ".hlsl" ? Language::Hlsl : Language::Glsl;
                }
                return runDiagnose(o, state->shaders.resolve({o.language}), std::cout);
            }};
}

} // namespace specaa
