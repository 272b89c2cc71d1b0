// Over 600 lines for one reason: the study loop (the options, the scenes, each stage of one scene and the run) reads top to bottom; its report is report.cpp.
#include "trade/trade.hpp"

#include "gpu/options.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "common/progress.hpp"
#include "common/version.hpp"
#include "trade/advice.hpp"
#include "trade/maps.hpp"
#include "trade/model.hpp"
#include "trade/taa.hpp"
#include "trade/metrics.hpp"
#include "trade/passes.hpp"
#include "trade/report.hpp"
#include "trade/scene_results.hpp"
#include "trade/renderer.hpp"
#include "trade/scene.hpp"
#include "trade/spirv_count.hpp"
#include "trade/variants.hpp"
#include "gpu/device.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace specaa::trade {

namespace {

using nlohmann::json;

// Bounds on the work one run may ask for (checked before any GPU work).
constexpr double kMaxReferenceShadings = 17179869184.0; // 2^34 reference samples over all frames of one scene
constexpr double kCostTie = 0.05;                       // advice: time ratios this close are a tie

// The advice for one region: the rule of advice.hpp, and why, from the material and the variant.
Advice advise(const SceneResult& result, std::size_t region, double margin)
{
    const ReferenceFigures& reference = result.reference[region];
    auto figures = [&](const VariantResult& v) -> const Figures& { return v.regions[region]; };
    // The candidates: every advisable variant; the calibration's and the measured-only diagnoses
    // are set against the candidates' margins without moving them.
    std::vector<AdviceCandidate> candidates;
    std::vector<const VariantResult*> candidateVariants;
    auto candidateOf = [&](const VariantResult& v) {
        const Figures& f = figures(v);
        return AdviceCandidate{f.rmseToneMapped, f.flicker, f.bias, costOf(result, v), filterArithmetic(result, v)};
    };
    for (const VariantResult& v : result.variants) {
        if (!advisable(*v.variant)) continue;
        candidates.push_back(candidateOf(v));
        candidateVariants.push_back(&v);
    }
    const bool anyFinite = std::any_of(candidates.begin(), candidates.end(), [](const AdviceCandidate& c) {
        return std::isfinite(c.rmseToneMapped) && std::isfinite(c.flicker) && std::isfinite(c.bias);
    });
    if (!anyFinite) return Advice{"none", "no variant has finite RMSE, flicker and bias", {}, std::nullopt, {}, {}};
    const AdviceReference adviceReference{reference.noiseToneMapped, reference.flicker};
    const AdviceChoice choice = chooseVariant(candidates, adviceReference, margin, kCostTie);
    std::vector<Standing> within, calibration, measured;
    std::optional<Standing> bestShipped;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const Standing standing{candidateVariants[i]->variant->id, candidates[i].cost, choice.shortfalls[i], candidates[i].spirv};
        if (standing.shortfalls.within()) within.push_back(standing);
        if (candidateVariants[i]->variant->family != Family::Shipped) continue;
        // Inside all three: the cheapest, by the advice's own rule (costs within kCostTie tie, won
        // by fewer SPIR-V instructions, then by the earlier row); else the least outside.
        auto better = [](const Standing& x, const Standing& y) {
            if (x.shortfalls.within() != y.shortfalls.within()) return x.shortfalls.within();
            if (!x.shortfalls.within()) return x.shortfalls.worst() < y.shortfalls.worst();
            if (std::abs(x.cost - y.cost) > kCostTie) return x.cost < y.cost;
            return x.spirv < y.spirv;
        };
        if (!bestShipped || better(standing, *bestShipped)) bestShipped = standing;
    }
    std::stable_sort(within.begin(), within.end(), [](const Standing& a, const Standing& b) { return a.cost < b.cost; });
    const AdviceMargins margins = adviceMargins(candidates, adviceReference, margin);
    for (const VariantResult& v : result.variants) {
        if (v.variant->family == Family::Calibration) calibration.push_back({v.variant->id, costOf(result, v), margins.of(candidateOf(v))});
        if (v.variant->measuredOnly) measured.push_back({v.variant->id, costOf(result, v), margins.of(candidateOf(v))});
    }
    const VariantResult* chosen = candidateVariants[choice.chosen];
    const VariantResult* bestRmse = candidateVariants[choice.bestRmse];
    const VariantResult* bestFlicker = candidateVariants[choice.bestFlicker];
    const VariantResult* bestBias = candidateVariants[choice.bestBias];
    std::string fallback;
    if (!choice.withinMargins) {
        std::ostringstream note;
        note << std::setprecision(2) << "No variant is within all three margins; named is the one whose worst figure is least outside its margin ("
             << choice.shortfall << " margins). ";
        fallback = note.str();
    }
    const Material& material = result.scene.materials[result.regions[region].material];
    const Variant& c = *chosen->variant;
    const Figures& f = figures(*chosen);
    std::ostringstream why;
    why << fallback << std::setprecision(3) << "RMSE " << noiseFreeRmse(f, reference) << " without the reference's noise (best "
        << noiseFreeRmse(figures(*bestRmse), reference) << ", " << bestRmse->variant->id << "), flicker " << f.flicker << " against the reference's "
        << reference.flicker << " (closest " << figures(*bestFlicker).flicker << ", " << bestFlicker->variant->id << "), bias " << f.bias
        << " (closest " << figures(*bestBias).bias << ", " << bestBias->variant->id << "), cost " << costOf(result, *chosen) << "x";
    why << (chosen->timings.empty() ? " (SPIR-V)" : " of the unfiltered pass") << ". ";
    const bool mapped = material.hasNormalMap();
    const bool mapTerm = mapped && c.usesMapVariance;
    // The reasons say "within the margins" only where the variant is; otherwise "nearest to them".
    const bool inside = choice.withinMargins;
    const char* standingWords = inside ? "within the margins" : "nearest the margins";
    if (c.family == Family::None) {
        why << (inside ? "It needs nothing: unfiltered shading is already within the margins; the normal varies slowly over a pixel here."
                       : "No filter improves on unfiltered shading here: it is the nearest the margins, and none is within them.");
    } else if (c.family == Family::Supersampling) {
        why << "No filter reaches the margins; only shading more samples does" << (inside ? "." : ", and even it stays outside.");
    } else if (mapTerm && !c.usesGeometricKernel) {
        why << "It needs the map's variance: the normal map's detail under the pixel, not the surface's curvature, is what aliases.";
    } else if (mapTerm) {
        why << "It needs the map's variance and the geometric kernel: both the map and the shading normal's change across the quad matter.";
    } else if (mapped) {
        why << "A normal map is present, yet the geometric kernel alone (the mapped normal differenced across the quad) is " << standingWords << ".";
    } else if (!material.anisotropic() && !c.anisotropicCapable) {
        why << "It needs the geometric kernel only: no anisotropic material, so a direction-independent kernel suffices.";
    } else if (!material.anisotropic()) {
        why << "No anisotropic material, yet a direction-dependent (half-vector) filter is the cheapest " << standingWords << ".";
    } else if (c.anisotropicCapable) {
        why << "It needs the anisotropic filter: a kernel that widens each direction separately pays off on this anisotropic material.";
    } else {
        why << "An isotropic kernel is " << standingWords << " even though the material is anisotropic.";
    }
    if (result.scene.tangentBroken) {
        why << (c.needsTangentFrame ? (inside ? " It reads the broken tangent frame and still passes." : " It reads the broken tangent frame.")
                                    : " The tangent frame is broken, and this variant does not read it.");
    }
    return {c.id, why.str(), within, bestShipped, calibration, measured};
}

