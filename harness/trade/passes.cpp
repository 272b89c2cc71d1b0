#include "trade/passes.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace specaa::trade {

namespace {

std::filesystem::path shaderDirectory(const std::filesystem::path& root) { return root / "harness" / "trade" / "shaders"; }

// trade.frag or trade.comp with the scene's and the mode's #defines after its #version line.
std::vector<std::uint32_t> compileTradeShader(const CompileRecipe& recipe, const std::string& shaderText, Stage stage, const Scene& scene,
                                              const std::string& modeDefines, const std::string& name)
{
    std::string text = shaderText;
    const std::size_t afterVersion = text.find('\n') + 1;
    text.insert(afterVersion, sceneDefines(scene) + modeDefines);
    return recipe.compile({Language::Glsl, stage, text, "trade:" + scene.name + ":" + name, {shaderDirectory(recipe.tree.root())}});
}

std::string readShaderFile(const std::filesystem::path& sourceRoot, const char* name)
{
    const std::filesystem::path path = shaderDirectory(sourceRoot) / name;
    std::ifstream file(path, std::ios::binary);
    if (!file) throw Error("cannot read " + path.string() + " (point --shader-root at the specaa source tree)");
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

// The offset (pixels) at probability `p` in (0, 1) of the Gaussian pixel filter N(0, sigma2) along
// an axis, sigma sqrt 2 erfinv(2 p - 1); erfinv by bisection on std::erf (60 halvings: to double rounding).
double gaussianQuantile(double p, double sigma2)
{
    const double target = 2.0 * p - 1.0;
    double lo = -6.0, hi = 6.0;
    for (int step = 0; step < 60; ++step) {
        const double mid = 0.5 * (lo + hi);
        (std::erf(mid) < target ? lo : hi) = mid;
    }
    return std::sqrt(2.0 * sigma2) * 0.5 * (lo + hi);
}

// Offsets of k samples along an axis: the midpoints in probability of k equal-weight strata of the
// Gaussian pixel filter, as a GLSL array.
std::string supersampleOffsets(int k, double sigma2)
{
    std::string text = "float[" + std::to_string(k) + "](";
    for (int i = 0; i < k; ++i) {
        char value[40];
        std::snprintf(value, sizeof value, "%s%.9g", i ? ", " : "", gaussianQuantile((i + 0.5) / k, sigma2));
        text += value;
    }
    return text + ")";
}

} // namespace

std::string readTradeShader(const std::filesystem::path& sourceRoot) { return readShaderFile(sourceRoot, "trade.frag"); }
std::string readTradeComputeShader(const std::filesystem::path& sourceRoot) { return readShaderFile(sourceRoot, "trade.comp"); }

Scene loadSceneEntry(const std::filesystem::path& sourceRoot, const std::string& entry)
{
    const auto& names = builtinSceneNames();
    const bool builtin = std::find(names.begin(), names.end(), entry) != names.end();
    const bool looksLikeFile = entry.find('/') != std::string::npos || entry.find('.') != std::string::npos;
    if (!builtin && !looksLikeFile) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw Error("--scene: not a built-in scene (" + list + ") nor a file path with / or .json");
    }
    return loadScene(builtin ? builtinScenePath(sourceRoot, entry) : std::filesystem::path(entry));
}

namespace {

// A GLSL float literal of x (a float: "1.5", never "1").
std::string glslFloat(double x)
{
    char text[40];
    std::snprintf(text, sizeof text, "%.9g", x);
    std::string literal = text;
    if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
    return literal;
}

std::string variantModeDefines(const Scene& scene, const Variant& variant)
{
    return variant.family == Family::Supersampling
               ? "#define TRADE_MODE 1\n#define TRADE_SUPERSAMPLE " + std::to_string(variant.supersample) + "\n#define TRADE_SS_OFFSETS " +
                     supersampleOffsets(variant.supersample, scene.sigma2) + "\n"
               : "#define TRADE_MODE 0\n#define TRADE_VARIANT " + variant.glslFunction + "\n#define TRADE_SHADE " + variant.glslShade + "\n" +
                     (variant.family == Family::Calibration ? "#define TRADE_CALIBRATION_SIGMA2_SCALE " + glslFloat(variant.calibrationSigma2Scale) +
                                                                  "\n#define TRADE_CALIBRATION_KAPPA " + glslFloat(variant.calibrationKappa) + "\n"
                                                            : std::string());
}

} // namespace

std::vector<std::uint32_t> compileVariantShader(const CompileRecipe& recipe, const std::string& shaderText, const Scene& scene,
                                                const Variant& variant, const std::string& extraDefines)
{
    return compileTradeShader(recipe, shaderText, Stage::Fragment, scene, variantModeDefines(scene, variant) + extraDefines, variant.id);
}

