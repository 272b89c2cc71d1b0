#include "diagnose/sweep.hpp"
#include "diagnose/support.hpp"

#include <algorithm>
#include <cmath>

namespace specaa::diagnosis {

namespace {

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
            add(b, Probe::Rotated, {0.6 * du[0] + 0.8 * dv[0], 0.6 * du[1] + 0.8 * dv[1], 0},
                {-0.8 * du[0] + 0.6 * dv[0], -0.8 * du[1] + 0.6 * dv[1], 0});
        }
        double largest = 0;
        for (int c = 0; c < 3; ++c) largest = std::max({largest, std::abs(du[c]), std::abs(dv[c])});
        if (2 * largest <= limit) add(b, Probe::Doubled, {2 * du[0], 2 * du[1], 2 * du[2]}, {2 * dv[0], 2 * dv[1], 2 * dv[2]});
    }
    return samples;
}

} // namespace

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
        const std::array<std::array<double, 3>, 6> directions{
            {{0.6, 0.8, 0}, {0, 0.6, -0.8}, {0.48, -0.6, 0.64}, {-0.36, 0.48, 0.8}, {1, 0, 0}, {0, 0, 1}}};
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

} // namespace specaa::diagnosis