std::vector<const Variant*> selectedVariants(const TradeOptions& options)
{
    std::vector<const Variant*> chosen;
    for (const std::string& id : options.variants) {
        const auto& table = variantTable();
        if (std::none_of(table.begin(), table.end(), [&](const Variant& v) { return v.id == id; })) {
            std::string ids;
            for (const Variant& v : table) ids += (ids.empty() ? "" : ", ") + v.id;
            throw Error("--variant: unknown id" + (id.size() <= 40 ? " " + id : std::string()) + " (ids: " + ids + ")");
        }
    }
    for (const Variant& v : variantTable()) {
        if (v.family == Family::None || options.variants.empty() ||
            std::find(options.variants.begin(), options.variants.end(), v.id) != options.variants.end()) {
            chosen.push_back(&v);
        }
    }
    return chosen;
}

std::vector<Scene> loadScenes(const TradeOptions& options, const std::filesystem::path& root)
{
    std::vector<std::string> requested = options.scenes;
    for (std::size_t i = 0; i < requested.size(); ++i) {
        if (std::find(requested.begin(), requested.begin() + std::ptrdiff_t(i), requested[i]) != requested.begin() + std::ptrdiff_t(i)) {
            throw Error("--scene " + quoteBounded(requested[i]) + " is named twice (each scene runs once, into its own folder)");
        }
    }
    const bool defaults = requested.empty() && options.models.empty();
    if (defaults) requested = builtinSceneNames();
    std::vector<Scene> scenes;
    std::string notRun;
    for (const std::string& entry : requested) {
        Scene scene = loadSceneEntry(root, entry);
        // The default set in a build without OpenImageIO: the scenes it can run, and a line on the rest.
        if (defaults && !imageFilesSupported() && readsImageFiles(scene)) {
            notRun += (notRun.empty() ? "" : ", ") + scene.name;
            continue;
        }
        requireImageFilesSupported(scene);
        scenes.push_back(std::move(scene));
    }
    if (options.models.empty() && (!options.camera.empty() || !options.light.empty() || options.modelRoughness > 0)) {
        throw Error("--camera, --light and --model-roughness are for --model");
    }
    for (const std::filesystem::path& file : options.models) {
        const auto started = std::chrono::steady_clock::now();
        auto model = std::make_shared<const Model>(loadModel(file));
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        scenes.push_back(sceneFromModel(model, {options.camera, options.light, options.modelRoughness}));
        const auto coated = std::count_if(model->materials.begin(), model->materials.end(), [](const ModelMaterial& m) { return m.coat != nullptr; });
        std::cout << "model " << model->name << ": " << model->indices.size() / 3 << " triangles, " << model->materials.size() << " material(s)"
                  << (coated ? ", " + std::to_string(coated) + " with a clear coat" : std::string())
                  << (model->camera && options.camera.empty() ? ", its own camera" : "") << ", read in " << std::setprecision(3) << seconds << " s\n";
        for (const std::string& note : model->notes) std::cout << "  note: " << note << "\n";
    }
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (scenes[i].name == scenes[j].name)
                throw Error("scenes " + quoteBounded(requested[j]) + " and " + quoteBounded(requested[i]) + " are both named " + scenes[i].name +
                            " (each scene writes into a folder of its name)");
        }
    }
    if (!notRun.empty()) std::cout << "not run (they read image files; this build has no OpenImageIO): " << notRun << "\n";
    return scenes;
}