std::vector<std::uint32_t> compileVariantComputeShader(const CompileRecipe& recipe, const std::string& computeText, const Scene& scene,
                                                       const Variant& variant, Renderer::Target target, const std::string& extraDefines)
{
    const std::string format = std::string("#define TRADE_TARGET_FORMAT ") + (target == Renderer::Target::Readback ? "rgba32f" : "rgba16f") + "\n";
    return compileTradeShader(recipe, computeText, Stage::Compute, scene, variantModeDefines(scene, variant) + format + extraDefines,
                              variant.id + ":compute");
}

std::vector<std::uint32_t> compileReferenceShader(const CompileRecipe& recipe, const std::string& shaderText, const Scene& scene,
                                                  std::uint32_t strata)
{
    const std::string mode = "#define TRADE_MODE 2\n#define TRADE_STRATA " + std::to_string(strata) + "\n";
    return compileTradeShader(recipe, shaderText, Stage::Fragment, scene, mode, "reference");
}

std::vector<std::uint32_t> compileModelVertexShader(const CompileRecipe& recipe, const std::filesystem::path& sourceRoot, const Scene& scene)
{
    return compileTradeShader(recipe, readShaderFile(sourceRoot, "trade_model.vert"), Stage::Vertex, scene, "", "vertices");
}

bool variantRunsOn(const Variant& v, const Scene& scene)
{
    return (!v.needsNormalMap || scene.normalMapped()) && (!v.analyticOnly || (!scene.normalMapped() && scene.shape != Shape::Model));
}

std::vector<std::vector<MeshSample>> meshSupersampleSamples(const Variant& variant, double sigma2)
{
    if (variant.family != Family::Supersampling) return {};
    const int k = int(variant.supersample);
    std::vector<MeshSample> samples;
    for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) {
            samples.push_back(
                {{float(gaussianQuantile((i + 0.5) / k, sigma2)), float(gaussianQuantile((j + 0.5) / k, sigma2))}, float(1.0 / (k * k))});
        }
    }
    return {samples};
}

std::vector<std::vector<MeshSample>> meshReferenceSamples(std::uint32_t strata, double sigma2)
{
    // Stratified in probability: stratum (i, j) of the K x K grid over the Gaussian's CDF on each
    // axis, jittered within it by a fixed stream (std::mt19937's output is the same everywhere),
    // so every sample has the same weight; the halves are the checkerboard's colours.
    std::mt19937 stream(0x5eca);
    std::vector<std::vector<MeshSample>> halves(2);
    const double k = strata;
    for (std::uint32_t j = 0; j < strata; ++j) {
        for (std::uint32_t i = 0; i < strata; ++i) {
            const double jx = (stream() + 0.5) * 0x1.0p-32, jy = (stream() + 0.5) * 0x1.0p-32;
            halves[(i + j) & 1].push_back(
                {{float(gaussianQuantile((i + jx) / k, sigma2)), float(gaussianQuantile((j + jy) / k, sigma2))}, float(2.0 / (k * k))});
        }
    }
    return halves;
}

std::pair<std::uint32_t, std::uint32_t> parseTimingSize(const std::string& option, const std::string& text)
{
    unsigned width = 0, height = 0;
    char tail = 0;
    if (text.size() > 11 || std::sscanf(text.c_str(), "%ux%u%c", &width, &height, &tail) != 2 || width < 16 || height < 16 || width > 8192 ||
        height > 8192) {
        throw Error(option + ": expected WIDTHxHEIGHT, each in [16, 8192], e.g. 3840x2160");
    }
    return {width, height};
}

double medianOf(std::vector<double> values)
{
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

FrameConstants cameraFrame(std::uint32_t frame, std::uint32_t frames)
{
    FrameConstants constants;
    constants.pixelOffset[0] = float(frame) / float(frames);
    constants.pixelOffset[1] = 0.5F * float(frame) / float(frames);
    return constants;
}

ReferencePixels renderReference(Renderer& renderer, const Renderer::Pipeline& reference, std::uint32_t width, std::uint32_t height,
                                FrameConstants frame)
{
    ReferencePixels pixels;
    for (std::uint32_t h = 0; h < 2; ++h) {
        frame.halfIndex = h;
        pixels.halves[h] = renderer.render(reference, width, height, frame);
    }
    // The reference is the weighted union of the two halves (alpha holds each half's weight sum).
    const std::vector<float>(&halves)[2] = pixels.halves;
    pixels.full.resize(halves[0].size());
    for (std::size_t i = 0; i < pixels.full.size(); i += 4) {
        const float wa = halves[0][i + 3], wb = halves[1][i + 3];
        for (int c = 0; c < 3; ++c) pixels.full[i + c] = (halves[0][i + c] * wa + halves[1][i + c] * wb) / (wa + wb);
        pixels.full[i + 3] = 1;
    }
    return pixels;
}

} // namespace specaa::trade
