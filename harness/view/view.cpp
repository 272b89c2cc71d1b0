#include "view/view.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "gpu/options.hpp"
#include "trade/metrics.hpp"
#include "trade/passes.hpp"
#include "trade/renderer.hpp"
#include "trade/maps.hpp"
#include "trade/model.hpp"
#include "trade/scene.hpp"
#include "trade/variants.hpp"
#include "view/window.hpp"
#include "gpu/device.hpp"

#include <cstdint>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace specaa::view {

namespace {

using trade::Image;
using trade::Renderer;
using trade::Scene;
using trade::Variant;

volatile std::sig_atomic_t interrupted = 0;
void onInterrupt(int) { interrupted = 1; }

constexpr std::uint32_t kCameraFrames = 32; // frames per pixel of camera motion, one way
constexpr double kHeatFullScale = 0.25;     // |difference| at the top of the heat map, as trade's error maps
constexpr double kParameterStep = 1.25;     // alpha and sigma2 keys multiply or divide by this
constexpr double kKappaStep = 0.02;

enum class Display { Variant, Split, Heat };
const char* displayName(Display display)
{
    return display == Display::Variant ? "variant" : display == Display::Split ? "split: variant | reference" : "heat map";
}

// What the keys change; the scene's own values until a key moves them (scene.cpp's ranges).
struct Parameters {
    double alphaX = 0, alphaY = 0, sigma2 = 0, kappa = 0;
    bool operator==(const Parameters&) const = default;
};
// The alpha keys move the first material's alpha (a scene of stripes keeps the others').
Parameters parametersOf(const Scene& scene) { return {scene.materials.front().alphaX, scene.materials.front().alphaY, scene.sigma2, scene.kappa}; }

std::pair<int, int> parseWindowSize(const std::string& text)
{
    unsigned width = 0, height = 0;
    char tail = 0;
    if (text.size() > 11 || std::sscanf(text.c_str(), "%ux%u%c", &width, &height, &tail) != 2 || width < 16 || height < 16 || width > 4096 ||
        height > 4096) {
        throw Error("--size " + quoteBounded(text, 20) + ": expected WIDTHxHEIGHT, each in [16, 4096], e.g. 640x360");
    }
    return {int(width), int(height)};
}

// The report is checked whole when it is read: every field the viewer shows has its type, so a
// wrongly typed field is one line naming it, not a JSON library's exception mid-session.
nlohmann::json readTradeReport(const std::filesystem::path& path)
{
    const std::string shown = "--trade-json " + quoteBounded(path.string(), 120);
    nlohmann::json report;
    try {
        report = nlohmann::json::parse(readRegularFile("--trade-json", path, std::uintmax_t{256} << 20));
    } catch (const nlohmann::json::exception& e) {
        throw Error(shown + ": not valid JSON (" + boundedLine(e.what(), 120) + ")");
    }
    if (!report.is_object() || !report.contains("scenes") || !report["scenes"].is_array()) {
        throw Error(shown + ": not a specaa trade --json report (no \"scenes\" array)");
    }
    const auto require = [&](const nlohmann::json& object, const std::string& where, const char* key, bool (nlohmann::json::*is)() const noexcept,
                             const char* kind, bool optional) {
        if (!object.contains(key)) {
            if (optional) return;
            throw Error(shown + ": " + where + "." + key + " is missing");
        }
        if (!(object[key].*is)()) throw Error(shown + ": " + where + "." + key + ": not " + kind);
    };
    for (std::size_t i = 0; i < report["scenes"].size(); ++i) {
        const nlohmann::json& scene = report["scenes"][i];
        const std::string where = "scenes[" + std::to_string(i) + "]";
        if (!scene.is_object()) throw Error(shown + ": " + where + ": not an object");
        require(scene, where, "name", &nlohmann::json::is_string, "a string", false);
        require(scene, where, "variants", &nlohmann::json::is_array, "an array", false);
        for (std::size_t j = 0; j < scene["variants"].size(); ++j) {
            const nlohmann::json& v = scene["variants"][j];
            const std::string at = where + ".variants[" + std::to_string(j) + "]";
            if (!v.is_object()) throw Error(shown + ": " + at + ": not an object");
            require(v, at, "id", &nlohmann::json::is_string, "a string", false);
            require(v, at, "rmseToneMapped", &nlohmann::json::is_number, "a number", false);
            require(v, at, "flicker", &nlohmann::json::is_number, "a number", false);
            require(v, at, "timing", &nlohmann::json::is_array, "an array", true);
            require(v, at, "spirv", &nlohmann::json::is_object, "an object", true);
            if (v.contains("spirv")) require(v["spirv"], at + ".spirv", "filterArithmetic", &nlohmann::json::is_number_integer, "an integer", true);
            if (v.contains("timing")) {
                for (std::size_t k = 0; k < v["timing"].size(); ++k) {
                    const std::string t = at + ".timing[" + std::to_string(k) + "]";
                    if (!v["timing"][k].is_object()) throw Error(shown + ": " + t + ": not an object");
                    require(v["timing"][k], t, "ratio", &nlohmann::json::is_number, "a number", false);
                }
            }
        }
    }
    return report;
}

class Viewer {
public:
    Viewer(const ViewOptions& options, const CompileRecipe& recipe, Renderer& renderer, Window& window, std::vector<Scene> scenes,
           std::size_t sceneIndex, std::size_t variantIndex, nlohmann::json report)
        : options_(options), renderer_(renderer), window_(window), recipe_(recipe), shaderText_(trade::readTradeShader(recipe.tree.root())),
          scenes_(std::move(scenes)), report_(std::move(report)), sceneIndex_(sceneIndex), variantIndex_(variantIndex), paused_(options.paused),
          strata_(static_cast<std::uint32_t>(std::lround(std::sqrt(double(options.referenceSamples)))))
    {
        parameters_ = parametersOf(scenes_[sceneIndex_]);
        display_ = options.show == "split" ? Display::Split : options.show == "heat" ? Display::Heat : Display::Variant;
        glfwSetWindowUserPointer(window_.handle(), this);
        glfwSetKeyCallback(window_.handle(), [](GLFWwindow* w, int key, int, int action, int mods) {
            if (action == GLFW_PRESS || action == GLFW_REPEAT) static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onKey(key, mods);
        });
    }

