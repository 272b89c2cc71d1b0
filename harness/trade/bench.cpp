#include "trade/bench.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/version.hpp"
#include "gpu/device.hpp"
#include "gpu/options.hpp"
#include "trade/maps.hpp"
#include "trade/metrics.hpp"
#include "trade/passes.hpp"
#include "trade/renderer.hpp"
#include "trade/scene.hpp"
#include "trade/spirv_count.hpp"
#include "trade/variants.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace specaa::trade {

namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
// The forward-shading lights sit on a cone of this half-angle around the scene's light, evenly in
// azimuth, each with 1/N of its irradiance (one light: the scene's own).
constexpr double kLightConeRadians = 30.0 * kPi / 180.0;

// The compute pass against the fragment pass, per pixel of a quad that lies wholly on the surface.
// Both evaluate the same expressions of the same inputs and differ only in how the compiler
// contracts and orders them, and in derivatives, equal by construction (right minus left within
// the quad). Rounding of ~300 fp32 operations at 2^-24 relative each, amplified by at most the
// specular lobe's sensitivity to alpha2, stays well inside 1e-3 relative; a wrong quad layout or a
// difference across the wrong lanes changes filtered pixels by their whole widening (10% to 100x).
constexpr double kComputeRelativeTolerance = 1e-3;
// The fp16 twins round their ~40 filter operations at 2^-11 each: a contraction that differs
// between the passes moves alpha2 by a few fp16 ulp (~2e-3 relative), and the lobe's peak moves by
// up to a few times that: 1e-2 relative, still a tenth of the smallest widening a wrong quad makes.
constexpr double kComputeRelativeToleranceFp16 = 1e-2;

struct BenchVariant {
    Variant variant;      // a row of the trade table, or an fp16 twin of one
    std::string defines;  // extra shader defines (fp16)
    std::string fp32Twin; // for an fp16 twin: the id of its fp32 variant
};

// The defines of pixel.glsl's light loop: the cone's axis (the scene's light) and two vectors
// perpendicular to it scaled by tan of the cone's half-angle (one light: the axis alone), and the
// rotation between neighbouring azimuths.
std::string lightDefines(const Scene& scene, std::uint32_t count, bool perLight)
{
    const Vec3& axis = scene.lightDirection;
    const double length = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double a[3] = {axis[0] / length, axis[1] / length, axis[2] / length};
    double u[3] = {-a[1], a[0], 0.0};
    double uLength = std::hypot(u[0], u[1]);
    if (uLength < 1e-6) u[0] = 1, u[1] = 0, uLength = 1;
    for (double& c : u) c /= uLength;
    double v[3] = {a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2], a[0] * u[1] - a[1] * u[0]};
    const double spread = count == 1 ? 0.0 : std::tan(kLightConeRadians);
    for (int c = 0; c < 3; ++c) u[c] *= spread, v[c] *= spread;
    auto vec3Text = [](const double* d) {
        char text[96];
        std::snprintf(text, sizeof text, "vec3(%.9g, %.9g, %.9g)", d[0], d[1], d[2]);
        return std::string(text);
    };
    char step[64];
    std::snprintf(step, sizeof step, "vec2(%.9g, %.9g)", std::cos(2.0 * kPi / count), std::sin(2.0 * kPi / count));
    return "#define TRADE_LIGHT_COUNT " + std::to_string(count) + "\n#define TRADE_LIGHT_AXIS_WS " + vec3Text(a) + "\n#define TRADE_LIGHT_U_WS " +
           vec3Text(u) + "\n#define TRADE_LIGHT_V_WS " + vec3Text(v) + "\n#define TRADE_LIGHT_STEP " + step + "\n#define TRADE_PER_LIGHT_VARIANT " +
           (perLight ? "1" : "0") + "\n";
}

const Variant& variantById(const std::string& id)
{
    for (const Variant& v : variantTable()) {
        if (v.id == id) return v;
    }
    throw Error("internal: no variant " + id);
}

