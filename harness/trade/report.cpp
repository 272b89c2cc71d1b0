#include "trade/report.hpp"

#include "common/error.hpp"
#include "trade/model.hpp"
#include "trade/passes.hpp"
#include "trade/taa.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

extern char** environ;

namespace specaa::trade {

using nlohmann::json;

namespace {

// "id (1.16x), id (1.2x)" or "none".
std::string standingsText(const std::vector<Standing>& standings)
{
    if (standings.empty()) return "none";
    std::ostringstream text;
    text << std::setprecision(3);
    for (const Standing& s : standings) text << (&s == &standings.front() ? "" : ", ") << s.variant << " (" << s.cost << "x)";
    return text.str();
}

json standingJson(const Standing& s)
{
    return {{"variant", s.variant},
            {"cost", s.cost},
            {"rmseMargins", s.shortfalls.rmse},
            {"flickerMargins", s.shortfalls.flicker},
            {"biasMargins", s.shortfalls.bias},
            {"within", s.shortfalls.within()}};
}

json adviceJson(const Advice& a)
{
    json within = json::array();
    for (const Standing& s : a.withinMargins) within.push_back(standingJson(s));
    json measured = json::array();
    for (const Standing& s : a.measured) measured.push_back(standingJson(s));
    return {{"variant", a.variant},
            {"reason", a.reason},
            {"withinMargins", within},
            {"bestShippedFilter", a.bestShipped ? standingJson(*a.bestShipped) : json(nullptr)},
            {"measuredOnly", measured}};
}

// The fragment executable's register and instruction counts, where the driver names them so
// (VK_KHR_pipeline_executable_properties names are the driver's own); -1 when absent.
std::pair<double, double> registersAndInstructions(const VariantResult& v)
{
    double registers = -1, instructions = -1;
    for (const PipelineStatistic& s : v.statistics) {
        std::string name = s.name;
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (registers < 0 && name.find("register") != std::string::npos) registers = s.value;
        if (instructions < 0 && name.find("instruction") != std::string::npos) instructions = s.value;
    }
    return {registers, instructions};
}

json figuresJson(const Figures& f, const ReferenceFigures& reference)
{
    return {{"rmseToneMapped", f.rmseToneMapped},
            {"rmseToneMappedNoiseFree", noiseFreeRmse(f, reference)},
            {"rmseLinear", f.rmseLinear},
            {"flicker", f.flicker},
            {"excessFlicker", f.flicker - reference.flicker},
            {"bias", f.bias}};
}

json referenceJson(const ReferenceFigures& r)
{
    return {{"noiseToneMapped", r.noiseToneMapped},   {"noiseLinear", r.noiseLinear}, {"flicker", r.flicker},
            {"flickerWithNoise", r.flickerWithNoise}, {"meanLinear", r.meanLinear},   {"meanLinearFirstFrame", r.meanLinearFirstFrame}};
}

// The Python that draws the plot: SPECAA_PYTHON, else Debian's, else the first on PATH.
std::string plotPython()
{
    const char* configured = std::getenv("SPECAA_PYTHON");
    return configured ? configured : (std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
}

// Runs python with `arguments`; its exit status (-1 when it could not start or was killed).
int runPython(std::vector<std::string> arguments)
{
    std::string python = plotPython();
    std::vector<char*> argv{python.data()};
    for (std::string& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    std::cout.flush(); // the report so far before the script's own line, not interleaved with it
    pid_t pid = 0;
    if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

std::string shortfallText(const Standing& s)
{
    std::ostringstream text;
    text << std::showpos << std::setprecision(2) << "RMSE " << s.shortfalls.rmse << ", flicker " << s.shortfalls.flicker << ", bias "
         << s.shortfalls.bias << " margins";
    return text.str();
}

void printScene(const SceneResult& result, const TradeOptions& options, std::ostream& out)
{
    const ReferenceFigures& reference = result.reference.front();
    out << "\nscene " << result.scene.name << (result.scene.about.empty() ? "" : ": " + result.scene.about) << "\n";
    out << std::setprecision(3);
    if (result.scene.model) {
        out << "  " << result.scene.model->indices.size() / 3 << " triangles; maps prefiltered and uploaded in " << result.mapSeconds
            << " s; accuracy passes (reference, " << result.variants.size() << " variants" << (options.taa ? ", TAA" : "") << ") in "
            << result.accuracySeconds << " s\n";
    }
    out << std::setprecision(4);
    out << "  reference " << options.referenceSamples
        << " spp, noise of one half (RMSE of two half-sample estimates / sqrt 2): " << reference.noiseToneMapped << " tone-mapped, "
        << reference.noiseLinear << " linear; flicker " << reference.flicker << " without its noise (" << reference.flickerWithNoise
        << " measured)\n";
    out << "  over all " << options.frames << " frames: RMSE tm: tone-mapped x/(1+x); RMSE lin: linear radiance; flicker: mean temporal std"
        << " (tone-mapped); excess = variant - reference; bias: mean / reference mean (linear);\n"
        << "  NaN px: NaN/Inf pixels over all frames, set black before the metrics\n";
    const auto& timings = baseline(result).timings;
    out << "  " << std::left << std::setw(32) << "variant" << std::right << std::setw(9) << "RMSE tm" << std::setw(11) << "RMSE lin" << std::setw(9)
        << "flicker" << std::setw(9) << "excess" << std::setw(7) << "bias" << std::setw(8) << "SPIR-V" << std::setw(7) << "NaN px";
    for (const Timing& t : timings) out << std::setw(12) << ("t " + std::to_string(t.width) + "x" + std::to_string(t.height));
    const bool statistics = !baseline(result).statistics.empty();
    if (statistics) out << std::setw(7) << "regs" << std::setw(8) << "instr";
    out << "\n";
    for (const VariantResult& v : result.variants) {
        if (v.variant->family == Family::Calibration) continue; // the calibration's own table follows the run
        const Figures& f = v.regions.front();
        char line[256];
        std::snprintf(line, sizeof line, "  %-32s%9.4f%11.4g%9.4f%+9.4f%7.3f%+8d%7d", v.variant->label.c_str(), f.rmseToneMapped, f.rmseLinear,
                      f.flicker, f.flicker - reference.flicker, f.bias, filterArithmetic(result, v), v.nonFinitePixels);
        out << line;
        for (const Timing& t : v.timings) {
            std::snprintf(line, sizeof line, "%11.3fx", t.ratio);
            out << line;
        }
        if (statistics) {
            const auto [registers, instructions] = registersAndInstructions(v);
            std::snprintf(line, sizeof line, "%7.0f%8.0f", registers, instructions);
            out << line;
        }
        out << "\n";
    }
    if (!timings.empty()) {
        out << "  time: median of " << options.timingFrames << " frames, ratio to no filtering (" << std::setprecision(4);
        for (const Timing& t : timings) out << t.width << "x" << t.height << ": " << t.medianNs / 1e6 << " ms ";
        out << "unfiltered); SPIR-V: arithmetic instructions of the filter after spirv-opt -O (variant - unfiltered)\n";
    }
    if (statistics)
        out << "  regs, instr: the fragment executable's register and instruction counts (VK_KHR_pipeline_executable_properties; -1: not reported)\n";
    bool anyTaa = false;
    for (const VariantResult& v : result.variants) anyTaa = anyTaa || v.taa.has_value();
    if (anyTaa) {
        out << "  under TAA (blend " << options.taaBlend << ", Halton 2,3 jitter over " << kTaaJitterPeriod << " frames, " << kTaaWarmupFrames
            << " warm-up frames, history reprojected and clamped to the 3x3 YCoCg box): without / with TAA\n";
        for (const VariantResult& v : result.variants) {
            if (!v.taa) continue;
            const Figures& f = v.regions.front();
            char line[256];
            std::snprintf(line, sizeof line, "  %-32s RMSE tm %.4f / %.4f  flicker %.4f / %.4f  excess %+.4f / %+.4f  bias %.3f / %.3f\n",
                          v.variant->label.c_str(), f.rmseToneMapped, v.taa->rmseToneMapped, f.flicker, v.taa->flicker, f.flicker - reference.flicker,
                          v.taa->flicker - reference.flicker, f.bias, v.taa->bias);
            out << line;
        }
    }
    out << "  choose: " << result.advice.front().variant << " (margin " << options.margin * 100 << "%): " << result.advice.front().reason << "\n";
    const Advice& advice = result.advice.front();
    out << "  within all three margins: " << standingsText(advice.withinMargins) << "\n";
    if (advice.bestShipped) {
        out << "  shipped filter " << (advice.bestShipped->shortfalls.within() ? "within the margins, cheapest: " : "least outside: ")
            << advice.bestShipped->variant << " (" << std::setprecision(3) << advice.bestShipped->cost << "x): " << shortfallText(*advice.bestShipped)
            << "\n";
    }
    for (const Standing& m : advice.measured) out << "  measured only (not advised): " << m.variant << ": " << shortfallText(m) << "\n";
    for (std::size_t r = 1; r < result.regions.size(); ++r) {
        out << "  material " << result.regions[r].name << ": choose " << result.advice[r].variant << ": " << result.advice[r].reason << "\n";
    }
}

json toJson(const SceneResult& result)
{
    json scene = {{"name", result.scene.name},
                  {"about", result.scene.about},
                  {"anisotropicMaterial", result.scene.anisotropic()},
                  {"normalMapped", result.scene.normalMapped()},
                  {"tangentFrameBroken", result.scene.tangentBroken},
                  {"exposure", result.scene.exposure},
                  {"reference", referenceJson(result.reference.front())},
                  {"advice", adviceJson(result.advice.front())}};
    // A model's wall-clock costs (docs/trade.md, "What it costs"); the analytic scenes' reports stay
    // a function of the scene and the device alone.
    if (result.scene.model) scene["seconds"] = {{"maps", result.mapSeconds}, {"accuracy", result.accuracySeconds}};
    if (result.regions.size() > 1) {
        json materials = json::array();
        for (std::size_t r = 1; r < result.regions.size(); ++r) {
            const Material& m = result.scene.materials[result.regions[r].material];
            materials.push_back(
                {{"name", result.regions[r].name},
                 {"anisotropic", m.anisotropic()},
                 {"normalMapped", m.hasNormalMap()},
                 {"pixels", std::count_if(result.regions[r].mask.begin(), result.regions[r].mask.end(), [](unsigned char x) { return x != 0; })},
                 {"reference", referenceJson(result.reference[r])},
                 {"advice", adviceJson(result.advice[r])}});
        }
        scene["materials"] = materials;
    }
    json variants = json::array();
    for (const VariantResult& v : result.variants) {
        if (v.variant->family == Family::Calibration) continue; // under "calibration", below
        json timings = json::array();
        for (const Timing& t : v.timings) {
            timings.push_back({{"width", t.width}, {"height", t.height}, {"medianNs", t.medianNs}, {"ratio", t.ratio}});
        }
        json statistics = json::object();
        for (const PipelineStatistic& s : v.statistics) statistics[s.name] = s.value;
        json entry = figuresJson(v.regions.front(), result.reference.front());
        entry["id"] = v.variant->id;
        entry["label"] = v.variant->label;
        entry["family"] = familyName(v.variant->family);
        entry["nonFinitePixels"] = v.nonFinitePixels;
        entry["spirv"] = {{"arithmetic", v.spirv.arithmetic},
                          {"derivatives", v.spirv.derivatives},
                          {"total", v.spirv.total},
                          {"filterArithmetic", filterArithmetic(result, v)}};
        entry["timing"] = timings;
        entry["pipelineStatistics"] = statistics;
        if (v.taa) entry["taa"] = figuresJson(*v.taa, result.reference.front());
        if (result.regions.size() > 1) {
            json materials = json::array();
            for (std::size_t r = 1; r < result.regions.size(); ++r) {
                json m = figuresJson(v.regions[r], result.reference[r]);
                m["name"] = result.regions[r].name;
                materials.push_back(m);
            }
            entry["materials"] = materials;
        }
        variants.push_back(entry);
    }
    scene["variants"] = variants;
    if (!result.advice.front().calibration.empty()) {
        json calibration = json::array();
        std::size_t next = 0;
        for (const VariantResult& v : result.variants) {
            if (v.variant->family != Family::Calibration) continue;
            json entry = figuresJson(v.regions.front(), result.reference.front());
            entry["id"] = v.variant->id;
            entry["shading"] = v.variant->glslShade;
            entry["sigma2Scale"] = v.variant->calibrationSigma2Scale;
            entry["kappa"] = v.variant->calibrationKappa;
            entry["standing"] = standingJson(result.advice.front().calibration[next++]);
            calibration.push_back(entry);
        }
        scene["calibration"] = calibration;
    }
    return scene;
}

void checkPlotPython()
{
    if (runPython({"-c", "import matplotlib"}) != 0) {
        throw Error("--plot needs matplotlib for " + plotPython() + " (apt-get install python3-matplotlib, or set SPECAA_PYTHON)");
    }
}

void runPlot(const std::filesystem::path& root, const std::filesystem::path& jsonPath, const std::filesystem::path& outputDirectory)
{
    const std::string script = (root / "harness" / "trade" / "plot_trade.py").string();
    if (runPython({script, jsonPath.string(), outputDirectory.string()}) != 0) throw Error("--plot: plot_trade.py failed");
}

// --calibrate's summary: the one grid setting that puts the most scenes within all three margins
// (ties: the smallest mean of the worst figures, in margins), and each scene's best setting.
json printCalibration(const std::vector<SceneResult>& results, const std::vector<Variant>& grid, std::ostream& out)
{
    struct Score {
        int within = 0;
        double medianWorst = 0; // the median over the scenes of the worst figure, in margins
    };
    std::vector<Score> scores(grid.size());
    for (std::size_t g = 0; g < grid.size(); ++g) {
        std::vector<double> worst;
        for (const SceneResult& r : results) {
            const std::vector<Standing>& standings = r.advice.front().calibration;
            if (g >= standings.size()) continue;
            scores[g].within += standings[g].shortfalls.within();
            worst.push_back(standings[g].shortfalls.worst());
        }
        scores[g].medianWorst = worst.empty() ? 0.0 : medianOf(worst);
    }
    std::vector<std::size_t> order(grid.size());
    for (std::size_t g = 0; g < order.size(); ++g) order[g] = g;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return scores[a].within != scores[b].within ? scores[a].within > scores[b].within : scores[a].medianWorst < scores[b].medianWorst;
    });
    out << "\ncalibration (isotropic kernel, " << grid.size() << " settings, against each scene's margins above):\n";
    out << "  best across the scenes:\n";
    json global = json::array();
    for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) {
        const std::size_t g = order[k];
        out << "    " << std::left << std::setw(30) << grid[g].id << std::right << " within in " << scores[g].within << " of " << results.size()
            << ", median worst figure " << std::showpos << std::setprecision(2) << scores[g].medianWorst << std::noshowpos << " margins\n";
        global.push_back({{"id", grid[g].id}, {"scenesWithin", scores[g].within}, {"medianWorstMargins", scores[g].medianWorst}});
    }
    out << "  best per scene:\n";
    json perScene = json::object();
    for (const SceneResult& r : results) {
        const std::vector<Standing>& standings = r.advice.front().calibration;
        if (standings.empty()) continue;
        const auto best = std::min_element(standings.begin(), standings.end(),
                                           [](const Standing& a, const Standing& b) { return a.shortfalls.worst() < b.shortfalls.worst(); });
        out << "    " << r.scene.name << ": " << best->variant << ": " << shortfallText(*best) << "\n";
        perScene[r.scene.name] = standingJson(*best);
    }
    return {{"bestAcrossScenes", global}, {"bestPerScene", perScene}};
}

} // namespace specaa::trade