// The output folder is made, and must be writable, before the device starts.
void prepareOutputFolder(const std::filesystem::path& directory)
{
    const std::string shown = quoteBounded(directory.string(), 120);
    std::error_code error;
    if (std::filesystem::exists(directory, error) && !std::filesystem::is_directory(directory, error)) {
        throw Error("--output " + shown + " is not a folder");
    }
    std::filesystem::create_directories(directory, error);
    if (error) throw Error("--output " + shown + ": cannot make it (" + error.message() + ")");
    if (access(directory.c_str(), W_OK | X_OK) != 0) throw Error("--output " + shown + ": not writable");
}

// A variant named with --variant that a scene leaves out (a map term on a scene without a map, an
// analytic-only diagnosis on a mapped one) is said, not skipped silently; one that no scene runs
// is an error.
void sayWhereNamedVariantsDoNotRun(const TradeOptions& options, const std::vector<Scene>& scenes, std::ostream& out)
{
    for (const std::string& id : options.variants) {
        const auto& table = variantTable();
        const Variant& v = *std::find_if(table.begin(), table.end(), [&](const Variant& candidate) { return candidate.id == id; });
        std::string notRun;
        std::size_t skipped = 0;
        for (const Scene& scene : scenes) {
            if (variantRunsOn(v, scene)) continue;
            notRun += (notRun.empty() ? "" : ", ") + scene.name;
            ++skipped;
        }
        if (skipped == 0) continue;
        const std::string why =
            v.needsNormalMap ? "it reads a normal map, which these scenes have none of" : "it is for the analytic scenes without maps, not meshes";
        if (skipped == scenes.size()) throw Error("--variant " + id + " runs on none of the scenes (" + why + ")");
        out << "variant " << id << " is not run on " << notRun << " (" << why << ")\n";
    }
}

// What every scene of one run shares.
struct Study {
    const TradeOptions& options;
    Renderer& renderer;
    const StatusLine& progress;
    const CompileRecipe& recipe;
    std::string shaderText; // trade.frag
    std::vector<const Variant*> variants;
    std::uint32_t strata; // the reference's K (K x K samples per pixel)
    std::vector<std::pair<std::uint32_t, std::uint32_t>> timingSizes;
};

// The variants a scene runs (runsOn).
std::vector<const Variant*> variantsFor(const Study& study, const Scene& scene)
{
    std::vector<const Variant*> chosen;
    for (const Variant* v : study.variants) {
        if (variantRunsOn(*v, scene)) chosen.push_back(v);
    }
    return chosen;
}

// The frame-0 images the files need.
struct Stills {
    Image referenceLinear, referenceToneMapped;
    std::vector<Image> linear, toneMapped; // per variant
};

// Compiles every variant and the reference for one scene; counts SPIR-V and captures statistics.
struct ScenePipelines {
    std::vector<const Renderer::Pipeline*> readback, timed; // per variant
    const Renderer::Pipeline* reference = nullptr;
};
ScenePipelines buildPipelines(const Study& study, const Scene& scene, SceneResult& result)
{
    ScenePipelines pipelines;
    // A mesh scene rasterises its triangles; its supersampling and reference accumulate passes.
    const bool mesh = scene.shape == Shape::Model;
    const std::vector<std::uint32_t> vertexSpirv =
        mesh ? compileModelVertexShader(study.recipe, study.recipe.tree.root(), scene) : std::vector<std::uint32_t>{};
    auto create = [&](const std::vector<std::uint32_t>& spirv, Renderer::Target target,
                      std::vector<std::vector<MeshSample>> samples) -> const Renderer::Pipeline& {
        return mesh ? study.renderer.createMeshPipeline(vertexSpirv, spirv, target, std::move(samples))
                    : study.renderer.createPipeline(spirv, target);
    };
    for (const Variant* v : variantsFor(study, scene)) {
        const std::vector<std::uint32_t> spirv = compileVariantShader(study.recipe, study.shaderText, scene, *v);
        VariantResult vr;
        vr.variant = v;
        vr.spirv = countOptimizedInstructions(spirv);
        const auto samples = mesh ? meshSupersampleSamples(*v, scene.sigma2) : std::vector<std::vector<MeshSample>>{};
        if (!samples.empty()) vr.passes = samples.front().size();
        pipelines.readback.push_back(&create(spirv, Renderer::Target::Readback, samples));
        if (study.options.timing) {
            pipelines.timed.push_back(&create(spirv, Renderer::Target::Timing, samples));
            vr.statistics = Renderer::fragmentStatistics(*pipelines.timed.back());
        }
        result.variants.push_back(vr);
    }
    pipelines.reference = &create(compileReferenceShader(study.recipe, study.shaderText, scene, study.strata), Renderer::Target::Readback,
                                  mesh ? meshReferenceSamples(study.strata, scene.sigma2) : std::vector<std::vector<MeshSample>>{});
    return pipelines;
}