// none, 2x2 supersampling, every shipped filter, and where the device has fp16 arithmetic the fp16
// twins of the isotropic and the practical anisotropic filter.
std::vector<BenchVariant> benchVariants(bool float16)
{
    std::vector<BenchVariant> chosen;
    for (const Variant& v : variantTable()) {
        if (v.family == Family::None || v.family == Family::Shipped || v.id == "ss2x2") chosen.push_back({v, "", ""});
    }
    if (float16) {
        const std::string enable = "#define SPECAA_ENABLE_FLOAT16 1\n";
        Variant isotropic = variantById("isotropic-jcgt"), anisotropic = variantById("anisotropic");
        isotropic.id += "-fp16", isotropic.label += ", fp16", isotropic.glslFunction = "variantIsotropicJcgtHalf";
        anisotropic.id += "-fp16", anisotropic.label += ", fp16", anisotropic.glslFunction = "variantAnisotropicPracticalHalf";
        chosen.push_back({isotropic, enable, "isotropic-jcgt"});
        chosen.push_back({anisotropic, enable, "anisotropic"});
    }
    return chosen;
}

// Arithmetic per pixel as the bound counts it: SPIR-V arithmetic, derivative and quad instructions
// after spirv-opt -O.
int arithmeticOf(const InstructionCounts& counts) { return counts.arithmetic + counts.derivatives + counts.quad; }

// The driver's binary size in bytes, where it reports one (recorded in the JSON, not used for the bound).
double binaryBytes(const std::vector<PipelineStatistic>& statistics)
{
    for (const PipelineStatistic& s : statistics) {
        if (s.name.find("Binary Size") != std::string::npos || s.name.find("binary size") != std::string::npos) return s.value;
    }
    return -1;
}

struct ComparedPasses {
    double maxRelative = 0;   // |compute - fragment| / max(|fragment|, 1e-3), over the compared pixels
    std::size_t compared = 0; // pixels of quads wholly on the surface
    std::size_t pixels = 0;
};

// RMSE of a's RGB against b's over the pixels both shade (alpha >= 0), relative to b's RMS there
// (metrics.hpp's rmse, against black for the RMS): how far a shading strays from a reference,
// whatever the scene's brightness. RGBA32F images of size x size.
double relativeRmse(const std::vector<float>& a, const std::vector<float>& b, std::uint32_t size)
{
    const int side = static_cast<int>(size);
    PixelMask shaded(std::size_t{size} * size);
    for (std::size_t p = 0; p < shaded.size(); ++p) shaded[p] = a[4 * p + 3] >= 0 && b[4 * p + 3] >= 0;
    const Image reference = linearImage(b, side, side);
    const Image black{side, side, std::vector<float>(reference.rgb.size(), 0.0F)};
    const double scale = rmse(reference, black, shaded);
    return scale > 0 ? rmse(linearImage(a, side, side), reference, shaded) / scale : 0;
}

ComparedPasses comparePasses(const std::vector<float>& fragment, const std::vector<float>& compute, std::uint32_t size)
{
    ComparedPasses result;
    result.pixels = std::size_t{size} * size;
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            bool wholeQuad = true;
            for (std::uint32_t i = 0; i < 4; ++i) {
                const std::size_t q = (std::size_t{(y & ~1U) + (i >> 1)} * size + (x & ~1U) + (i & 1)) * 4;
                wholeQuad = wholeQuad && fragment[q + 3] >= 0 && compute[q + 3] >= 0;
            }
            if (!wholeQuad) continue;
            ++result.compared;
            const std::size_t p = (std::size_t{y} * size + x) * 4;
            for (int c = 0; c < 3; ++c) {
                const double f = fragment[p + c], k = compute[p + c];
                const double relative = std::isfinite(f) && std::isfinite(k) ? std::abs(k - f) / std::max(std::abs(f), 1e-3) : INFINITY;
                result.maxRelative = std::max(result.maxRelative, relative);
            }
        }
    }
    return result;
}

std::string formatNumber(double value, int decimals)
{
    char text[48];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

} // namespace

