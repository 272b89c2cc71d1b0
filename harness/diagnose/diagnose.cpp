#include "diagnose/diagnose.hpp"
#include "diagnose/classes.hpp"
#include "diagnose/hypotheses.hpp"
#include "diagnose/normal_map.hpp"
#include "diagnose/port.hpp"
#include "diagnose/support.hpp"
#include "diagnose/sweep.hpp"

#include "common/error.hpp"
#include "conform/eval.hpp"
#include "catalogue/functions.hpp"
#include "gpu/device.hpp"
#include "gpu/options.hpp"
#include "specaa/model.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace specaa {

namespace {

using namespace diagnosis;

const char* shippedName(PortKind kind)
{
    return kind == PortKind::Isotropic     ? "specaaFilterIsotropic"
           : kind == PortKind::AxisAligned ? "specaaFilterAxisAligned"
                                           : "specaaFilterAnisotropic";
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
        t << in << " (" << number(s.portInputs[0]) << ", " << number(s.portInputs[1]) << "), deltaU (" << number(s.du[0]) << ", " << number(s.du[1])
          << "), deltaV (" << number(s.dv[0]) << ", " << number(s.dv[1]) << ")";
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
        const double scale =
            std::max(kind == PortKind::Anisotropic ? matrixScale : std::max(std::abs(a.alpha2[e]), std::abs(b.alpha2[e])), inputScale);
        if (std::abs(a.alpha2[e] - b.alpha2[e]) > t.relative * scale + t.floor) return false;
    }
    return true;
}