// The regions the figures are given for: every pixel, and with several materials each material's
// pixels, by the material index the unfiltered pass writes to alpha at each pixel's centre in frame 0
// (the camera moves by at most a pixel, so a pixel on a stripe's edge may mix two materials later).
std::vector<Region> regionsOf(const Study& study, const Scene& scene, const ScenePipelines& pipelines)
{
    std::vector<Region> regions{{"all", {}, 0}};
    if (scene.materials.size() == 1) return regions;
    const std::vector<float> pixels =
        study.renderer.render(*pipelines.readback.front(), study.options.size, study.options.size, cameraFrame(0, study.options.frames));
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        Region region{scene.materials[m].name, PixelMask(pixels.size() / 4, 0), m};
        std::size_t covered = 0;
        for (std::size_t i = 0; i < region.mask.size(); ++i) covered += region.mask[i] = pixels[4 * i + 3] == float(m) ? 1 : 0;
        // A material no pixel centre shows (hidden, or smaller than a pixel) has no figures of its own.
        if (covered > 0) regions.push_back(std::move(region));
    }
    return regions;
}

// Sums over frames, per region, that become Figures.
struct FigureSums {
    double squaredToneMapped = 0, squaredLinear = 0, mean = 0;
};

// Renders --frames frames of the reference and every variant while the camera moves, and fills in
// RMSE, flicker, bias (each over every frame) and the reference's noise; returns frame 0's images.
Stills measureAccuracy(const Study& study, const Scene& scene, const ScenePipelines& pipelines, SceneResult& result, const std::string& where)
{
    const TradeOptions& options = study.options;
    const auto width = options.size, height = options.size;
    const std::size_t count = result.variants.size(), regions = result.regions.size();
    TemporalStatistics referenceTemporal;
    std::vector<TemporalStatistics> variantTemporal(count);
    std::vector<FigureSums> referenceSums(regions), noiseSums(regions);
    std::vector<double> referenceFirstMeans(regions);
    std::vector<std::vector<FigureSums>> variantSums(count, std::vector<FigureSums>(regions));
    Stills stills;
    stills.linear.resize(count);
    stills.toneMapped.resize(count);

    // TAA: the chosen variants, rendered again with a jitter and resolved frame by frame.
    struct TaaRun {
        std::size_t variant;
        TaaResolve resolve;
        TemporalStatistics temporal;
        FigureSums sums;
    };
    std::vector<TaaRun> taaRuns;
    if (options.taa) {
        for (std::size_t v = 0; v < count; ++v) {
            const std::string& id = result.variants[v].variant->id;
            if (std::find(kTaaVariantIds.begin(), kTaaVariantIds.end(), id) != kTaaVariantIds.end()) {
                taaRuns.push_back({v, TaaResolve(options.taaBlend), {}, {}});
            }
        }
    }
    auto renderJittered = [&](const TaaRun& run, std::uint32_t cameraIndex, std::uint32_t jitterIndex) {
        FrameConstants frame = cameraFrame(cameraIndex, options.frames);
        const std::array<float, 2> jitter = taaJitter(jitterIndex, kTaaJitterPeriod);
        frame.pixelOffset[0] += jitter[0];
        frame.pixelOffset[1] += jitter[1];
        Image image = linearImage(study.renderer.render(*pipelines.readback[run.variant], width, height, frame), int(width), int(height));
        blackenNonFinite(image);
        return image;
    };
    for (std::uint32_t k = 0; k < (taaRuns.empty() ? 0 : kTaaWarmupFrames); ++k) {
        study.progress.show(where + ": TAA warm-up, frame " + std::to_string(k + 1) + "/" + std::to_string(kTaaWarmupFrames));
        for (TaaRun& run : taaRuns) run.resolve.resolve(renderJittered(run, 0, k), {0.0, 0.0});
    }

    for (std::uint32_t f = 0; f < options.frames; ++f) {
        FrameConstants frame = cameraFrame(f, options.frames);
        study.progress.show(where + ": reference, frame " + std::to_string(f + 1) + "/" + std::to_string(options.frames));
        const ReferencePixels reference = renderReference(study.renderer, *pipelines.reference, width, height, frame);
        Image linear = linearImage(reference.full, int(width), int(height));
        if (blackenNonFinite(linear) > 0) {
            throw Error("scene " + scene.name + ": the reference has NaN or Inf pixels (a scene outside the model's contract)");
        }
        Image mapped = toneMapped(linear, scene.exposure);
        // --frame-images: what every figure is computed from, so that each can be recomputed.
        char frameName[24];
        std::snprintf(frameName, sizeof frameName, "-f%03u.exr", f);
        const std::filesystem::path frameFolder = options.outputDirectory / scene.name / "frames";
        if (options.frameImages) {
            std::filesystem::create_directories(frameFolder);
            writeLinearExr(frameFolder / (std::string("reference") + frameName), linear);
        }
        const Image halfA = linearImage(reference.halves[0], int(width), int(height)),
                    halfB = linearImage(reference.halves[1], int(width), int(height));
        const Image mappedA = toneMapped(halfA, scene.exposure), mappedB = toneMapped(halfB, scene.exposure);
        referenceTemporal.add(mapped);
        referenceTemporal.addNoise(mappedA, mappedB);
        for (std::size_t r = 0; r < regions; ++r) {
            const PixelMask& mask = result.regions[r].mask;
            const double noiseToneMapped = rmse(mappedA, mappedB, mask), noiseLinear = rmse(halfA, halfB, mask);
            noiseSums[r].squaredToneMapped += noiseToneMapped * noiseToneMapped;
            noiseSums[r].squaredLinear += noiseLinear * noiseLinear;
            const double mean = meanValue(linear, mask);
            referenceSums[r].mean += mean;
            if (f == 0) referenceFirstMeans[r] = mean;
        }
        frame.halfIndex = 0;
        study.progress.show(where + ": variants, frame " + std::to_string(f + 1) + "/" + std::to_string(options.frames));
        for (std::size_t v = 0; v < count; ++v) {
            Image variantLinear = linearImage(study.renderer.render(*pipelines.readback[v], width, height, frame), int(width), int(height));
            result.variants[v].nonFinitePixels += blackenNonFinite(variantLinear);
            if (options.frameImages) writeLinearExr(frameFolder / (result.variants[v].variant->id + frameName), variantLinear);
            Image variantMapped = toneMapped(variantLinear, scene.exposure);
            variantTemporal[v].add(variantMapped);
            for (std::size_t r = 0; r < regions; ++r) {
                const PixelMask& mask = result.regions[r].mask;
                const double errorToneMapped = rmse(variantMapped, mapped, mask), errorLinear = rmse(variantLinear, linear, mask);
                variantSums[v][r].squaredToneMapped += errorToneMapped * errorToneMapped;
                variantSums[v][r].squaredLinear += errorLinear * errorLinear;
                variantSums[v][r].mean += meanValue(variantLinear, mask);
            }
            if (f == 0) {
                stills.linear[v] = std::move(variantLinear);
                stills.toneMapped[v] = std::move(variantMapped);
            }
        }
        if (!taaRuns.empty()) {
            // The content now at pixel x was at x + (o_f - o_{f-1}) in the previous frame.
            const FrameConstants previous = cameraFrame(f == 0 ? 0 : f - 1, options.frames);
            const std::array<double, 2> motion{double(frame.pixelOffset[0]) - previous.pixelOffset[0],
                                               double(frame.pixelOffset[1]) - previous.pixelOffset[1]};
            for (TaaRun& run : taaRuns) {
                const Image& resolved = run.resolve.resolve(renderJittered(run, f, kTaaWarmupFrames + f), motion);
                const Image resolvedMapped = toneMapped(resolved, scene.exposure);
                run.temporal.add(resolvedMapped);
                const double errorToneMapped = rmse(resolvedMapped, mapped), errorLinear = rmse(resolved, linear);
                run.sums.squaredToneMapped += errorToneMapped * errorToneMapped;
                run.sums.squaredLinear += errorLinear * errorLinear;
                run.sums.mean += meanValue(resolved);
            }
        }
        if (f == 0) {
            stills.referenceLinear = std::move(linear);
            stills.referenceToneMapped = std::move(mapped);
        }
    }
    for (const TaaRun& run : taaRuns) {
        Figures figures;
        figures.rmseToneMapped = std::sqrt(run.sums.squaredToneMapped / options.frames);
        figures.rmseLinear = std::sqrt(run.sums.squaredLinear / options.frames);
        figures.flicker = run.temporal.meanStandardDeviation();
        figures.bias = referenceSums.front().mean > 0 ? run.sums.mean / referenceSums.front().mean : 0.0;
        result.variants[run.variant].taa = figures;
    }
    const double frames = options.frames;
    for (std::size_t r = 0; r < regions; ++r) {
        const PixelMask& mask = result.regions[r].mask;
        ReferenceFigures reference;
        // One half's noise, the quantity RMSE(A, B) / sqrt 2 estimates, as a root mean square over frames.
        reference.noiseToneMapped = std::sqrt(noiseSums[r].squaredToneMapped / frames / 2.0);
        reference.noiseLinear = std::sqrt(noiseSums[r].squaredLinear / frames / 2.0);
        reference.flicker = referenceTemporal.meanStandardDeviation(mask);
        reference.flickerWithNoise = referenceTemporal.meanStandardDeviation(mask, false);
        reference.meanLinear = referenceSums[r].mean / frames;
        reference.meanLinearFirstFrame = referenceFirstMeans[r];
        result.reference.push_back(reference);
        for (std::size_t v = 0; v < count; ++v) {
            Figures figures;
            figures.rmseToneMapped = std::sqrt(variantSums[v][r].squaredToneMapped / frames);
            figures.rmseLinear = std::sqrt(variantSums[v][r].squaredLinear / frames);
            figures.flicker = variantTemporal[v].meanStandardDeviation(mask);
            figures.bias = referenceSums[r].mean > 0 ? variantSums[v][r].mean / referenceSums[r].mean : 0.0;
            result.variants[v].regions.push_back(figures);
        }
    }
    return stills;
}