    // Renders and presents until the window closes, Escape, Ctrl+C or --frames.
    void run()
    {
        std::uint32_t presented = 0;
        while (!window_.closeRequested() && !interrupted && !(options_.frames > 0 && presented >= options_.frames)) {
            const vk::Extent2D extent = window_.prepare();
            if (extent.width == 0) { // minimised: nothing to draw until the window comes back
                glfwWaitEventsTimeout(0.1);
                continue;
            }
            if (paused_ && !changed_ && options_.frames == 0 && extent == lastExtent_) { // a still image: draw nothing new
                glfwWaitEventsTimeout(0.05);
                continue;
            }
            if (extent != lastExtent_) changed_ = true; // a new window size is reported like a key's change
            const Image display = renderFrame(extent);
            if (window_.present(trade::displayBytes(display), extent)) {
                ++presented;
                lastDisplay_ = display;
                lastExtent_ = extent;
                if (changed_) std::cout << "specaa view: showing " << stateLine() << std::endl; // tests wait for this line
                changed_ = false;
                if (!paused_) ++cameraStep_;
            }
            window_.setTitle("specaa view | " + stateLine());
            glfwPollEvents();
        }
        if (!options_.screenshot.empty()) {
            if (lastDisplay_.rgb.empty()) throw Error("--screenshot: no frame was shown (the window stayed minimised)");
            trade::writeDisplayImage(options_.screenshot, lastDisplay_);
        }
    }

private:
    Scene currentScene() const
    {
        Scene scene = scenes_[sceneIndex_];
        scene.materials.front().alphaX = parameters_.alphaX;
        scene.materials.front().alphaY = parameters_.alphaY;
        scene.sigma2 = parameters_.sigma2;
        scene.kappa = parameters_.kappa;
        return scene;
    }

    // Compiled once per scene, variant and parameters (a key press costs one compile). A mesh
    // scene's pipelines rasterise its triangles; its supersampling and reference accumulate one
    // pass per sample, as specaa trade's do.
    const Renderer::Pipeline& pipeline(const Scene& scene, const Variant* variant)
    {
        char key[320];
        std::snprintf(key, sizeof key, "%s|%s|%.9g|%.9g|%.9g|%.9g", scene.name.c_str(), variant ? variant->id.c_str() : "reference",
                      scene.materials.front().alphaX, scene.materials.front().alphaY, scene.sigma2, scene.kappa);
        auto found = pipelines_.find(key);
        if (found != pipelines_.end()) return *found->second;
        const std::vector<std::uint32_t> spirv = variant ? trade::compileVariantShader(recipe_, shaderText_, scene, *variant)
                                                         : trade::compileReferenceShader(recipe_, shaderText_, scene, strata_);
        const Renderer::Pipeline& created = scene.shape != trade::Shape::Model
                                                ? renderer_.createPipeline(spirv, Renderer::Target::Readback)
                                                : renderer_.createMeshPipeline(vertexShader(scene), spirv, Renderer::Target::Readback,
                                                                               variant ? trade::meshSupersampleSamples(*variant, scene.sigma2)
                                                                                       : trade::meshReferenceSamples(strata_, scene.sigma2));
        pipelines_.emplace(key, &created);
        return created;
    }

