#include "diagnose/diagnose.hpp"
#include "diagnose/classes.hpp"
#include "diagnose/normal_map.hpp"
#include "diagnose/port.hpp"
#include "diagnose/support.hpp"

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

using namespace diagnosis;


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

// The exponent p of an anisotropic kernel's size, tr K = c (tr M)^p: 1/2 for the linear form.
double anisotropicExponent(const Hypothesis& h) { return h.form == KernelForm::Length ? 0.5 : h.form == KernelForm::Quadratic ? 1 : h.exponent; }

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
    // The kernel matrix K = c t^(p - 1) M with t = tr M: the shipped quadratic at p = 1, a power law
    // of the kernel's size keeping its shape otherwise (linear in |d| at p = 1/2).
    double scale = h.coefficient;
    if (h.form != KernelForm::Quadratic) {
        const double trace = m[0] + m[2];
        scale = trace > 0 ? h.coefficient * std::pow(trace, anisotropicExponent(h) - 1) : 0;
    }
    const std::array<double, 3> k{scale * m[0], scale * m[1], scale * m[2]};
    if (h.domain == RoughnessDomain::Projected) {
        // The kernel added to P = A (I - A)^-1 and A' = P' (I + P')^-1 (the stable form, Tokuyoshi and
        // Kaplanyan 2021); alpha2 1 stands for a P too large to change.
        auto projected = [](double a) { return a < 1 ? a / (1 - a) : 1e150; };
        const double p = projected(s.alpha2[0]) + k[0], q = k[1], r = projected(s.alpha2[1]) + k[2];
        const double det = (1 + p) * (1 + r) - q * q;
        return {(p + p * r - q * q) / det, q / det, (r + p * r - q * q) / det};
    }
    if (h.maxCombine) return {std::max(s.alpha2[0], k[0]), k[1], std::max(s.alpha2[1], k[2])};
    return {s.alpha2[0] + k[0], k[1], s.alpha2[1] + k[2]};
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


struct Candidates {
    std::vector<Hypothesis> all;
    Hypothesis shipped;
};

// Kernels engines ship that are not quadratic in |d| (isotropic ports): each form's constants fitted
// from the smooth (alpha2 = 0) inputs in each domain, where the output is the kernel itself whether
// it is added or combined by max, from the unsaturated outputs (a power law by least squares in
// log-log, a linear one by the median ratio); then each fit added, combined by max, with and without
// the saturate, and with no clamp on the kernel.
// Anisotropic ports: the same laws on the kernel matrix's size, its shape kept, K = c t^(p - 1) M
// with M = dU dU^T + dV dV^T and t = tr M = |dU|^2 + |dV|^2 (so tr K = c t^p, linear in |d| at
// p = 1/2), fitted from the inputs smooth along x, where the output's xx entry is K's whether the
// kernel is added or combined by max: t K.xx / M.xx = c t^p. Each fit, and the shipped quadratic
// kernel, added to diag(alpha2) or combined with it by max per diagonal entry.
void addAnisotropicKernelForms(const std::vector<Sample>& samples, const std::vector<PortOutput>& outputs, const Hypothesis& shipped,
                               std::vector<Hypothesis>& all)
{
    Hypothesis quadraticMax = shipped;
    quadraticMax.maxCombine = true;
    all.push_back(quadraticMax);
    for (KernelForm form : {KernelForm::Length, KernelForm::PowerOfSum}) {
        std::vector<std::pair<double, double>> points; // (t, c t^p)
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const Sample& s = samples[i];
            if (s.probe != Probe::None || !outputs[i].finite || s.alpha2[0] != 0 || s.zeroDerivatives()) continue;
            const double mxx = s.du[0] * s.du[0] + s.dv[0] * s.dv[0], trace = mxx + s.du[1] * s.du[1] + s.dv[1] * s.dv[1];
            const double size = outputs[i].alpha2[0] * trace / mxx;
            if (mxx > 1e-3 * trace && size > 0 && std::isfinite(size) && trace < 1e12) points.emplace_back(trace, size);
        }
        if (points.size() < 3) continue;
        Hypothesis h;
        h.form = form;
        h.saturate = false;
        if (form == KernelForm::Length) {
            std::vector<double> ratios;
            for (const auto& [t, k] : points) ratios.push_back(k / std::sqrt(t));
            h.coefficient = upperMedian(std::move(ratios));
            h.formWords = "linear in |d|: K = " + number(h.coefficient) + " M / sqrt(tr M), tr K = " + number(h.coefficient) +
                          " sqrt(|deltaU|^2 + |deltaV|^2) (fitted), not quadratic (M = dU dU^T + dV dV^T)";
        } else {
            double sx = 0, sy = 0, sxx = 0, sxy = 0;
            for (const auto& [t, k] : points) {
                const double x = std::log(t), y = std::log(k);
                sx += x, sy += y, sxx += x * x, sxy += x * y;
            }
            const double n = double(points.size()), denominator = n * sxx - sx * sx;
            if (!(std::abs(denominator) > 0)) continue;
            h.exponent = (n * sxy - sx * sy) / denominator;
            h.coefficient = std::exp((sy - h.exponent * sx) / n);
            h.formWords = "power law: K = " + number(h.coefficient) + " t^" + number(h.exponent - 1) + " M, tr K = " + number(h.coefficient) + " t^" +
                          number(h.exponent) + " of t = |deltaU|^2 + |deltaV|^2 (fitted), not 2 sigma2 M (M = dU dU^T + dV dV^T)";
        }
        if (!std::isfinite(h.coefficient) || !(h.coefficient > 0) || !std::isfinite(h.exponent) || !(h.exponent > 0)) continue;
        for (bool maxCombine : {false, true}) {
            h.maxCombine = maxCombine;
            all.push_back(h);
        }
    }
}