// Times every variant at each --timing-size against the unfiltered pass (variant 0).
void measureTime(const Study& study, const ScenePipelines& pipelines, SceneResult& result, const std::string& where)
{
    for (const auto& [w, h] : study.timingSizes) {
        study.progress.show(where + ": timing " + std::to_string(w) + "x" + std::to_string(h));
        const std::vector<std::vector<double>> ns = study.renderer.time(pipelines.timed, w, h, study.options.timingFrames);
        const double baseNs = medianOf(ns[0]);
        for (std::size_t v = 0; v < ns.size(); ++v) {
            const double m = medianOf(ns[v]) * double(result.variants[v].passes); // one timed pass of k^2
            result.variants[v].timings.push_back({w, h, m, baseNs > 0 ? m / baseNs : 0.0});
        }
    }
}

void writeSceneImages(const Study& study, const SceneResult& result, const Stills& stills)
{
    const std::filesystem::path dir = study.options.outputDirectory / result.scene.name;
    std::filesystem::create_directories(dir);
    writeImages(dir / "reference", stills.referenceLinear, stills.referenceToneMapped);
    for (std::size_t v = 0; v < result.variants.size(); ++v) {
        if (result.variants[v].variant->family == Family::Calibration) continue;
        const std::string& id = result.variants[v].variant->id;
        writeImages(dir / id, stills.linear[v], stills.toneMapped[v]);
        writeErrorMap(dir / (id + "-error.png"), stills.toneMapped[v], stills.referenceToneMapped, 0.25);
    }
}