    // A mesh scene's vertex shader, compiled once per scene: it reads the camera only, which no key
    // changes, so every variant and parameter of the scene shares it.
    const std::vector<std::uint32_t>& vertexShader(const Scene& scene)
    {
        auto found = vertexShaders_.find(scene.name);
        if (found == vertexShaders_.end())
            found = vertexShaders_.emplace(scene.name, trade::compileModelVertexShader(recipe_, recipe_.tree.root(), scene)).first;
        return found->second;
    }

    Image renderToneMapped(const Renderer::Pipeline& pipeline, vk::Extent2D extent, const trade::FrameConstants& frame, bool reference)
    {
        std::vector<float> pixels = reference ? trade::renderReference(renderer_, pipeline, extent.width, extent.height, frame).full
                                              : renderer_.render(pipeline, extent.width, extent.height, frame);
        Image linear = trade::linearImage(pixels, int(extent.width), int(extent.height));
        trade::blackenNonFinite(linear);
        return trade::toneMapped(linear, scenes_[sceneIndex_].exposure);
    }

    // The variant's frame, beside the reference or as the heat map of their difference.
    Image renderFrame(vk::Extent2D extent)
    {
        // The camera pans back and forth over one pixel (right and half a pixel down), as trade's does.
        const std::uint32_t phase = cameraStep_ % (2 * kCameraFrames);
        const trade::FrameConstants frame = trade::cameraFrame(phase <= kCameraFrames ? phase : 2 * kCameraFrames - phase, kCameraFrames);
        const Scene scene = currentScene();
        if (texturedScene_ != sceneIndex_) { // the maps (and a model's triangles) of the scene on screen, loaded when it shows
            renderer_.setTextures(trade::sceneTextures(scene));
            if (scene.model) renderer_.setMesh(scene.model->vertices, scene.model->indices);
            texturedScene_ = sceneIndex_;
        }
        const Variant& variant = trade::variantTable()[variantIndex_];
        const Image shown = renderToneMapped(pipeline(scene, &variant), extent, frame, false);
        liveRmse_ = -1;
        if (display_ == Display::Variant) return trade::displayEncoded(shown);
        const Image reference = renderToneMapped(pipeline(scene, nullptr), extent, frame, true);
        liveRmse_ = trade::rmse(shown, reference);
        if (display_ == Display::Heat) return trade::errorHeatMap(shown, reference, kHeatFullScale);
        Image split = shown; // left: the variant; right: the reference; one white column between
        const std::size_t middle = extent.width / 2;
        for (std::size_t y = 0; y < extent.height; ++y) {
            for (std::size_t x = middle; x < extent.width; ++x) {
                for (std::size_t c = 0; c < 3; ++c) {
                    const std::size_t i = 3 * (y * extent.width + x) + c;
                    split.rgb[i] = x == middle ? 1.0F : reference.rgb[i];
                }
            }
        }
        return trade::displayEncoded(split);
    }

    // The trade report's numbers for this scene and variant, when one was given.
    std::string measured() const
    {
        if (report_.is_null()) return "trade: no report (--trade-json)";
        const std::string& sceneName = scenes_[sceneIndex_].name;
        const std::string& id = trade::variantTable()[variantIndex_].id;
        for (const auto& scene : report_["scenes"]) {
            if (!scene.is_object() || scene.value("name", "") != sceneName || !scene.contains("variants")) continue;
            for (const auto& v : scene["variants"]) {
                if (!v.is_object() || v.value("id", "") != id) continue;
                // Types were checked when the report was read; a --no-timing report has no times.
                char time[40] = "time not measured";
                if (v.contains("timing") && !v["timing"].empty()) {
                    std::snprintf(time, sizeof time, "time %.2fx", v["timing"].back()["ratio"].get<double>());
                }
                char spirv[40] = "";
                if (v.contains("spirv") && v["spirv"].contains("filterArithmetic")) {
                    std::snprintf(spirv, sizeof spirv, ", SPIR-V %+d", v["spirv"]["filterArithmetic"].get<int>());
                }
                char text[240];
                std::snprintf(text, sizeof text, "trade: RMSE %.4f, flicker %.4f%s, %s%s", v["rmseToneMapped"].get<double>(),
                              v["flicker"].get<double>(), spirv, time,
                              parameters_ == parametersOf(scenes_[sceneIndex_]) ? "" : " (at the scene's own parameters)");
                return text;
            }
        }
        return "trade: not in the report";
    }

