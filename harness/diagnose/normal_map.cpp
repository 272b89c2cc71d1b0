#include "diagnose/normal_map.hpp"
#include "diagnose/port.hpp"
#include "diagnose/support.hpp"

#include "common/command.hpp"
#include "common/error.hpp"
#include "conform/eval.hpp"
#include "catalogue/functions.hpp"
#include "gpu/device.hpp"
#include "specaa/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <utility>
#include <string>

namespace specaa::diagnosis {

namespace {

// A clause of a map kind's contract: how many inputs break it, and the first that does.
struct Clause {
    explicit Clause(const char* text) : words(text) {}
    void record(bool violated, const std::string& example)
    {
        if (violated && count++ == 0) this->example = example;
    }
    const char* words;
    std::size_t count = 0;
    std::string example;
};

void addContractWords(std::vector<std::string>& words, std::initializer_list<const Clause*> clauses)
{
    for (const Clause* c : clauses) {
        if (c->count) words.push_back(std::string("[contract] ") + c->words + ": on " + std::to_string(c->count) + " inputs, e.g. " + c->example);
    }
}

// The hypothesis that explains the most finite outputs (ties: the fewest deviations), and how many.
template <class Hypothesis, class Explains>
std::pair<const Hypothesis*, std::size_t> closestHypothesis(const std::vector<Hypothesis>& hypotheses, std::size_t samples, Explains explains)
{
    const Hypothesis* best = nullptr;
    std::size_t bestExplained = 0;
    for (const Hypothesis& h : hypotheses) {
        std::size_t explained = 0;
        for (std::size_t i = 0; i < samples; ++i) explained += explains(h, i) ? 1 : 0;
        if (!best || explained > bestExplained || (explained == bestExplained && h.deviations() < best->deviations())) {
            best = &h;
            bestExplained = explained;
        }
    }
    return {best, bestExplained};
}

// The verdict's lines after the contract's: the closest hypothesis's deviations where it explains
// every finite output, else [unexplained]; then the validation layers' messages.
void addVerdictWords(std::vector<std::string>& words, const std::vector<std::string>& deviations, std::size_t explained, std::size_t finite,
                     const char* term, const std::vector<std::string>& messages)
{
    if (explained == finite) {
        words.insert(words.end(), deviations.begin(), deviations.end());
    } else {
        words.push_back("[unexplained] no known " + std::string(term) + " explains every output: the closest explains " + std::to_string(explained) +
                        " of " + std::to_string(finite));
    }
    if (!messages.empty()) {
        words.push_back("[validation] " + std::to_string(messages.size()) + " validation messages, the first: " + boundedLine(messages.front(), 300));
    }
}

// "deviates from SHIPPED:" and the lines, with the closest hypothesis's deviations as closest: where
// none explains every output (never as the port's deviations).
void printDeviation(std::ostream& out, const char* shipped, const std::vector<std::string>& words, const std::vector<std::string>& deviations,
                    bool explainedAll)
{
    requireCatalogued(words);
    out << "deviates from " << shipped << ":\n";
    for (const std::string& w : words) out << "  " << w << "\n";
    if (explainedAll) return;
    for (const std::string& c : deviations.empty() ? std::vector<std::string>{"the shipped term"} : deviations) {
        out << "    closest: " << (c.front() == '[' ? c.substr(c.find("] ") + 2) : c) << "\n";
    }
}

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
    double constant = 2; // the shipped vMF term is 2 (1 - r^2) / (r (3 - r^2))
    std::optional<double> clamp;
    std::string clampWords;
    bool saturate = true;