SceneResult measureScene(const Study& study, const Scene& scene, const std::string& where)
{
    SceneResult result;
    result.scene = scene;
    study.progress.show(where + ": loading maps");
    auto started = std::chrono::steady_clock::now();
    study.renderer.setTextures(sceneTextures(scene));
    if (scene.model) study.renderer.setMesh(scene.model->vertices, scene.model->indices);
    result.mapSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    study.progress.show(where + ": compiling");
    const ScenePipelines pipelines = buildPipelines(study, scene, result);
    result.regions = regionsOf(study, result.scene, pipelines);
    started = std::chrono::steady_clock::now();
    const Stills stills = measureAccuracy(study, scene, pipelines, result, where);
    result.accuracySeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (study.options.timing) measureTime(study, pipelines, result, where);
    if (study.options.images) {
        study.progress.show(where + ": writing images");
        writeSceneImages(study, result, stills);
    }
    for (std::size_t r = 0; r < result.regions.size(); ++r) result.advice.push_back(advise(result, r, study.options.margin));
    return result;
}

} // namespace

void addTradeOptions(CLI::App& command, TradeOptions& options)
{
    command.add_option("--device", options.device, "Vulkan device: index or part of its name (default: the first)");
    command.add_flag("--validation", options.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    std::string builtins;
    for (const std::string& name : builtinSceneNames()) builtins += (builtins.empty() ? "" : ", ") + name;
    command.add_option("--scene", options.scenes,
                       "a built-in scene (" + builtins + ") or a scene file (docs/trade.md); repeatable, each once; default: every built-in");
    command.add_option("--model", options.models,
                       "a glTF 2.0 asset (.gltf with its files, or .glb) as a scene of its own, per material (repeatable; docs/trade.md, "
                       "\"Your own asset\"); with no --scene only the models run");
    command.add_option("--camera", options.camera,
                       "the models' camera: PX,PY,PZ,TX,TY,TZ,FOV (position, target, vertical degrees; default the asset's first camera, "
                       "else one framing its bounds)");
    command.add_option("--light", options.light, "the models' light: X,Y,Z towards it (default: over the camera's right shoulder)");
    command
        .add_option("--model-roughness", options.modelRoughness,
                    "a what-if: every model material's perceptual roughness set to R, [0.0316, 1] (those with a roughness texture keep it, "
                    "a clear coat keeps its own); "
                    "said in the report")
        ->check(CLI::Range(0.0316, 1.0));
    command.add_option("--variant", options.variants, "only these variant ids (repeatable; none always runs; default all)");
    command.add_option("--size", options.size, "accuracy images are SIZE x SIZE pixels, even, [16, 1024] (default 128)")
        ->check(CLI::Range(16U, 1024U));
    command.add_option("--reference-samples", options.referenceSamples, "reference samples per pixel: K*K for an even K, [4, 65536] (default 4096)")
        ->check(CLI::Range(4U, 65536U));
    command.add_option("--frames", options.frames, "frames of sub-pixel camera motion for flicker, [2, 256] (default 16)")
        ->check(CLI::Range(2U, 256U));
    command.add_option("--timing-frames", options.timingFrames, "timed frames per variant and size, median, [1, 1000] (default 20)")
        ->check(CLI::Range(1U, 1000U));
    command.add_option("--timing-size", options.timingSizes,
                       "time at WIDTHxHEIGHT (repeatable, e.g. 3840x2160 7680x4320); default: the accuracy size");
    command.add_flag("!--no-timing", options.timing, "skip the timestamp measurements");
    CLI::Option* taa =
        command.add_flag("--taa", options.taa, "also run none, isotropic-jcgt, anisotropic and ss2x2 through a plain TAA resolve (docs/trade.md)");
    command.add_option("--taa-blend", options.taaBlend, "TAA: the current frame's weight, [0.001, 1] (default 0.1; needs --taa)")
        ->check(CLI::Range(1e-3, 1.0))
        ->needs(taa);
    command
        .add_option("--max-anisotropy", options.maxAnisotropy,
                    "normal maps in the variants: 1 trilinear (default), up to the device's limit (16) anisotropic filtering")
        ->check(CLI::Range(1.0F, 16.0F));
    command.add_flag("--calibrate", options.calibrate,
                     "also run the isotropic kernel on a grid of sigma2 (0.5 to 3 x the pixel filter's) and kappa (0.02 to 1) under the three "
                     "shadings, and report the one setting best across the scenes and the best per scene (docs/trade.md)");
    command.add_option("--margin", options.margin, "advice margin: within (1 + margin) of the best RMSE and flicker (default 0.1)")
        ->check(CLI::Range(0.0, 10.0));
    command.add_option("--output", options.outputDirectory, "folder for images and trade.json (default trade-out)");
    command.add_flag("!--no-images", options.images, "write no EXR/PNG images");
    command.add_flag("--frame-images", options.frameImages,
                     "also write every frame's linear EXR of the reference and each variant (SCENE/frames/ID-fNNN.exr): the "
                     "images every figure is computed from (docs/trade.md)");
    command.add_option("--json", options.jsonPath, "also write the machine-readable report to this file");
    command.add_flag("--plot", options.plot, "draw error against cost per scene (harness/trade/plot_trade.py, matplotlib)");
    addShaderRootOption(command, options.shaderRoot, "glsl/ and harness/trade/ (shaders, scenes, plot script), read at run time");
    command.add_flag("!--no-progress", options.progress, "no progress line (it is shown only on a terminal anyway)");
}

int runTrade(const TradeOptions& options, const CompileRecipe& recipe, std::ostream& out)
{
    const auto started = std::chrono::steady_clock::now();
    // Everything a user can get wrong is checked before the device starts.
    if (options.size % 2) throw Error("--size: must be even (whole 2x2 quads)");
    const auto strata = static_cast<std::uint32_t>(std::lround(std::sqrt(double(options.referenceSamples))));
    if (strata * strata != options.referenceSamples || strata % 2) {
        throw Error("--reference-samples: must be K*K for an even K (e.g. 64, 256, 1024, 4096)");
    }
    if (double(options.size) * options.size * options.referenceSamples * options.frames > kMaxReferenceShadings) {
        throw Error("--size, --reference-samples, --frames: the reference would shade more than 2^34 samples per scene");
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> timingSizes;
    for (const std::string& text : options.timingSizes) timingSizes.push_back(parseTimingSize("--timing-size", text));
    if (timingSizes.empty()) timingSizes.emplace_back(options.size, options.size);
    if (timingSizes.size() > 4) throw Error("--timing-size: at most 4 sizes");
    if (options.frameImages && !options.images) throw Error("--frame-images and --no-images: the frames are images");
    if ((options.images || options.plot) && !imagesSupported()) {
        throw Error("this specaa was built without OpenImageIO (SPECAA_TRADE_OPENIMAGEIO=OFF): pass --no-images (and no --plot)");
    }
    std::vector<const Variant*> variants = selectedVariants(options);
    const std::vector<Variant> calibration = options.calibrate ? calibrationVariants() : std::vector<Variant>{};
    for (const Variant& v : calibration) variants.push_back(&v);
    const std::filesystem::path& root = recipe.tree.root();
    const std::vector<Scene> scenes = loadScenes(options, root);
    const std::string shaderText = readTradeShader(root);
    sayWhereNamedVariantsDoNotRun(options, scenes, out);
    // Every output is checked before any device work: a bad path never costs a whole run.
    if (!options.jsonPath.empty()) checkReportPath("--json", options.jsonPath.string());
    if (options.images || options.plot) prepareOutputFolder(options.outputDirectory);
    if (options.plot) checkPlotPython();

    VulkanContext context({options.device, options.validation, true});
    Renderer renderer(context, recipe, options.maxAnisotropy);
    StatusLine progress(options.progress);

    out << "specaa trade on " << context.info().name << " (" << context.info().driverName << " " << context.info().driverInfo << ")\n";
    out << "  normal maps: " << renderer.textureFilter() << " in the variants, mip 0 bilinear in the reference\n";
    out << "  " << options.size << "x" << options.size << " px, reference " << options.referenceSamples << " spp over the Gaussian pixel filter, "
        << options.frames << " frames, pipeline statistics " << (context.info().pipelineExecutableInfo ? "captured" : "not available")
        << ", metrics by " << metricsBackend() << "\n";
    if (context.info().deviceType == vk::to_string(vk::PhysicalDeviceType::eCpu)) {
        out << "  a CPU device: read the times as ratios only\n";
    }

    const Study study{options, renderer, progress, recipe, shaderText, variants, strata, timingSizes};
    std::vector<SceneResult> results;
    for (std::size_t s = 0; s < scenes.size(); ++s) {
        const std::string where = "[" + std::to_string(s + 1) + "/" + std::to_string(scenes.size()) + "] " + scenes[s].name;
        results.push_back(measureScene(study, scenes[s], where));
        printScene(results.back(), options, out);
    }

    json report = {
        {"specaa", provenanceJson(root)},
        {"device", context.info().name},
        {"textureFilter", renderer.textureFilter()},
        {"driver", context.info().driverName + " " + context.info().driverInfo},
        {"deviceType", context.info().deviceType},
        {"pipelineStatistics", context.info().pipelineExecutableInfo},
        {"size", options.size},
        {"referenceSamples", options.referenceSamples},
        {"frames", options.frames},
        {"timingFrames", options.timingFrames},
        {"margin", options.margin},
        {"taa",
         options.taa
             ? json{{"blend", options.taaBlend}, {"jitterPeriod", kTaaJitterPeriod}, {"warmupFrames", kTaaWarmupFrames}, {"variants", kTaaVariantIds}}
             : json(nullptr)},
        {"toneMap", "x e / (1 + x e) per channel, e = scene exposure"},
        {"metrics", metricsBackend()},
        {"scenes", json::array()}};
    for (const SceneResult& r : results) report["scenes"].push_back(toJson(r));
    // What users want to know first: in how many scenes a shipped filter (not supersampling, not
    // a peer) is within all three margins, and how far outside the closest one is elsewhere.
    int shippedWithin = 0;
    for (const SceneResult& r : results) shippedWithin += r.advice.front().bestShipped && r.advice.front().bestShipped->shortfalls.within();
    out << "\nshipped filters within all three margins in " << shippedWithin << " of " << results.size() << " scene(s):\n";
    for (const SceneResult& r : results) {
        const Advice& a = r.advice.front();
        if (!a.bestShipped) continue;
        out << "  " << r.scene.name << ": " << (a.bestShipped->shortfalls.within() ? "" : "none; least outside ") << a.bestShipped->variant << " ("
            << std::setprecision(3) << a.bestShipped->cost << "x): " << shortfallText(*a.bestShipped) << "\n";
    }
    report["shippedFilterWithinMargins"] = {{"scenes", shippedWithin}, {"of", results.size()}};
    if (!calibration.empty()) report["calibration"] = printCalibration(results, calibration, out);
    std::vector<std::filesystem::path> jsonPaths;
    if (options.images || options.plot) {
        std::filesystem::create_directories(options.outputDirectory);
        jsonPaths.push_back(options.outputDirectory / "trade.json");
    }
    if (!options.jsonPath.empty()) jsonPaths.push_back(options.jsonPath);
    for (const auto& path : jsonPaths) writeTextFileAtomically("--json", path, report.dump(2) + "\n");
    if (options.plot) runPlot(root, jsonPaths.front(), options.outputDirectory);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::size_t mostVariants = 0;
    for (const SceneResult& r : results) mostVariants = std::max(mostVariants, r.variants.size());
    out << "\n" << scenes.size() << " scene(s), up to " << mostVariants << " variants each, in " << std::setprecision(3) << seconds << " s\n";
    if (!context.validationMessages().empty()) {
        out << "validation: " << context.validationMessages().size() << " message(s): the run fails\n";
        return 1;
    }
    return 0;
}

Command addTradeCommand(CLI::App& app)
{
    auto options = std::make_shared<TradeOptions>();
    CLI::App* command = app.add_subcommand("trade", "render analytic scenes with every filter against a supersampled reference; time each");
    addTradeOptions(*command, *options);
    return {command, [options] {
                return runTrade(*options, ShaderOptions{options->shaderRoot}.resolve({Language::Glsl}), std::cout) == 0 ? kExitPassed : kExitFailed;
            }};
}

} // namespace specaa::trade