int runBench(const BenchOptions& options, const CompileRecipe& recipe, std::ostream& out)
{
    const auto started = std::chrono::steady_clock::now();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> sizes;
    for (const std::string& text : options.sizes) sizes.push_back(parseTimingSize("--size", text));
    if (sizes.empty() || sizes.size() > 4) throw Error("--size: one to four sizes");
    if (options.lightCounts.size() > 4) throw Error("--lights: at most four light counts");
    for (std::uint32_t count : options.lightCounts) {
        if (count < 1 || count > 256) throw Error("--lights: each count in [1, 256]");
    }
    if (options.fp32LanesPerClock > 0 && options.clockMhz <= 0) throw Error("--fp32-lanes needs --clock-mhz (the arithmetic bound)");
    if (!options.gpu.empty() && options.clockMhz <= 0) throw Error("--gpu needs --clock-mhz (the class bound)");
    if (options.clockMhz > 0 && options.fp32LanesPerClock <= 0 && options.gpu.empty()) {
        throw Error("--clock-mhz: give --fp32-lanes (the arithmetic bound), --gpu (the class bound) or both");
    }
    const ClassRates* rates = options.gpu.empty() ? nullptr : &classRatesByName(options.gpu);
    if (options.checkSize % 2) throw Error("--check-size: must be even (whole 2x2 quads)");
    if (!options.jsonPath.empty()) checkReportPath("--json", options.jsonPath.string());
    const std::filesystem::path& root = recipe.tree.root();
    std::vector<Scene> scenes;
    for (const std::string& entry : options.scenes) {
        scenes.push_back(loadSceneEntry(root, entry));
        requireImageFilesSupported(scenes.back());
    }
    const std::string fragmentText = readTradeShader(root), computeText = readTradeComputeShader(root);

    VulkanContext context({options.device, options.validation, true});
    Renderer renderer(context, recipe);
    const DeviceInfo& device = context.info();
    const bool bound = options.fp32LanesPerClock > 0;
    const double issuePerSecond = options.fp32LanesPerClock * options.clockMhz * 1e6;
    const std::vector<BenchVariant> variants = benchVariants(device.shaderFloat16);

    out << "specaa bench on " << device.name << " (" << device.driverName << " " << device.driverInfo << ")\n";
    if (device.deviceType == vk::to_string(vk::PhysicalDeviceType::eCpu)) out << "  a CPU device: read the times as ratios only\n";
    if (!device.shaderFloat16) out << "  fp16: the device has no shaderFloat16; the fp16 forms are not timed\n";
    out << "  median of " << options.frames << " frames per pass, passes interleaved frame by frame; fragment passes write RGBA16F "
        << "through a full-screen triangle, compute passes the same format through a storage image, 8x8 pixels per 64-lane workgroup\n";
    if (bound) {
        out << "  arithmetic bound: SPIR-V arithmetic instructions of the filter (variant - none, after spirv-opt -O) x pixels / ("
            << options.fp32LanesPerClock << " FP32 lanes x " << options.clockMhz << " MHz)\n";
    }
    if (rates) {
        out << "  class bound (" << rates->name << ", " << rates->multiprocessors << " SMs x " << options.clockMhz
            << " MHz): the filter's lane operations by unit (gpu/instruction_classes.hpp), the slowest unit's clocks per pixel x pixels / SMs; "
               "per SM and clock: FP32 "
            << rates->fp32 << ", FP16 " << rates->fp16 << ", special-function " << rates->special << ", integer/ALU " << rates->alu << ", conversion "
            << rates->conversions << ", shuffle " << rates->shuffles
            << " (CUDA C++ Programming Guide, throughput of native arithmetic instructions, compute capability 9.0)\n";
    }

    json report = {{"specaa", provenanceJson(root)},
                   {"device", device.name},
                   {"driver", device.driverName + " " + device.driverInfo},
                   {"deviceType", device.deviceType},
                   {"frames", options.frames},
                   {"fp32LanesPerClock", options.fp32LanesPerClock},
                   {"gpu", options.gpu},
                   {"clockMhz", options.clockMhz},
                   {"scenes", json::array()}};
    bool failed = false;

    for (const Scene& scene : scenes) {
        renderer.setTextures(sceneTextures(scene));
        // Scenes without maps feed the map-aware filters a synthetic map sample (pixel.glsl).
        const std::string sceneDefines = scene.normalMapped() ? "" : "#define TRADE_SYNTHETIC_MAP 1\n";
        json sceneJson = {{"name", scene.name}, {"variants", json::array()}, {"lights", json::array()}};
        out << "\n## " << scene.name << (scene.normalMapped() ? "" : " (map-aware filters fed a synthetic map sample)") << "\n";

        struct Row {
            const BenchVariant* variant;
            InstructionCounts fragmentCounts, computeCounts;
            const Renderer::Pipeline* fragment = nullptr;
            const Renderer::Pipeline* compute = nullptr;
            ComparedPasses check;
            std::vector<double> fragmentNs, computeNs; // per size
        };
        std::vector<Row> rows;
        for (const BenchVariant& bv : variants) {
            Row row{&bv, {}, {}, nullptr, nullptr, {}, {}, {}};
            const std::string defines = sceneDefines + bv.defines;
            const auto fragmentSpirv = compileVariantShader(recipe, fragmentText, scene, bv.variant, defines);
            const auto computeSpirv = compileVariantComputeShader(recipe, computeText, scene, bv.variant, Renderer::Target::Timing, defines);
            row.fragmentCounts = countOptimizedInstructions(fragmentSpirv);
            row.computeCounts = countOptimizedInstructions(computeSpirv);
            row.fragment = &renderer.createPipeline(fragmentSpirv, Renderer::Target::Timing);
            row.compute = &renderer.createComputePipeline(computeSpirv, Renderer::Target::Timing);
            // Both passes at a small size, read back: the compute pass must shade what the fragment pass shades.
            const auto& fragmentCheck = renderer.createPipeline(fragmentSpirv, Renderer::Target::Readback);
            const auto& computeCheck = renderer.createComputePipeline(
                compileVariantComputeShader(recipe, computeText, scene, bv.variant, Renderer::Target::Readback, defines), Renderer::Target::Readback);
            const FrameConstants frame = cameraFrame(1, 4);
            row.check = comparePasses(renderer.render(fragmentCheck, options.checkSize, options.checkSize, frame),
                                      renderer.render(computeCheck, options.checkSize, options.checkSize, frame), options.checkSize);
            rows.push_back(row);
        }
        for (const auto& [width, height] : sizes) {
            std::vector<const Renderer::Pipeline*> timed;
            for (const Row& row : rows) timed.push_back(row.fragment);
            for (const Row& row : rows) timed.push_back(row.compute);
            const auto ns = renderer.time(timed, width, height, options.frames);
            for (std::size_t i = 0; i < rows.size(); ++i) {
                rows[i].fragmentNs.push_back(medianOf(ns[i]));
                rows[i].computeNs.push_back(medianOf(ns[rows.size() + i]));
            }
        }

        // The check first: a compute pass that shades other pixels makes its timings meaningless.
        double worstCheck = 0;
        std::size_t fewestCompared = SIZE_MAX;
        bool checkPassed = true;
        for (const Row& row : rows) {
            const bool half = !row.variant->fp32Twin.empty();
            worstCheck = std::max(worstCheck, row.check.maxRelative);
            fewestCompared = std::min(fewestCompared, row.check.compared);
            checkPassed =
                checkPassed && row.check.compared > 0 && row.check.maxRelative <= (half ? kComputeRelativeToleranceFp16 : kComputeRelativeTolerance);
        }
        out << "compute pass against fragment pass at " << options.checkSize << "x" << options.checkSize << ": largest relative difference "
            << worstCheck << " over at least " << fewestCompared << " of " << options.checkSize * options.checkSize
            << " pixels (those of whole quads on the surface; bound " << kComputeRelativeTolerance << ", fp16 rows " << kComputeRelativeToleranceFp16
            << "): " << (checkPassed ? "same pixels" : "DIFFERENT: the timings below do not measure the same shading") << "\n";
        failed = failed || !checkPassed;

        const Row& none = rows.front();
        for (std::size_t s = 0; s < sizes.size(); ++s) {
            const auto [width, height] = sizes[s];
            const double pixels = double(width) * height;
            out << "\n"
                << width << "x" << height << ": no filtering takes " << formatNumber(none.fragmentNs[s] / 1e6, 3) << " ms (fragment), "
                << formatNumber(none.computeNs[s] / 1e6, 3) << " ms (compute)\n\n";
            out << "| variant | fragment +µs | fragment ns/px | compute +µs | compute ns/px | ALU/px |"
                << (bound ? " bound µs | compute / bound |" : "") << (rates ? " class bound µs | limited by | compute / class bound |" : "") << "\n";
            out << "| --- | --- | --- | --- | --- | --- |" << (bound ? " --- | --- |" : "") << (rates ? " --- | --- | --- |" : "") << "\n";
            for (const Row& row : rows) {
                if (&row == &none) continue;
                const double fragmentAdded = (row.fragmentNs[s] - none.fragmentNs[s]) / 1e3,
                             computeAdded = (row.computeNs[s] - none.computeNs[s]) / 1e3;
                // Supersampling loops over its samples: its static count is not its work per pixel.
                const bool straightLine = row.variant->variant.family != Family::Supersampling;
                const int alu = arithmeticOf(row.computeCounts) - arithmeticOf(none.computeCounts);
                out << "| `" << row.variant->variant.id << "` | " << formatNumber(fragmentAdded, 1) << " | "
                    << formatNumber(fragmentAdded * 1e3 / pixels, 4) << " | " << formatNumber(computeAdded, 1) << " | "
                    << formatNumber(computeAdded * 1e3 / pixels, 4) << " | " << (straightLine ? std::to_string(alu) : "loop") << " |";
                if (bound && !straightLine) {
                    out << " - | - |";
                } else if (bound) {
                    const double boundUs = alu * pixels / issuePerSecond * 1e6;
                    out << " " << formatNumber(boundUs, 1) << " | " << (boundUs > 0 ? formatNumber(computeAdded / boundUs, 2) + "×" : "-") << " |";
                }
                if (rates && !straightLine) {
                    out << " - | - | - |";
                } else if (rates) {
                    InstructionClasses filter = row.computeCounts.classes;
                    filter -= none.computeCounts.classes;
                    std::string limiting;
                    const double clocks = classClocksPerPixel(filter, *rates, &limiting);
                    const double classUs = clocks * pixels / (rates->multiprocessors * options.clockMhz * 1e6) * 1e6;
                    out << " " << formatNumber(classUs, 1) << " | " << limiting << " | "
                        << (classUs > 0 ? formatNumber(computeAdded / classUs, 2) + "×" : "-") << " |";
                }
                out << "\n";
            }
        }
        for (const Row& row : rows) {
            json entry = {{"id", row.variant->variant.id},
                          {"fp32Twin", row.variant->fp32Twin},
                          {"spirvFragment", {{"arithmetic", row.fragmentCounts.arithmetic}, {"derivatives", row.fragmentCounts.derivatives}}},
                          {"spirvCompute",
                           {{"arithmetic", row.computeCounts.arithmetic},
                            {"quad", row.computeCounts.quad},
                            {"classes",
                             {{"fp32", row.computeCounts.classes.fp32},
                              {"fp16", row.computeCounts.classes.fp16},
                              {"special", row.computeCounts.classes.special},
                              {"alu", row.computeCounts.classes.alu},
                              {"conversions", row.computeCounts.classes.conversions},
                              {"shuffles", row.computeCounts.classes.shuffles}}}}},
                          {"binaryBytesFragment", binaryBytes(Renderer::fragmentStatistics(*row.fragment))},
                          {"binaryBytesCompute", binaryBytes(Renderer::fragmentStatistics(*row.compute))},
                          {"check", {{"maxRelative", row.check.maxRelative}, {"comparedPixels", row.check.compared}, {"pixels", row.check.pixels}}},
                          {"timing", json::array()}};
            for (std::size_t s = 0; s < sizes.size(); ++s) {
                entry["timing"].push_back(
                    {{"width", sizes[s].first}, {"height", sizes[s].second}, {"fragmentNs", row.fragmentNs[s]}, {"computeNs", row.computeNs[s]}});
            }
            sceneJson["variants"].push_back(entry);
        }

        // Forward shading with N lights at the first size: none; the isotropic filter once per pixel;
        // the practical anisotropic filter once per light (its half vector is the light's, so its
        // derivatives too); and what a forward renderer can do instead, the anisotropic filter and
        // its projected-space (stable) form once per pixel, for the dominant light's half vector (the
        // cone's axis, the scene's light), the matrix shared by every light.
        if (!options.lightCounts.empty()) {
            const auto [width, height] = sizes.front();
            const double pixels = double(width) * height;
            struct LightVariant {
                const char* id;
                bool perLight;
                const char* words;
            };
            const std::vector<LightVariant> lightVariants{{"none", false, "no filtering"},
                                                          {"isotropic-jcgt", false, "isotropic, once per pixel"},
                                                          {"anisotropic", true, "anisotropic, once per light"},
                                                          {"anisotropic", false, "anisotropic, once per pixel (dominant light)"},
                                                          {"anisotropic-stable", false, "anisotropic-stable, once per pixel (dominant light)"}};
            constexpr std::size_t kPerLightRow = 2; // the exact filtering of every light, what the others are set against
            struct LightRow {
                std::uint32_t lights;
                const LightVariant* variant;
                const Renderer::Pipeline* fragment;
                const Renderer::Pipeline* compute;
                int alu;
                ComparedPasses check;     // as the variant rows: the compute pass shades what the fragment pass shades
                std::vector<float> image; // the fragment pass at the check size
            };
            std::vector<LightRow> lightRows;
            for (std::uint32_t count : options.lightCounts) {
                for (const LightVariant& lv : lightVariants) {
                    const Variant& v = variantById(lv.id);
                    const std::string defines = sceneDefines + lightDefines(scene, count, lv.perLight);
                    const auto fragmentSpirv = compileVariantShader(recipe, fragmentText, scene, v, defines);
                    const auto computeSpirv = compileVariantComputeShader(recipe, computeText, scene, v, Renderer::Target::Timing, defines);
                    const auto& fragmentCheck = renderer.createPipeline(fragmentSpirv, Renderer::Target::Readback);
                    const auto& computeCheck = renderer.createComputePipeline(
                        compileVariantComputeShader(recipe, computeText, scene, v, Renderer::Target::Readback, defines), Renderer::Target::Readback);
                    const FrameConstants frame = cameraFrame(1, 4);
                    std::vector<float> image = renderer.render(fragmentCheck, options.checkSize, options.checkSize, frame);
                    const ComparedPasses check =
                        comparePasses(image, renderer.render(computeCheck, options.checkSize, options.checkSize, frame), options.checkSize);
                    lightRows.push_back({count, &lv, &renderer.createPipeline(fragmentSpirv, Renderer::Target::Timing),
                                         &renderer.createComputePipeline(computeSpirv, Renderer::Target::Timing),
                                         arithmeticOf(countOptimizedInstructions(computeSpirv)), check, std::move(image)});
                }
            }
            double worstLightCheck = 0;
            bool lightCheckPassed = true;
            for (const LightRow& row : lightRows) {
                worstLightCheck = std::max(worstLightCheck, row.check.maxRelative);
                lightCheckPassed = lightCheckPassed && row.check.compared > 0 && row.check.maxRelative <= kComputeRelativeTolerance;
            }
            out << "\nlight rows: compute pass against fragment pass at " << options.checkSize << "x" << options.checkSize
                << ": largest relative difference " << worstLightCheck << " (bound " << kComputeRelativeTolerance
                << "): " << (lightCheckPassed ? "same pixels" : "DIFFERENT: the light timings below do not measure the same shading") << "\n";
            failed = failed || !lightCheckPassed;
            std::vector<const Renderer::Pipeline*> timed;
            for (const LightRow& row : lightRows) timed.push_back(row.fragment);
            for (const LightRow& row : lightRows) timed.push_back(row.compute);
            const auto ns = renderer.time(timed, width, height, options.frames);
            out << "\nForward shading at " << width << "x" << height << ": N lights on a " << kLightConeRadians * 180 / kPi
                << "° cone; time of no filtering, what each filter adds (µs; ns per pixel), and its radiance against the anisotropic "
                << "filter once per light at " << options.checkSize << "x" << options.checkSize << " (RMSE relative to that image's RMS)\n\n";
            out << "| lights | shading | fragment | compute | compute / isotropic | RMSE against per light |\n";
            out << "| --- | --- | --- | --- | --- | --- |\n";
            const std::size_t group = lightVariants.size();
            for (std::size_t i = 0; i < lightRows.size(); i += group) {
                const LightRow& exact = lightRows[i + kPerLightRow];
                const double fragmentBase = medianOf(ns[i]), computeBase = medianOf(ns[lightRows.size() + i]);
                const double computeIsotropic = medianOf(ns[lightRows.size() + i + 1]) - computeBase;
                json lightsJson = {{"lights", lightRows[i].lights}, {"width", width}, {"height", height}, {"rows", json::array()}};
                for (std::size_t k = 0; k < group; ++k) {
                    const LightRow& row = lightRows[i + k];
                    const double fragmentAdded = medianOf(ns[i + k]) - fragmentBase,
                                 computeAdded = medianOf(ns[lightRows.size() + i + k]) - computeBase;
                    const double error = relativeRmse(row.image, exact.image, options.checkSize);
                    auto cell = [&](double added, double base) {
                        return k == 0 ? formatNumber(base / 1e6, 3) + " ms"
                                      : formatNumber(added / 1e3, 1) + " (" + formatNumber(added / pixels, 4) + ")";
                    };
                    out << "| " << row.lights << " | " << row.variant->words << " | " << cell(fragmentAdded, fragmentBase) << " | "
                        << cell(computeAdded, computeBase) << " | "
                        << (k == 0 || !(computeIsotropic > 0) ? std::string("-") : formatNumber(computeAdded / computeIsotropic, 1) + "×") << " | "
                        << formatNumber(error, 4) << " |\n";
                    lightsJson["rows"].push_back({{"variant", row.variant->id},
                                                  {"perLight", row.variant->perLight},
                                                  {"fragmentNs", medianOf(ns[i + k])},
                                                  {"computeNs", medianOf(ns[lightRows.size() + i + k])},
                                                  {"alu", row.alu},
                                                  {"relativeRmseAgainstPerLight", error},
                                                  {"checkMaxRelative", row.check.maxRelative}});
                }
                sceneJson["lights"].push_back(lightsJson);
            }
        }
        report["scenes"].push_back(sceneJson);
    }

    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    out << "\n" << scenes.size() << " scene(s) in " << formatNumber(seconds, 1) << " s\n";
    if (!options.jsonPath.empty()) {
        if (!writeReport([&] { writeTextFileAtomically("--json", options.jsonPath, report.dump(2) + "\n"); })) {
            failed = true;
        }
    }
    if (!context.validationMessages().empty()) {
        out << "validation: " << context.validationMessages().size() << " message(s): the run fails\n";
        failed = true;
    }
    return failed ? 1 : 0;
}

