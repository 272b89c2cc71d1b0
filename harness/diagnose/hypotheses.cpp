#include "diagnose/hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace specaa::diagnosis {

namespace {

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

// The kernel before its coefficient: q (the shipped |dndx|^2 + |dndy|^2, or a shape's version of it)
// for the quadratic form, else the form's measure of the sample's derivatives.
double kernelMeasure(KernelForm form, double exponent, double q, const Sample& s)
{
    switch (form) {
    case KernelForm::Quadratic:
        return q;
    case KernelForm::PowerOfSum:
        return std::pow(dot3(s.du, s.du) + dot3(s.dv, s.dv), exponent);
    case KernelForm::PowerOfLarger:
        return std::pow(std::max(dot3(s.du, s.du), dot3(s.dv, s.dv)), exponent);
    case KernelForm::Length:
        return std::sqrt(dot3(s.du, s.du) + dot3(s.dv, s.dv));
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

} // namespace

// The prediction in alpha2: 1 value (isotropic), 2 (axis-aligned) or 3 (xx, xy, yy).
std::array<double, 3> predict(PortKind kind, const Hypothesis& h, const Sample& s)
{
    const auto& du = s.du;
    const auto& dv = s.dv;
    if (kind == PortKind::Isotropic) {
        const double q = h.shape == Shape::FirstTwice    ? 2 * dot3(du, du)
                         : h.shape == Shape::SecondTwice ? 2 * dot3(dv, dv)
                                                         : dot3(du, du) + dot3(dv, dv);
        return {addKernel(h, s.alpha2[0], h.coefficient * kernelMeasure(h.form, h.exponent, q, s), h.saturate), 0, 0};
    }
    if (kind == PortKind::AxisAligned) {
        std::array<double, 2> r{std::abs(du[0]) + std::abs(dv[0]), std::abs(du[1]) + std::abs(dv[1])};
        if (h.shape == Shape::SwappedAxes) std::swap(r[0], r[1]);
        if (h.shape == Shape::Transposed) r = {std::abs(du[0]) + std::abs(du[1]), std::abs(dv[0]) + std::abs(dv[1])};
        if (h.shape == Shape::MissingAbs) r = {du[0] + dv[0], du[1] + dv[1]};
        // The bound's form: quadratic (shipped), a power law of its square, or linear in it.
        auto measure = [&](double bound) {
            return h.form == KernelForm::PowerOfSum ? std::pow(bound * bound, h.exponent)
                   : h.form == KernelForm::Length   ? std::abs(bound)
                                                    : bound * bound;
        };
        return {addKernel(h, s.alpha2[0], h.coefficient * measure(r[0]), h.saturate),
                addKernel(h, s.alpha2[1], h.coefficient * measure(r[1]), h.saturate), 0};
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

namespace {

// k = c m^p by least squares in log-log over (m, k) points, m and k > 0: {c, p}, or NaNs where the
// points do not determine a slope (every m the same), which no fit accepts.
std::pair<double, double> fitPowerLaw(const std::vector<std::pair<double, double>>& points)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [m, k] : points) {
        const double x = std::log(m), y = std::log(k);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double n = double(points.size()), denominator = n * sxx - sx * sx;
    if (!(std::abs(denominator) > 0)) return {std::nan(""), std::nan("")};
    const double exponent = (n * sxy - sx * sy) / denominator;
    return {std::exp((sy - exponent * sx) / n), exponent};
}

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
            std::tie(h.coefficient, h.exponent) = fitPowerLaw(points);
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
    const std::vector<KernelForm> forms =
        axis ? std::vector<KernelForm>{KernelForm::Length, KernelForm::PowerOfSum}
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
                    std::tie(coefficient, exponent) = fitPowerLaw(points);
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

} // namespace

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
    std::vector<Tagged> coefficients{
        {shippedCoefficient, ""},
        {2 * shippedCoefficient,
         "2x " + kernelName + (iso ? ": the sum-of-eigenvalues kernel, a factor 2 (min(2 * variance, ...)) on top of sigma2" : "")},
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
                      "threshold not squared: the kernel is clamped at sqrt(kappa) = " + number(std::sqrt(kappa)) +
                          ", not at kappa = " + number(kappa) + " (a threshold on alpha used as the clamp on alpha2 without squaring it)",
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
            const double q = iso     ? dot3(s.du, s.du) + dot3(s.dv, s.dv)
                             : aniso ? (s.du[0] * s.du[0] + s.dv[0] * s.dv[0] + s.du[1] * s.du[1] + s.dv[1] * s.dv[1])
                                     : std::pow(std::abs(s.du[0]) + std::abs(s.dv[0]), 2);
            const double added =
                aniso ? outputs[i].alpha2[0] + outputs[i].alpha2[2] - s.alpha2[0] - s.alpha2[1] : fromAlpha2(domain, outputs[i].alpha2[0]);
            if (q > 0) kernelByQuantity.emplace_back(q, added);
        }
        if (kernelByQuantity.size() < 3) continue;
        std::sort(kernelByQuantity.begin(), kernelByQuantity.end());
        std::vector<double> ratios;
        for (std::size_t i = 0; i < std::max<std::size_t>(3, kernelByQuantity.size() / 5); ++i) {
            ratios.push_back(kernelByQuantity[i].second / kernelByQuantity[i].first);
        }
        const double fitted = upperMedian(std::move(ratios));
        if (std::isfinite(fitted) && fitted > 0)
            fittedCoefficients.push_back(
                {fitted, "coefficient " + number(fitted) + " on |d|^2 where the shipped filter has " + number(shippedCoefficient)});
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
        if (std::none_of(clampValues.begin(), clampValues.end(),
                         [&](const std::optional<double>& c) { return c && std::abs(*c - t.value) <= 1e-3 * *c; })) {
            clampValues.push_back(t.value);
            clampWords.push_back(t.words);
        }
    }

    Candidates result;
    result.shipped.coefficient = shippedCoefficient;
    result.shipped.clamp = aniso ? std::nullopt : std::optional<double>(kappa);
    result.shipped.saturate = !aniso;
    const std::vector<RoughnessDomain> domains = aniso
                                                     ? std::vector<RoughnessDomain>{RoughnessDomain::Alpha2, RoughnessDomain::Projected}
                                                     : std::vector<RoughnessDomain>{RoughnessDomain::Alpha2, RoughnessDomain::Alpha,
                                                                                    RoughnessDomain::PerceptualRoughness, RoughnessDomain::Projected};
    const std::vector<Shape> shapes = iso     ? std::vector<Shape>{Shape::Correct, Shape::FirstTwice, Shape::SecondTwice}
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
        words.push_back(h.maxCombine
                            ? "[domain] kernel taken in alpha (GGX roughness), not in alpha2: alpha' = max(alpha, k)"
                            : "[domain] kernel added to alpha (GGX roughness), not to alpha2: alpha' = alpha + k, so alpha2' = (sqrt(alpha2) + k)^2");
    }
    if (h.domain == RoughnessDomain::Projected) {
        words.push_back(
            kind == PortKind::Anisotropic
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
        if (power && h.maxCombine && h.domain == RoughnessDomain::Alpha2 &&
            (portDomain == RoughnessDomain::Alpha || portDomain == RoughnessDomain::PerceptualRoughness)) {
            const double root = portDomain == RoughnessDomain::Alpha ? 0.5 : 0.25;
            form += "; in the port's " + std::string(domainName(portDomain)) + ": k = " + number(std::pow(h.coefficient, root)) + " m^" +
                    number(h.exponent * root);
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

} // namespace specaa::diagnosis