    std::string stateLine() const
    {
        const Variant& v = trade::variantTable()[variantIndex_];
        char text[600];
        std::snprintf(text, sizeof text, "%s | %s (%s: %s) | alpha %.4g x %.4g, sigma2 %.4g, kappa %.3g | %s | %ux%u px, %s%s",
                      scenes_[sceneIndex_].name.c_str(), v.id.c_str(), trade::familyName(v.family), v.label.c_str(), parameters_.alphaX,
                      parameters_.alphaY, parameters_.sigma2, parameters_.kappa, measured().c_str(), lastExtent_.width, lastExtent_.height,
                      displayName(display_), paused_ ? " | paused" : "");
        std::string line = text;
        if (liveRmse_ >= 0) {
            std::snprintf(text, sizeof text, " | live RMSE %.4f against a %u-spp reference", liveRmse_, options_.referenceSamples);
            line += text;
        }
        return line;
    }

    // The next variant by `step` (mod the table) that the scene runs (specaa trade's rule: map terms
    // on mapped scenes, the analytic-only diagnoses on analytic ones); none runs everywhere.
    void stepVariant(std::size_t step)
    {
        const auto& table = trade::variantTable();
        do {
            variantIndex_ = (variantIndex_ + step) % table.size();
        } while (!trade::variantRunsOn(table[variantIndex_], scenes_[sceneIndex_]));
    }

    void onKey(int key, int mods)
    {
        const std::size_t variants = trade::variantTable().size(), scenes = scenes_.size();
        auto scale = [](double value, double factor, double low, double high) { return std::clamp(value * factor, low, high); };
        switch (key) {
        case GLFW_KEY_RIGHT:
        case GLFW_KEY_N:
            stepVariant(1);
            break;
        case GLFW_KEY_LEFT:
        case GLFW_KEY_B:
            stepVariant(variants - 1);
            break;
        case GLFW_KEY_TAB:
            sceneIndex_ = (mods & GLFW_MOD_SHIFT) ? (sceneIndex_ + scenes - 1) % scenes : (sceneIndex_ + 1) % scenes;
            parameters_ = parametersOf(scenes_[sceneIndex_]);
            if (!trade::variantRunsOn(trade::variantTable()[variantIndex_], scenes_[sceneIndex_])) stepVariant(1);
            break;
        case GLFW_KEY_R:
            display_ = display_ == Display::Split ? Display::Variant : Display::Split;
            break;
        case GLFW_KEY_H:
            display_ = display_ == Display::Heat ? Display::Variant : Display::Heat;
            break;
        case GLFW_KEY_SPACE:
            paused_ = !paused_;
            break;
        case GLFW_KEY_Q:
        case GLFW_KEY_A: {
            // Both axes by the same factor, so an anisotropic material keeps its ratio.
            const double factor = key == GLFW_KEY_Q ? kParameterStep : 1.0 / kParameterStep;
            const double largest = std::max(parameters_.alphaX, parameters_.alphaY), smallest = std::min(parameters_.alphaX, parameters_.alphaY);
            const double bounded = std::clamp(factor, 1e-3 / smallest, 1.0 / largest);
            parameters_.alphaX *= bounded;
            parameters_.alphaY *= bounded;
            break;
        }
        case GLFW_KEY_W:
            parameters_.sigma2 = scale(parameters_.sigma2, kParameterStep, 1.0 / 256, 1.0);
            break;
        case GLFW_KEY_S:
            parameters_.sigma2 = scale(parameters_.sigma2, 1.0 / kParameterStep, 1.0 / 256, 1.0);
            break;
        case GLFW_KEY_E:
            parameters_.kappa = std::clamp(parameters_.kappa + kKappaStep, 0.0, 1.0);
            break;
        case GLFW_KEY_D:
            parameters_.kappa = std::clamp(parameters_.kappa - kKappaStep, 0.0, 1.0);
            break;
        case GLFW_KEY_0:
            parameters_ = parametersOf(scenes_[sceneIndex_]);
            break;
        case GLFW_KEY_P:
            std::cout << "specaa view: " << stateLine() << std::endl;
            return;
        case GLFW_KEY_K:
            std::cout << keyList() << std::flush;
            return;
        case GLFW_KEY_ESCAPE:
            glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
            return;
        default:
            return;
        }
        changed_ = true;
    }