Command addBenchCommand(CLI::App& app)
{
    auto options = std::make_shared<BenchOptions>();
    CLI::App* command =
        app.add_subcommand("bench", "time the filters in the trade's shading pass as fragment and compute passes, against the arithmetic bound");
    command->add_option("--device", options->device, "Vulkan device: index or part of its name (default: the first)");
    command->add_flag("--validation", options->validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    command->add_option("--scene", options->scenes, "built-in scenes or scene files (repeatable; default sparkle)");
    command->add_option("--size", options->sizes, "time at WIDTHxHEIGHT (repeatable, at most 4; default 3840x2160 7680x4320)");
    command->add_option("--lights", options->lightCounts,
                        "forward shading with these light counts at the first size (default 1 8 64; each in [1, 256])");
    command->add_option("--frames", options->frames, "timed frames per pass, median, [1, 1000] (default 20)")->check(CLI::Range(1U, 1000U));
    command
        ->add_option("--check-size", options->checkSize,
                     "the compute pass is checked against the fragment pass at SIZE x SIZE, even, [16, 512] (default 64)")
        ->check(CLI::Range(16U, 512U));
    command
        ->add_option("--fp32-lanes", options->fp32LanesPerClock,
                     "the arithmetic bound: FP32 lanes of the whole device (e.g. H100 SXM5: 132 SMs x 128 = 16896)")
        ->check(CLI::Range(1.0, 1e7));
    command->add_option("--clock-mhz", options->clockMhz, "the bounds: the shader clock while timing, MHz")->check(CLI::Range(1.0, 1e5));
    command->add_option("--gpu", options->gpu, "the class bound: the device's per-SM rates by name (" + classRateNames() + "; needs --clock-mhz)");
    command->add_option("--json", options->jsonPath, "also write the machine-readable report to this file")->check(nonEmpty());
    addShaderRootOption(*command, options->shaderRoot, "glsl/ and harness/trade/ (shaders, scenes), read at run time");
    return {command, [options] {
                return runBench(*options, ShaderOptions{options->shaderRoot}.resolve({Language::Glsl}), std::cout) == 0 ? kExitPassed : kExitFailed;
            }};
}

} // namespace specaa::trade