// The port's output is its input (per axis; a matrix: the input's diagonal, no off-diagonal term).
bool unchanged(PortKind kind, const Sample& s, const PortOutput& y, const Tolerance& t)
{
    PortOutput input;
    input.alpha2 = kind == PortKind::Isotropic     ? std::array<double, 3>{s.alpha2[0], 0, 0}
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
    Clause identity{
        "changes the roughness where both derivatives are zero (a filter returns its input there: a floor, a bias or a cap is not a kernel)"};
    Clause widens{"returns less than its input roughness (a filter only widens the lobe: a cap, a clamp on the sum or a sign error narrows it)"};
    Clause symmetric{std::string("is not symmetric in ") + pair + " (swapping them changes the output; the pixel's two axes are alike)"};
    Clause rotation{o.kind == PortKind::Isotropic
                        ? "is not invariant under rotating both derivative vectors (an isotropic kernel depends on their lengths only)"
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
            words.push_back("[contract] " + c->words + ": on " + std::to_string(c->count) + " of " + std::to_string(c->of) + " inputs, e.g. " +
                            c->example);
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
    if (h.shape != Shape::Correct || h.domain != RoughnessDomain::Alpha2 || h.clampOnSum || h.saturate != shipped.saturate ||
        h.form != KernelForm::Quadratic || h.maxCombine || h.floor) {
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
    if (o.domainIn != RoughnessDomain::Alpha2)
        command += std::string(" --roughness-in ") + (o.domainIn == RoughnessDomain::Alpha        ? "alpha"
                                                      : o.domainIn == RoughnessDomain::Smoothness ? "smoothness"
                                                                                                  : "perceptual-roughness");
    if (o.domainOut != RoughnessDomain::Alpha2)
        command += std::string(" --roughness-out ") + (o.domainOut == RoughnessDomain::Alpha        ? "alpha"
                                                       : o.domainOut == RoughnessDomain::Smoothness ? "smoothness"
                                                                                                    : "perceptual-roughness");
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
    if (o.kind == PortKind::NormalMap && o.takesParameters)
        throw Error("--parameters is for the derivative kinds: a normal-map port takes (roughness, averageNormalLength)");
    if (o.kind == PortKind::LeanMap) {
        if (o.takesParameters || o.sigma2 || o.kappa) {
            throw Error("--parameters, --sigma2 and --kappa are for the derivative kinds: a LEAN term has no constant to set (lean-map ports take "
                        "(meanSlope, secondMoments))");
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

    const auto bases =
        static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [](const Sample& s) { return s.probe == Probe::None; }));
    out << "specaa diagnose: " << o.file.filename().string() << " " << o.entry << " (" << kindName(o.kind) << ", " << domainName(o.domainIn) << " -> "
        << domainName(o.domainOut) << ", " << languageName(o.language) << " " << precisionName(o.precision) << ") against " << shipped->name
        << " (sigma2 " << number(sigma2) << (o.kind == PortKind::Anisotropic ? "" : ", kappa " + number(kappa)) << ") on " << context.info().name
        << ", " << bases << " inputs and " << samples.size() - bases << " contract probes\n";

    const Tolerance tolerance = toleranceOf(o.precision);
    const Candidates candidates = makeCandidates(o, sigma2, kappa, samples, outputs);
    std::vector<std::string> closest; // an unexplained port's nearest hypothesis, in words (not tagged)
    std::size_t finiteCount = 0;
    std::vector<std::size_t> nonFinite, negative;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (samples[i].probe != Probe::None) continue;
        if (!outputs[i].finite)
            nonFinite.push_back(i);
        else
            ++finiteCount;
        if (outputs[i].negative) negative.push_back(i);
    }
    std::vector<std::string> words;
    if (!nonFinite.empty()) {
        words.push_back("[nan-inf] NaN or Inf outputs on " + std::to_string(nonFinite.size()) + " of " +
                        std::to_string(finiteCount + nonFinite.size()) + " inputs inside the contract (the shipped filter is finite on all of them)");
    }
    if (!negative.empty()) words.push_back("[range] negative outputs on " + std::to_string(negative.size()) + " inputs");

    // The contract, before any fit: what every filter of this kind does, whatever its constants.
    // The shipped filter's device outputs in alpha2, for the contract's probes.
    std::vector<PortOutput> shippedAlpha2(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const float* z = shippedOutputs.data() + i * width;
        shippedAlpha2[i].alpha2 = o.kind == PortKind::Anisotropic   ? std::array<double, 3>{z[0], z[1], z[3]}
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
            const bool better =
                !best || explainedInformative > bestInformative || (explainedInformative == bestInformative && deviations < bestDeviations);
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
            if (samples[i].probe == Probe::None && outputs[i].finite &&
                !explains(o.kind, predict(o.kind, *best, samples[i]), outputs[i], tolerance, samples[i])) {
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
                            " of the " + std::to_string(informativeCount) +
                            " informative inputs (a derivative, a changed and unsaturated output) and " + std::to_string(bestExplained) + " of all " +
                            std::to_string(finiteCount));
            closest = bugs.empty() ? std::vector<std::string>{"the shipped filter"} : bugs;
        }
        if (o.precision == Precision::Fp16 && !nonFinite.empty() && bugs.empty() && explainedAll) {
            words.insert(words.begin(), "[fp16] fp16 failure: NaN or Inf where fp32 arithmetic would be finite");
        }
    }
    if (!messages.empty())
        words.push_back("[validation] " + std::to_string(messages.size()) + " validation messages, the first: " + boundedLine(messages.front(), 300));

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
        const std::array<double, 3> shippedAlpha2 =
            o.kind == PortKind::Anisotropic ? std::array<double, 3>{m[0], m[1], m[3]} : std::array<double, 3>{m[0], m[1], 0};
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
        "diagnose", "run your port of a specaa filter beside the shipped one and name how it deviates (docs/porting.md). Signatures (GLSL; HLSL "
                    "float3/float2/float2x2, fp16 f16vec/half types): isotropic float NAME(float roughness, vec3 dndx, vec3 dndy); axis-aligned "
                    "vec2 NAME(vec2 roughnessXY, vec2 deltaU, vec2 deltaV); anisotropic mat2 NAME(vec2 alpha2XY, vec2 deltaU, vec2 deltaV) "
                    "returning the alpha2 matrix; with --parameters each ends in (float sigma2, float kappa) (anisotropic: sigma2 only); normal-map "
                    "float NAME(float roughness, float averageNormalLength), the roughness with a map term on the filtered normal's length added; "
                    "lean-map mat2 NAME(vec2 meanSlope, vec3 secondMoments), the alpha2 matrix a LEAN map adds");
    command
        ->add_flag_callback(
            "--classes",
            [] {
                std::cout << deviationClassesTable();
                throw CLI::Success();
            },
            "print the classes of deviation it can name (tag, ports, meaning, fixture) and exit")
        ->trigger_on_parse();
    command->add_option("--device", state->diagnose.run.device, "Vulkan device: index or part of its name (default: the first)")->check(nonEmpty());
    command->add_flag("--validation", state->diagnose.run.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    addShaderOptions(*command, state->shaders);
    command
        ->add_option("file", state->diagnose.file,
                     "the GLSL (.glsl) or HLSL (.hlsl) file holding the function (and what it calls; no main; a #version line is ignored)")
        ->required()
        ->check(nonEmpty());
    command->add_option("--entry", state->diagnose.entry, "the function's name")->required()->check(nonEmpty());
    command
        ->add_option("--kind", state->kind,
                     "isotropic, axis-aligned, anisotropic, normal-map (a map term on the filtered normal's length) or lean-map (a LEAN "
                     "map's term on the slope moments)")
        ->required()
        ->check(CLI::IsMember({"isotropic", "axis-aligned", "anisotropic", "normal-map", "lean-map"}));
    command
        ->add_option("--time-limit", state->timeLimitSeconds,
                     "seconds the device may take to compile and run the port (default 60): past it, one line and exit 2")
        ->check(CLI::Range(1, 3600));
    const auto domains = CLI::IsMember({"alpha2", "alpha", "perceptual-roughness", "smoothness"});
    command
        ->add_option("--roughness-in", state->domainIn,
                     "the roughness it takes: alpha2 (default), alpha, perceptual-roughness or smoothness (1 - perceptual roughness)")
        ->check(domains);
    command->add_option("--roughness-out", state->domainOut, "the roughness it returns: alpha2 (default), alpha, perceptual-roughness or smoothness")
        ->check(domains);
    command->add_option("--sigma2", state->sigma2,
                        "the pixel-filter variance the port means, in [1/256, 1] (default 1/(2 pi), SPECAA_DEFAULT_SIGMA2)");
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