    const ViewOptions& options_;
    Renderer& renderer_;
    Window& window_;
    const CompileRecipe& recipe_;
    std::string shaderText_;
    std::vector<Scene> scenes_;
    nlohmann::json report_;
    std::size_t sceneIndex_, variantIndex_;
    bool paused_;
    std::uint32_t strata_;
    Parameters parameters_;
    Display display_ = Display::Variant;
    bool changed_ = true; // print the state once its first frame is shown
    std::uint32_t cameraStep_ = 0;
    double liveRmse_ = -1;
    Image lastDisplay_;
    vk::Extent2D lastExtent_{0, 0};
    std::map<std::string, const Renderer::Pipeline*> pipelines_;
    std::map<std::string, std::vector<std::uint32_t>> vertexShaders_; // by scene name
    std::size_t texturedScene_ = SIZE_MAX;                            // whose maps the renderer holds
};

} // namespace

const char* keyList()
{
    return "keys:\n"
           "  Right or N / Left or B  next / previous variant (none, supersampling, each shipped filter, each peer)\n"
           "  Tab / Shift+Tab         next / previous scene (the scene's own alpha, sigma2, kappa)\n"
           "  R                       split screen: the variant left, the reference right\n"
           "  H                       heat map of |variant - reference| after the tone map (0.25 at the top)\n"
           "  Space                   pause / resume the camera\n"
           "  Q / A                   alpha x1.25 / /1.25 (both axes)\n"
           "  W / S                   sigma2 x1.25 / /1.25 (pixel filter of the filters and the reference)\n"
           "  E / D                   kappa +0.02 / -0.02\n"
           "  0                       back to the scene's own alpha, sigma2, kappa\n"
           "  P                       print the scene, variant, parameters, RMSE and cost\n"
           "  K                       print this key list\n"
           "  Escape                  quit (as closing the window or Ctrl+C)\n";
}

void addViewOptions(CLI::App& command, ViewOptions& options)
{
    std::string builtins;
    for (const std::string& name : trade::builtinSceneNames()) builtins += (builtins.empty() ? "" : ", ") + name;
    command.add_option("--scene", options.scene, "a built-in scene (" + builtins + ") or a scene file (default sparkle)");
    command.add_option("--variant", options.variant, "the variant shown first (ids as in specaa trade; default none)");
    command.add_option("--device", options.device, "Vulkan device: index or part of its name (default: the first)");
    command.add_flag("--validation", options.validation, "enable VK_LAYER_KHRONOS_validation; any message makes the exit status 1");
    command.add_option("--size", options.size, "the window's first size, WIDTHxHEIGHT, each in [16, 4096] (default 640x360)");
    command
        .add_option("--reference-samples", options.referenceSamples,
                    "samples per pixel of the shown reference: K*K for an even K, [4, 4096] (default 64)")
        ->check(CLI::Range(4U, 4096U));
    command.add_option("--frames", options.frames, "render this many frames, then exit (default 0: until the window is closed)");
    command.add_option("--screenshot", options.screenshot, "at exit, write the last frame shown to this image file (PNG, EXR, ...: OpenImageIO)");
    command.add_option("--show", options.show, "first view mode: variant (default), split (variant | reference) or heat (heat map)")
        ->check(CLI::IsMember({"variant", "split", "heat"}));
    command.add_flag("--paused", options.paused, "start with the camera still (Space moves it)");
    command.add_option("--trade-json", options.tradeJson, "a specaa trade --json report: show its RMSE, flicker and cost per variant");
    command.add_option("--model", options.models,
                       "a glTF 2.0 asset (.gltf with its files, or .glb) as a scene, shown first (repeatable; as specaa trade --model)");
    command.add_option("--camera", options.camera, "the models' camera: PX,PY,PZ,TX,TY,TZ,FOV (as specaa trade --camera)");
    command.add_option("--light", options.light, "the models' light: X,Y,Z towards it (as specaa trade --light)");
    addShaderRootOption(command, options.shaderRoot, "glsl/ and harness/trade/ (shaders, scenes), read at run time");
    command.footer(keyList());
}