void addOtherKernelForms(PortKind kind, const std::vector<Sample>& samples, const std::vector<PortOutput>& outputs, const Hypothesis& shipped,
                         std::vector<Hypothesis>& all)
{
    if (kind == PortKind::Anisotropic) {
        addAnisotropicKernelForms(samples, outputs, shipped, all);
        return;
    }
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
    addOtherKernelForms(o.kind, samples, outputs, result.shipped, result.all);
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
    if (h.maxCombine) {
        words.push_back(kind == PortKind::Anisotropic ? "[combine] combined by max per diagonal entry, max(alpha2.x, K.xx) and max(alpha2.y, K.yy) "
                                                        "(K.xy kept), not added to diag(alpha2)"
                                                      : "[combine] combined by max(roughness, kernel) in that domain, not added to it");
    }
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
    if (o.kind == PortKind::LeanMap) {
        if (o.takesParameters || o.sigma2 || o.kappa) {
            throw Error("--parameters, --sigma2 and --kappa are for the derivative kinds: a LEAN term has no constant to set (lean-map ports take (meanSlope, secondMoments))");
        }
        if (o.domainIn != RoughnessDomain::Alpha2 || o.domainOut != RoughnessDomain::Alpha2) {
            throw Error("a lean-map port takes slope moments and returns the alpha2 matrix: --roughness-in and --roughness-out do not apply");
        }
    }
    const std::string portText = readPortFile(o.file);
    const std::vector<std::uint32_t> portSpirv = compilePort(o, recipe, portText);
    if (o.kind == PortKind::NormalMap) return runNormalMapDiagnose(o, recipe, portSpirv, sigma2, kappa, out);
    if (o.kind == PortKind::LeanMap) return runLeanMapDiagnose(o, recipe, portSpirv, out);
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
        int timeLimitSeconds = 60;
    };
    auto state = std::make_shared<State>();
    CLI::App* command = app.add_subcommand(
        "diagnose",
        "run your port of a specaa filter beside the shipped one and name how it deviates (docs/porting.md). Signatures (GLSL; HLSL "
        "float3/float2/float2x2, fp16 f16vec/half types): isotropic float NAME(float roughness, vec3 dndx, vec3 dndy); axis-aligned "
        "vec2 NAME(vec2 roughnessXY, vec2 deltaU, vec2 deltaV); anisotropic mat2 NAME(vec2 alpha2XY, vec2 deltaU, vec2 deltaV) "
        "returning the alpha2 matrix; with --parameters each ends in (float sigma2, float kappa) (anisotropic: sigma2 only); normal-map "
        "float NAME(float roughness, float averageNormalLength), the roughness with a map term on the filtered normal's length added; "
        "lean-map mat2 NAME(vec2 meanSlope, vec3 secondMoments), the alpha2 matrix a LEAN map adds");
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
    command->add_option("--kind", state->kind,
                        "isotropic, axis-aligned, anisotropic, normal-map (a map term on the filtered normal's length) or lean-map (a LEAN "
                        "map's term on the slope moments)")
        ->required()
        ->check(CLI::IsMember({"isotropic", "axis-aligned", "anisotropic", "normal-map", "lean-map"}));
    command->add_option("--time-limit", state->timeLimitSeconds,
                        "seconds the device may take to compile and run the port (default 60): past it, one line and exit 2")
        ->check(CLI::Range(1, 3600));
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
                o.timeLimit = std::chrono::seconds(state->timeLimitSeconds);
                o.kind = state->kind == "isotropic"      ? PortKind::Isotropic
                         : state->kind == "axis-aligned" ? PortKind::AxisAligned
                         : state->kind == "normal-map"   ? PortKind::NormalMap
                         : state->kind == "lean-map"     ? PortKind::LeanMap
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