    [[nodiscard]] int deviations() const
    {
        return (domain != RoughnessDomain::Alpha2) + (term != MapTerm::VonMisesFisher) + (std::abs(constant - 2) > 1e-9) + clamp.has_value() +
               !saturate;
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
        words.push_back(
            "[term] Toksvig's (1 - r) / r, not the vMF fit (1 - r^2) / (r (3 - r^2)) (equal to first order in 1 - r at twice the constant)");
    }
    // The constant against the shipped term's (2 on the vMF shape; on Toksvig's, 2 is its first-order equal).
    const double ratio = h.constant / 2;
    if (std::abs(ratio - 1) > 1e-9) {
        const char* named = std::abs(ratio - 0.25) < 1e-9  ? " (a quarter)"
                            : std::abs(ratio - 0.5) < 1e-9 ? " (a half)"
                            : std::abs(ratio - 2) < 1e-9   ? " (twice)"
                                                           : "";
        words.push_back("[constant] the term's constant is " + number(h.constant) + ", " + number(ratio) + " times the shipped " + "2" + named);
    }
    if (h.clamp) words.push_back("[clamp] " + h.clampWords + " (the shipped map term is not clamped: kappa bounds only the geometric kernel)");
    if (!h.saturate) words.push_back("[clamp] missing saturate: the result is not clamped to [0, 1] and leaves it");
    return words;
}

} // namespace

int runNormalMapDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::vector<std::uint32_t>& portSpirv, double sigma2,
                         double kappa, std::ostream& out)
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
        double shippedIn[10] = {double(shippedInputs[10 * i]), 0, 0, 0, 0, 0, 0, double(shippedInputs[10 * i + 7]), sigma2, kappa},
               shippedIdeal[4] = {};
        shipped->evaluateDouble(shippedIn, shippedIdeal);
        if (std::isfinite(shippedOutputs[i]))
            shippedUlp = std::max(shippedUlp, std::abs(shippedOutputs[i] - shippedIdeal[0]) / format.ulp(std::abs(shippedIdeal[0])));
    }
    auto close = [&](double a, double b, double scale) { return std::abs(a - b) <= t.relative * scale + t.floor; };
    auto describe = [&](std::size_t i) {
        return std::string(domainName(o.domainIn)) + " " + number(samples[i].roughnessIn) + ", r " + number(samples[i].rIn);
    };

    out << "specaa diagnose: " << o.file.filename().string() << " " << o.entry << " (normal-map, " << domainName(o.domainIn) << " -> "
        << domainName(o.domainOut) << ", " << languageName(o.language) << " " << precisionName(o.precision)
        << ") against saturate(alpha2 + specaaNormalMapVarianceAlpha2(r)) on " << context.info().name << ", " << samples.size() << " inputs\n";

    std::vector<std::string> words;
    std::size_t nonFinite = std::count(finite.begin(), finite.end(), 0);
    if (nonFinite)
        words.push_back("[nan-inf] NaN or Inf outputs on " + std::to_string(nonFinite) + " of " + std::to_string(samples.size()) + " inputs");
    // The contract: a flat map (r >= 1) leaves the roughness alone; the term never narrows; a shorter
    // average normal (more spread) never lowers the output.
    Clause flat{"changes the roughness where the map is flat (r >= 1: a map term is 0 there)"};
    Clause widens{"returns less than its input roughness (a map term only widens the lobe)"};
    Clause monotone{"is not monotone in r: a shorter average normal (more spread) lowers the output"};
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (!finite[i]) continue;
        const double a = samples[i].alpha2;
        const std::string example = describe(i) + ": yours alpha2 " + number(outAlpha2[i]);
        if (samples[i].r >= 1) flat.record(!close(outAlpha2[i], a, a), example);
        widens.record(outAlpha2[i] < a - (t.relative * a + t.floor), example);
        if (i > 0 && samples[i - 1].alpha2 == a && samples[i].r < samples[i - 1].r && finite[i - 1]) {
            monotone.record(outAlpha2[i] < outAlpha2[i - 1] - (t.relative * outAlpha2[i - 1] + t.floor),
                            example + "; at r " + number(samples[i - 1].rIn) + ", alpha2 " + number(outAlpha2[i - 1]));
        }
    }
    addContractWords(words, {&flat, &widens, &monotone});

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
            std::vector<std::pair<std::optional<double>, std::string>> clamps{
                {std::nullopt, ""},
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
    const auto [best, bestExplained] = closestHypothesis(hypotheses, samples.size(), [&](const MapHypothesis& h, std::size_t i) {
        const double predicted = predictMap(h, samples[i].alpha2, samples[i].r);
        return finite[i] && close(outAlpha2[i], predicted, std::max(std::abs(predicted), samples[i].alpha2));
    });
    const std::vector<std::string> bugs = mapDeviationWords(*best);
    addVerdictWords(words, bugs, bestExplained, finiteCount, "map term", messages);
    if (words.empty()) {
        out << "matches within " << static_cast<long long>(std::ceil(portUlp))
            << " ulp of the double-precision model (the shipped function on this device: " << static_cast<long long>(std::ceil(shippedUlp))
            << " ulp)\n";
        return kExitPassed;
    }
    printDeviation(out, "saturate(alpha2 + specaaNormalMapVarianceAlpha2(r))", words, bugs, bestExplained == finiteCount);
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

// ---- LEAN map ports --------------------------------------------------------------------------------
// A LEAN map's term on the slope moments, T2X2 NAME(T2 meanSlope, T3 secondMoments), against
// specaaNormalMapCovarianceAlpha2: 2 (E[b b^T] - E[b] E[b]^T), the variances clamped at 0 and the
// covariance to +-sqrt(varianceX varianceY). The hypotheses: the constant (2 shipped: a Beckmann
// lobe of alpha2 has slope variance alpha2 / 2 per axis; 1 is the covariance itself, as LEAN
// mapping's Beckmann lobe reads it; 1/2, 4 or fitted); the raw second moments (the mean's outer
// product not subtracted); the covariance kept, dropped or of the other sign; the axes swapped;
// each clamp present or missing. Moments rounded in storage can describe no distribution (a negative
// variance, a covariance beyond the variances): the sweep holds such inputs, where only the clamps act.

namespace {

struct LeanHypothesis {
    double constant = 2;
    bool centred = true;         // E[b b^T] - E[b] E[b]^T, not E[b b^T]
    bool varianceClamp = true;   // variances at least 0
    bool covarianceClamp = true; // |covariance| at most sqrt(varianceX varianceY)
    int covarianceSign = 1;      // 1 kept, 0 dropped, -1 of the other sign
    bool swapped = false;

    [[nodiscard]] int deviations() const
    {
        return (std::abs(constant - 2) > 1e-9) + !centred + !varianceClamp + !covarianceClamp + (covarianceSign != 1) + swapped;
    }
};

struct LeanSample {
    std::array<double, 2> meanSlope; // as the port reads them (rounded to its precision)
    std::array<double, 3> secondMoments;
    bool flat = false; // no spread: the second moments are the mean's square
};

std::array<double, 3> predictLean(const LeanHypothesis& h, const LeanSample& s)
{
    const auto& b = s.meanSlope;
    const auto& m = s.secondMoments;
    double varianceX = m[0] - (h.centred ? b[0] * b[0] : 0), varianceY = m[2] - (h.centred ? b[1] * b[1] : 0);
    double covariance = m[1] - (h.centred ? b[0] * b[1] : 0);
    if (h.varianceClamp) varianceX = std::max(varianceX, 0.0), varianceY = std::max(varianceY, 0.0);
    if (h.covarianceClamp) {
        const double bound = std::sqrt(std::max(varianceX * varianceY, 0.0));
        covariance = std::clamp(covariance, -bound, bound);
    }
    covariance *= h.covarianceSign;
    if (h.swapped) std::swap(varianceX, varianceY);
    return {h.constant * varianceX, h.constant * covariance, h.constant * varianceY};
}

std::vector<std::string> leanDeviationWords(const LeanHypothesis& h)
{
    std::vector<std::string> words;
    if (!h.centred) {
        words.push_back("[term] the raw second moments E[b b^T], the mean's outer product E[b] E[b]^T not subtracted: a flat but tilted map "
                        "(b constant, not 0) gets a term");
    }
    if (h.covarianceSign == 0) words.push_back("[term] the covariance is dropped: a diagonal term, so a map's spread along a diagonal is lost");
    if (h.covarianceSign == -1) words.push_back("[term] the covariance has the other sign: the spread is mirrored across the tangent axes");
    if (h.swapped) words.push_back("[term] swapped axes: x gets the variance of the slopes' y and y that of x");
    const double ratio = h.constant / 2;
    if (std::abs(ratio - 1) > 1e-9) {
        const char* named = std::abs(ratio - 0.5) < 1e-9    ? " (a half: the slope covariance itself, where alpha2 is twice it)"
                            : std::abs(ratio - 0.25) < 1e-9 ? " (a quarter)"
                            : std::abs(ratio - 2) < 1e-9    ? " (twice)"
                                                            : "";
        words.push_back("[constant] the term's constant is " + number(h.constant) + ", " + number(ratio) + " times the shipped 2" + named);
    }
    if (!h.varianceClamp) {
        words.push_back("[clamp] the variances are not clamped at 0: moments rounded in storage give a negative variance, so a negative alpha2");
    }
    if (!h.covarianceClamp) {
        words.push_back("[clamp] the covariance is not clamped to +-sqrt(varianceX varianceY): moments rounded in storage give a term that is not "
                        "positive semidefinite");
    }
    return words;
}

} // namespace

int runLeanMapDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::vector<std::uint32_t>& portSpirv, std::ostream& out)
{
    const FunctionSpec* shipped = findFunction("specaaNormalMapCovarianceAlpha2");
    if (!shipped) throw Error("internal: no specaaNormalMapCovarianceAlpha2");
    VulkanContext context({o.run.device, o.run.validation});
    if (o.precision == Precision::Fp16 && !context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16");
    // The sweep: mean slopes from flat to steep (|b| = 2 is 63 degrees), covariances from none to
    // rough, axis-aligned and rotated, then per mean three sets of moments that describe no
    // distribution, as rounding in storage leaves them: a variance below 0 (by 1% of the squared
    // mean), a covariance 20% above the bound, one 5% below its negative.
    const std::vector<std::array<double, 2>> means{{0, 0}, {0.3, -0.2}, {-1.5, 0.7}, {0.25, 2}};
    const std::vector<double> spreads{0, 1e-4, 0.01, 0.1, 0.5};
    std::vector<LeanSample> samples;
    for (const auto& b : means) {
        for (double major : spreads) {
            for (double minorFraction : {1.0, 0.25, 0.0}) {
                for (double angle : {0.0, 0.5, 1.2}) {
                    if ((major == 0 && (minorFraction != 1 || angle != 0)) || (minorFraction == 1 && angle != 0)) continue;
                    const double c = std::cos(angle), s = std::sin(angle), minor = major * minorFraction;
                    const double sxx = major * c * c + minor * s * s, syy = major * s * s + minor * c * c, sxy = (major - minor) * c * s;
                    samples.push_back({{b[0], b[1]}, {sxx + b[0] * b[0], sxy + b[0] * b[1], syy + b[1] * b[1]}, major == 0});
                }
            }
        }
        const double level = 0.01 * (b[0] * b[0] + b[1] * b[1] + 0.01);
        samples.push_back({{b[0], b[1]}, {b[0] * b[0] - level, b[0] * b[1], b[1] * b[1] + 0.01}});
        samples.push_back({{b[0], b[1]}, {b[0] * b[0] + 0.01, b[0] * b[1] + 0.012, b[1] * b[1] + 0.01}});
        samples.push_back({{b[0], b[1]}, {b[0] * b[0] + 0.04, b[0] * b[1] - 0.021, b[1] * b[1] + 0.01}});
    }
    std::vector<float> inputs;
    for (LeanSample& s : samples) {
        for (double& v : s.meanSlope) v = roundTo(o.precision, v);
        for (double& v : s.secondMoments) v = roundTo(o.precision, v);
        for (double v : s.meanSlope) inputs.push_back(static_cast<float>(v));
        for (double v : s.secondMoments) inputs.push_back(static_cast<float>(v));
    }
    std::vector<float> portOutputs;
    {
        const Deadline deadline(o, samples.size());
        portOutputs = evaluateSpirvOnDevice(context, portSpirv, 5, 4, inputs);
    }
    const std::vector<float> shippedOutputs = evaluateOnDevice(context, *shipped, o.language, o.precision, recipe, inputs);
    context.device().waitIdle();
    const std::vector<std::string> messages = context.validationMessages();

    // Closeness relative to the second moments' size: the term is their difference with the mean's
    // square, so a port's rounding is relative to them, not to the result (2^-24 |M| per operation
    // in fp32, far below the tolerance; each deviation moves the result by a part of |M| or of the
    // spread, above it on the inputs that show it).
    const Tolerance t = toleranceOf(o.precision);
    const FloatFormat& format = formatOf(o.precision);
    auto scaleOf = [](const LeanSample& s, const std::array<double, 3>& a) {
        return std::max({std::abs(a[0]), std::abs(a[2]), 2 * std::abs(s.secondMoments[0]), 2 * std::abs(s.secondMoments[2])});
    };
    auto close = [&](const std::array<double, 3>& a, const std::array<double, 3>& b, double scale) {
        for (int e = 0; e < 3; ++e) {
            if (std::abs(a[e] - b[e]) > t.relative * scale + t.floor) return false;
        }
        return true;
    };
    std::vector<std::array<double, 3>> port(samples.size()), model(samples.size());
    std::vector<char> finite(samples.size(), 1), symmetric(samples.size(), 1);
    double portUlp = 0, shippedUlp = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const float* y = portOutputs.data() + 4 * i;
        finite[i] = std::isfinite(y[0]) && std::isfinite(y[1]) && std::isfinite(y[2]) && std::isfinite(y[3]);
        port[i] = {y[0], 0.5 * (double(y[1]) + double(y[2])), y[3]};
        // The reference is the catalogue's double-precision model of the shipped function; the
        // shipped hypothesis below predicts the same values, as every hypothesis is a variant of it.
        const LeanSample& sample = samples[i];
        const double in[5] = {sample.meanSlope[0], sample.meanSlope[1], sample.secondMoments[0], sample.secondMoments[1], sample.secondMoments[2]};
        double ideal[4] = {};
        shipped->evaluateDouble(in, ideal);
        model[i] = {ideal[0], ideal[1], ideal[3]};
        const double scale = scaleOf(samples[i], model[i]);
        symmetric[i] = !finite[i] || std::abs(double(y[1]) - double(y[2])) <= t.relative * scale + t.floor;
        const float* z = shippedOutputs.data() + 4 * i;
        for (int e = 0; e < 3; ++e) {
            const double ideal = model[i][e], unit = format.ulp(std::max(scale, 1e-30));
            if (finite[i]) portUlp = std::max(portUlp, std::abs(port[i][e] - ideal) / unit);
            if (std::isfinite(z[e == 2 ? 3 : e])) shippedUlp = std::max(shippedUlp, std::abs(z[e == 2 ? 3 : e] - ideal) / unit);
        }
    }
    auto describe = [&](std::size_t i) {
        const LeanSample& s = samples[i];
        return "meanSlope (" + number(s.meanSlope[0]) + ", " + number(s.meanSlope[1]) + "), secondMoments (" + number(s.secondMoments[0]) + ", " +
               number(s.secondMoments[1]) + ", " + number(s.secondMoments[2]) + ")";
    };
    auto matrix = [](const std::array<double, 3>& a) {
        std::string text = "[";
        text += number(a[0]) + " " + number(a[1]) + "; " + number(a[1]) + " " + number(a[2]) + "]";
        return text;
    };

    out << "specaa diagnose: " << o.file.filename().string() << " " << o.entry << " (lean-map, " << languageName(o.language) << " "
        << precisionName(o.precision) << ") against specaaNormalMapCovarianceAlpha2 on " << context.info().name << ", " << samples.size()
        << " inputs\n";

    std::vector<std::string> words;
    const std::size_t nonFinite = std::count(finite.begin(), finite.end(), 0);
    if (nonFinite)
        words.push_back("[nan-inf] NaN or Inf outputs on " + std::to_string(nonFinite) + " of " + std::to_string(samples.size()) + " inputs");
    // The contract: a flat map (no spread) adds nothing; the term is a symmetric matrix, and positive
    // semidefinite on every input, the rounded moments included (else it narrows the lobe somewhere).
    Clause flat{"gives a term where the map is flat (the second moments are the mean's square: no spread, so no term)"};
    Clause symmetry{"returns a matrix that is not symmetric"};
    Clause semidefinite{"returns a term that is not positive semidefinite (it narrows the lobe in some direction)"};
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (!finite[i]) continue;
        const std::string example = describe(i) + ": yours " + matrix(port[i]);
        const double scale = scaleOf(samples[i], model[i]);
        const auto& a = port[i];
        const double slack = t.relative * scale + t.floor;
        flat.record(samples[i].flat && !close(a, {0, 0, 0}, scale), example);
        symmetry.record(!symmetric[i], example);
        semidefinite.record(a[0] < -slack || a[2] < -slack || a[1] * a[1] > (std::max(a[0], 0.0) + slack) * (std::max(a[2], 0.0) + slack), example);
    }
    addContractWords(words, {&flat, &symmetry, &semidefinite});

    // The hypotheses, the constant fitted from the inputs that describe a spread (their trace).
    std::vector<double> ratios;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const double trace = model[i][0] + model[i][2];
        if (finite[i] && trace > 1e-6 && scaleOf(samples[i], model[i]) < 100 * trace) ratios.push_back(2 * (port[i][0] + port[i][2]) / trace);
    }
    std::vector<double> constants{2, 1, 0.5, 4};
    const double fitted = upperMedian(std::move(ratios));
    if (std::isfinite(fitted) && fitted > 0 &&
        std::none_of(constants.begin(), constants.end(), [&](double c) { return std::abs(c - fitted) < 1e-3 * c; })) {
        constants.push_back(fitted);
    }
    std::vector<LeanHypothesis> hypotheses;
    for (double constant : constants) {
        for (bool centred : {true, false}) {
            for (bool varianceClamp : {true, false}) {
                for (bool covarianceClamp : {true, false}) {
                    for (int sign : {1, 0, -1}) {
                        for (bool swapped : {false, true}) hypotheses.push_back({constant, centred, varianceClamp, covarianceClamp, sign, swapped});
                    }
                }
            }
        }
    }
    const std::size_t finiteCount = samples.size() - nonFinite;
    const auto [best, bestExplained] = closestHypothesis(hypotheses, samples.size(), [&](const LeanHypothesis& h, std::size_t i) {
        const auto predicted = predictLean(h, samples[i]);
        return finite[i] && close(port[i], predicted, scaleOf(samples[i], predicted));
    });
    const std::vector<std::string> bugs = leanDeviationWords(*best);
    addVerdictWords(words, bugs, bestExplained, finiteCount, "LEAN term", messages);
    if (words.empty()) {
        out << "matches within " << static_cast<long long>(std::ceil(portUlp)) << " ulp of the second moments' size, against the double-precision "
            << "model (the shipped function on this device: " << static_cast<long long>(std::ceil(shippedUlp)) << " ulp)\n";
        return kExitPassed;
    }
    printDeviation(out, "specaaNormalMapCovarianceAlpha2", words, bugs, bestExplained == finiteCount);
    // The inputs that show it: the four largest departures from the shipped term.
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto departure = [&](std::size_t i) {
        if (!finite[i]) return HUGE_VAL;
        double d = 0;
        for (int e = 0; e < 3; ++e) d = std::max(d, std::abs(port[i][e] - model[i][e]));
        return d / (scaleOf(samples[i], model[i]) + t.floor);
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return departure(a) > departure(b); });
    out << "shown by:\n";
    for (std::size_t k = 0; k < std::min<std::size_t>(4, order.size()) && departure(order[k]) > t.relative; ++k) {
        const std::size_t i = order[k];
        out << "  " << describe(i) << ": shipped " << matrix(model[i]) << ", yours " << matrix(port[i]) << "\n";
    }
    return kExitFailed;
}

} // namespace specaa::diagnosis