int runView(const ViewOptions& options, const CompileRecipe& recipe)
{
    // Everything a user can get wrong is checked before a window opens.
    const auto [width, height] = parseWindowSize(options.size);
    const auto strata = static_cast<std::uint32_t>(std::lround(std::sqrt(double(options.referenceSamples))));
    if (strata * strata != options.referenceSamples || strata % 2) {
        throw Error("--reference-samples: must be K*K for an even K (e.g. 16, 64, 256)");
    }
    const std::filesystem::path& root = recipe.tree.root();
    const auto& table = trade::variantTable();
    const auto chosen = std::find_if(table.begin(), table.end(), [&](const Variant& v) { return v.id == options.variant; });
    if (chosen == table.end()) {
        std::string ids;
        for (const Variant& v : table) ids += (ids.empty() ? "" : ", ") + v.id;
        throw Error("--variant " + quoteBounded(options.variant) + ": unknown id (ids: " + ids + ")");
    }
    if (options.models.empty() && (!options.camera.empty() || !options.light.empty())) throw Error("--camera and --light are for --model");
    std::vector<Scene> scenes;
    for (const std::string& name : trade::builtinSceneNames()) scenes.push_back(trade::loadScene(trade::builtinScenePath(root, name)));
    const Scene first = trade::loadSceneEntry(root, options.scene);
    auto named = std::find_if(scenes.begin(), scenes.end(), [&](const Scene& s) { return s.name == options.scene; });
    if (named == scenes.end()) named = scenes.insert(scenes.end(), first); // a user's file joins the built-ins
    std::size_t sceneIndex = std::size_t(named - scenes.begin());
    // The models join the scenes, the first one shown first; each is read and checked here, before
    // the window opens, as specaa trade checks them before its device work.
    for (const std::filesystem::path& file : options.models) {
        auto model = std::make_shared<const trade::Model>(trade::loadModel(file));
        for (const std::string& note : model->notes) std::cout << "model " << model->name << ": note: " << note << "\n";
        Scene scene = trade::sceneFromModel(model, {options.camera, options.light, 0});
        if (std::any_of(scenes.begin(), scenes.end(), [&](const Scene& s) { return s.name == scene.name; })) {
            throw Error("--model " + quoteBounded(file.string(), 120) + ": a scene is already named " + quoteBounded(scene.name));
        }
        if (file == options.models.front()) sceneIndex = scenes.size();
        scenes.push_back(std::move(scene));
    }
    if (!trade::variantRunsOn(*chosen, scenes[sceneIndex])) {
        throw Error("--variant " + quoteBounded(options.variant) + ": does not run on " + scenes[sceneIndex].name +
                    (chosen->needsNormalMap ? " (a normal-map term; the scene has no map)" : " (an analytic-only diagnosis)"));
    }
    // The screenshot's path and format are checked before the window opens, not at exit.
    if (!options.screenshot.empty()) trade::checkImageOutputPath("--screenshot", options.screenshot);
    nlohmann::json report;
    if (!options.tradeJson.empty()) report = readTradeReport(options.tradeJson);

    WindowSystem windowSystem;
    VulkanContext context({options.device, options.validation, false, WindowSystem::requiredInstanceExtensions(), true});
    Renderer renderer(context, recipe);
    Window window(context, width, height, "specaa view");
    std::cout << "specaa view on " << context.info().name << " (" << context.info().driverName << "); K prints the keys" << std::endl;

    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    Viewer viewer(options, recipe, renderer, window, std::move(scenes), sceneIndex, std::size_t(chosen - table.begin()), std::move(report));
    viewer.run();
    context.device().waitIdle();
    if (!context.validationMessages().empty()) {
        std::cout << "validation: " << context.validationMessages().size() << " message(s): exit status 1\n";
        return 1;
    }
    return 0;
}

Command addViewCommand(CLI::App& app)
{
    auto options = std::make_shared<ViewOptions>();
    CLI::App* command = app.add_subcommand("view", "a live window over the trade scenes: switch variants, see the reference and the error");
    addViewOptions(*command, *options);
    return {command,
            [options] { return runView(*options, ShaderOptions{options->shaderRoot}.resolve({Language::Glsl})) == 0 ? kExitPassed : kExitFailed; }};
}

} // namespace specaa::view
