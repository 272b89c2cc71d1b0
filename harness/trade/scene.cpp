#include "trade/scene.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace specaa::trade {

namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxSceneBytes = 64 * 1024; // a scene is a few hundred bytes
constexpr double kMaxCoordinate = 1e6;

std::string shown(const std::filesystem::path& path) { return pathForMessage(path.string()); }

// Reads the fields of one JSON object, each checked, and refuses fields it does not know.
class Fields {
public:
    Fields(const json& object, std::string prefix, const std::string& file) : object_(object), prefix_(std::move(prefix)), file_(file)
    {
        if (!object_.is_object()) fail("", "must be an object");
    }
    ~Fields() noexcept(false)
    {
        if (std::uncaught_exceptions() > 0) return;
        for (const auto& [key, value] : object_.items()) {
            if (!seen_.count(key)) {
                std::string name = key.size() > 40 ? key.substr(0, 40) + "..." : key;
                for (char& c : name) {
                    if (static_cast<unsigned char>(c) < 0x20) c = '?';
                }
                throw Error("scene " + file_ + ": unknown field " + prefix_ + name + " (see docs/trade.md for the schema)");
            }
        }
    }
    [[noreturn]] void fail(const std::string& key, const std::string& why) const
    {
        std::string field = prefix_ + key;
        if (!field.empty() && field.back() == '.') field.pop_back();
        throw Error("scene " + file_ + ": field " + (field.empty() ? "(top level)" : field) + ": " + why);
    }
    const json* find(const std::string& key)
    {
        seen_.insert(key);
        auto it = object_.find(key);
        return it == object_.end() ? nullptr : &*it;
    }
    double number(const std::string& key, double fallback, double lo, double hi, bool required = false)
    {
        const json* value = find(key);
        if (!value) {
            if (required) fail(key, "is required");
            return fallback;
        }
        char range[96];
        std::snprintf(range, sizeof range, "must be a number in [%g, %g]", lo, hi);
        if (!value->is_number()) fail(key, range);
        double x = value->get<double>();
        if (!std::isfinite(x) || x < lo || x > hi) fail(key, range);
        return x;
    }
    Vec3 vector(const std::string& key, Vec3 fallback, bool required = false)
    {
        const json* value = find(key);
        if (!value) {
            if (required) fail(key, "is required");
            return fallback;
        }
        if (!value->is_array() || value->size() != 3) fail(key, "must be an array of 3 numbers");
        Vec3 result{};
        for (int i = 0; i < 3; ++i) {
            if (!(*value)[i].is_number()) fail(key, "must be an array of 3 numbers");
            result[i] = (*value)[i].get<double>();
            if (!std::isfinite(result[i]) || std::abs(result[i]) > kMaxCoordinate) fail(key, "components must be within +-1e6");
        }
        return result;
    }
    std::string text(const std::string& key, const std::string& fallback, std::size_t maxLength, bool required = false)
    {
        const json* value = find(key);
        if (!value) {
            if (required) fail(key, "is required");
            return fallback;
        }
        if (!value->is_string()) fail(key, "must be a string");
        std::string s = value->get<std::string>();
        if (s.size() > maxLength) fail(key, "must be at most " + std::to_string(maxLength) + " characters");
        return s;
    }
    std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed)
    {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        const json* value = find(key);
        if (!value) return fallback;
        if (!value->is_string()) fail(key, "must be one of " + list);
        std::string s = value->get<std::string>();
        for (const auto& a : allowed) {
            if (s == a) return s;
        }
        fail(key, "must be one of " + list);
    }
    bool flag(const std::string& key, bool fallback)
    {
        const json* value = find(key);
        if (!value) return fallback;
        if (!value->is_boolean()) fail(key, "must be true or false");
        return value->get<bool>();
    }
    Fields child(const std::string& key, bool required)
    {
        static const json kEmpty = json::object();
        const json* value = find(key);
        if (!value) {
            if (required) fail(key, "is required");
            value = &kEmpty;
        }
        if (!value->is_object()) fail(key, "must be an object");
        return Fields(*value, prefix_ + key + ".", file_);
    }

private:
    const json& object_;
    std::string prefix_;
    std::string file_;
    std::set<std::string> seen_;
};

double length(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
Vec3 subtract(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scaled(const Vec3& v, double s) { return {v[0] * s, v[1] * s, v[2] * s}; }
Vec3 normalized(const Vec3& v) { return scaled(v, 1.0 / length(v)); }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

// A material object: GGX, Fresnel, Lambert, and the optional maps.
Material readMaterial(Fields& material, const std::filesystem::path& sceneFile)
{
    Material m;
    m.name = material.text("name", m.name, 40);
    for (char c : m.name) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) material.fail("name", "letters, digits, - and _ only");
    }
    if (m.name.empty()) material.fail("name", "must not be empty");
    m.alphaX = material.number("alphaX", 0, 1e-3, 1, true);
    m.alphaY = material.number("alphaY", m.alphaX, 1e-3, 1);
    m.f0 = material.number("f0", m.f0, 0, 1);
    m.diffuse = material.number("diffuse", 0, 0, 1);
    if (material.find("normalMap")) {
        Fields map = material.child("normalMap", true);
        NormalMapSource source;
        source.builtin = map.text("builtin", "", 40);
        const std::string fileText = map.text("file", "", 400);
        if (source.builtin.empty() == fileText.empty()) map.fail("builtin", "give exactly one of builtin and file");
        const auto& names = builtinNormalMapNames();
        if (!source.builtin.empty() && std::find(names.begin(), names.end(), source.builtin) == names.end()) {
            std::string list;
            for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
            map.fail("builtin", "must be one of " + list);
        }
        if (!fileText.empty()) {
            source.file = fileText;
            if (source.file.is_relative()) source.file = sceneFile.parent_path() / source.file;
        }
        source.tilesPerUnit = map.number("tilesPerUnit", 1, 1e-3, 1e4);
        source.greenDown = map.choice("green", "opengl", {"opengl", "directx"}) == "directx";
        if (!source.builtin.empty() && source.greenDown) map.fail("green", "applies to map files; the built-in maps are in the OpenGL convention");
        m.normalMap = source;
    }
    if (material.find("roughnessMap")) {
        Fields map = material.child("roughnessMap", true);
        const std::string builtin = map.text("builtin", "", 40), fileText = map.text("file", "", 400);
        if (builtin.empty() == fileText.empty()) map.fail("builtin", "give exactly one of builtin and file");
        if (!builtin.empty() && builtin != "clearcoat-roughness-stripes") map.fail("builtin", "must be clearcoat-roughness-stripes");
        m.roughnessMapChannel = int(map.number("channel", builtin.empty() ? 0 : 1, 0, 3));
        if (!builtin.empty()) {
            // glTF's metallicRoughness layout: roughness in green.
            m.roughnessMap = builtinMapFile(builtin);
        } else {
            m.roughnessMap = fileText;
            if (m.roughnessMap.is_relative()) m.roughnessMap = sceneFile.parent_path() / m.roughnessMap;
        }
        if (!m.normalMap) material.fail("roughnessMap", "needs a normalMap (it uses the normal map's tiling and size)");
        if (m.anisotropic()) material.fail("roughnessMap", "is for isotropic materials (alphaY must equal alphaX)");
    }
    return m;
}

} // namespace

std::string builtinMapFile(const std::string& name)
{
    const std::string folder = "/usr/share/assimp/models/glTF2/ClearCoat-glTF/";
    if (name == "clearcoat-ribs") return folder + "RibsNormal.png";
    if (name == "clearcoat-plastic-wrap") return folder + "PlasticWrap_normals.jpg";
    if (name == "clearcoat-roughness-stripes") return folder + "RoughnessStripes.png";
    return "";
}

const std::vector<std::string>& builtinNormalMapNames()
{
    static const std::vector<std::string> names{"brushed", "hammered", "scratches", "clearcoat-ribs", "clearcoat-plastic-wrap"};
    return names;
}

const std::vector<std::string>& builtinSceneNames()
{
    static const std::vector<std::string> names{
        "sparkle",           "horizon",          "brushed",          "distant-curvature",     "broken-tangents",
        "map-hammered-near", "map-hammered-far", "map-brushed-near", "map-brushed-far",       "map-scratches-near",
        "map-scratches-far", "map-ribs-near",    "map-ribs-far",     "map-plastic-wrap-near", "map-plastic-wrap-far",
        "materials"};
    return names;
}

std::filesystem::path builtinScenePath(const std::filesystem::path& sourceRoot, const std::string& name)
{
    return sourceRoot / "harness" / "trade" / "scenes" / (name + ".json");
}

Scene loadScene(const std::filesystem::path& path)
{
    const std::string file = shown(path);
    const std::string text = readRegularFile("scene", path, kMaxSceneBytes);
    // Duplicate keys would be taken silently (the last wins): each object's keys are tracked.
    std::vector<std::set<std::string>> keysOfOpenObjects;
    std::string duplicate;
    const json::parser_callback_t watchKeys = [&](int, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::object_start) keysOfOpenObjects.emplace_back();
        if (event == json::parse_event_t::object_end && !keysOfOpenObjects.empty()) keysOfOpenObjects.pop_back();
        if (event == json::parse_event_t::key && !keysOfOpenObjects.empty() && !keysOfOpenObjects.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty()) {
            duplicate = parsed.get<std::string>();
        }
        return true;
    };
    json document;
    try {
        document = json::parse(text, watchKeys);
    } catch (const json::parse_error& e) {
        throw Error("scene " + file + ": not valid JSON (at byte " + std::to_string(e.byte) + ")");
    } catch (const json::out_of_range&) {
        throw Error("scene " + file + ": not valid JSON (a number too large for a double)");
    } catch (const json::exception& e) {
        throw Error("scene " + file + ": not valid JSON (" + boundedLine(e.what(), 120) + ")");
    }
    if (!duplicate.empty()) throw Error("scene " + file + ": field " + quoteBounded(duplicate) + " appears twice in one object");

    Scene scene;
    Fields top(document, "", file);
    scene.name = top.text("name", path.stem().string().substr(0, 40), 40);
    for (char c : scene.name) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) top.fail("name", "letters, digits, - and _ only");
    }
    if (scene.name.empty()) top.fail("name", "must not be empty");
    scene.about = top.text("about", "", 400);
    scene.exposure = top.number("exposure", 1, 1e-6, 1e6);
    scene.sigma2 = top.number("pixelFilterSigma2", scene.sigma2, 1.0 / 256, 1);
    scene.kappa = top.number("kappa", scene.kappa, 0, 1);
    {
        Fields camera = top.child("camera", true);
        scene.cameraPosition = camera.vector("position", {}, true);
        scene.cameraTarget = camera.vector("target", {}, true);
        scene.cameraUp = camera.vector("up", scene.cameraUp);
        scene.fovYDegrees = camera.number("fovYDegrees", scene.fovYDegrees, 1, 150);
        Vec3 forward = subtract(scene.cameraTarget, scene.cameraPosition);
        if (length(forward) < 1e-6) camera.fail("target", "must differ from camera.position");
        if (length(scene.cameraUp) < 1e-6 || length(cross(normalized(forward), normalized(scene.cameraUp))) < 1e-3) {
            camera.fail("up", "must be non-zero and not parallel to the view direction");
        }
    }
    {
        Fields light = top.child("light", true);
        scene.lightDirection = light.vector("direction", {}, true);
        if (length(scene.lightDirection) < 1e-6) light.fail("direction", "must be non-zero");
        const json* irradiance = light.find("irradiance");
        if (irradiance && irradiance->is_number()) {
            double e = irradiance->get<double>();
            if (!(e >= 0 && e <= 1e4)) light.fail("irradiance", "must be a number or 3 numbers in [0, 10000]");
            scene.lightIrradiance = {e, e, e};
        } else if (irradiance) {
            if (!irradiance->is_array() || irradiance->size() != 3) light.fail("irradiance", "must be a number or 3 numbers in [0, 10000]");
            for (int i = 0; i < 3; ++i) {
                const json& c = (*irradiance)[i];
                if (!c.is_number() || !(c.get<double>() >= 0 && c.get<double>() <= 1e4)) {
                    light.fail("irradiance", "must be a number or 3 numbers in [0, 10000]");
                }
                scene.lightIrradiance[i] = c.get<double>();
            }
        }
    }
    {
        Fields surface = top.child("surface", true);
        std::string shape = surface.choice("shape", "", {"plane", "sphere"});
        if (shape.empty()) surface.fail("shape", "is required (plane or sphere)");
        scene.shape = shape == "plane" ? Shape::Plane : Shape::Sphere;
        scene.planeHeight = surface.number("height", 0, -kMaxCoordinate, kMaxCoordinate);
        scene.sphereCenter = surface.vector("center", scene.sphereCenter);
        scene.sphereRadius = surface.number("radius", 1, 1e-3, 1e4);
        {
            Fields perturbation = surface.child("perturbation", false);
            std::string kind = perturbation.choice("kind", "none", {"none", "bumps", "ridges"});
            scene.perturbation = kind == "bumps" ? Perturbation::Bumps : kind == "ridges" ? Perturbation::Ridges : Perturbation::None;
            scene.amplitude = perturbation.number("amplitude", 0, 0, 1e3);
            scene.frequency = perturbation.number("frequency", 0, 0, 1e6);
            if (scene.amplitude * scene.frequency > 100) perturbation.fail("amplitude", "amplitude x frequency (the largest slope) must be <= 100");
        }
        {
            Fields tangent = surface.child("tangent", false);
            scene.tangentAngleDegrees = tangent.number("angleDegrees", 0, -360, 360);
            scene.tangentBroken = tangent.flag("broken", false);
            scene.tangentCellsPerUnit = tangent.number("cellsPerUnit", 1, 1e-3, 1e4);
        }
    }
    const json* many = top.find("materials");
    const json* one = top.find("material");
    if (many && one) top.fail("materials", "give either material or materials, not both");
    if (!many && !one) top.fail("material", "is required");
    scene.stripeWidth = top.number("materialStripeWidth", 1, 1e-3, 1e4);
    if (one) {
        Fields material(*one, "material.", file);
        scene.materials = {readMaterial(material, path)};
    } else {
        if (!many->is_array() || many->empty() || many->size() > kMaxMaterials) top.fail("materials", "must be an array of 1 to 4 materials");
        scene.materials.clear();
        for (std::size_t i = 0; i < many->size(); ++i) {
            Fields material((*many)[i], "materials[" + std::to_string(i) + "].", file);
            scene.materials.push_back(readMaterial(material, path));
            for (std::size_t j = 0; j < i; ++j) {
                if (scene.materials[j].name == scene.materials[i].name) material.fail("name", "must differ from the other materials' names");
            }
        }
    }
    return scene;
}

std::vector<int> materialMapSlots(const Scene& scene)
{
    std::vector<int> slots;
    if (scene.shape != Shape::Model) {
        for (std::size_t m = 0; m < scene.materials.size(); ++m) slots.push_back(int(m));
        return slots;
    }
    // Materials with the same maps (and, without a roughness map, the same alpha the bake starts
    // from) share a slot: a texture is uploaded once however many materials read it.
    struct Key {
        const void* map;
        const void* roughness;
        double alpha;
    };
    std::vector<Key> keys;
    for (const Material& m : scene.materials) {
        if (!m.hasMaps()) {
            slots.push_back(-1);
            continue;
        }
        const Key key{m.mapTexels.get(), m.roughnessTexels.get(), m.roughnessTexels ? 0.0 : 0.5 * (m.alphaX + m.alphaY)};
        const auto found = std::find_if(keys.begin(), keys.end(),
                                        [&](const Key& k) { return k.map == key.map && k.roughness == key.roughness && k.alpha == key.alpha; });
        slots.push_back(int(found - keys.begin()));
        if (found == keys.end()) keys.push_back(key);
    }
    return slots;
}

std::string sceneDefines(const Scene& scene)
{
    const Vec3 forward = normalized(subtract(scene.cameraTarget, scene.cameraPosition));
    const Vec3 right = normalized(cross(forward, scene.cameraUp));
    const Vec3 up = cross(right, forward);
    std::string text;
    char line[256];
    auto scalar = [&](const char* name, double value) {
        std::snprintf(line, sizeof line, "#define %s %.9g\n", name, value);
        text += line;
    };
    auto vector = [&](const char* name, const Vec3& v) {
        std::snprintf(line, sizeof line, "#define %s vec3(%.9g, %.9g, %.9g)\n", name, v[0], v[1], v[2]);
        text += line;
    };
    constexpr double kDegrees = 3.14159265358979323846 / 180.0;
    vector("CAMERA_POSITION", scene.cameraPosition);
    vector("CAMERA_FORWARD", forward);
    vector("CAMERA_RIGHT", right);
    vector("CAMERA_UP", up);
    scalar("CAMERA_TAN_HALF_FOV_Y", std::tan(0.5 * scene.fovYDegrees * kDegrees));
    vector("LIGHT_DIRECTION", scene.lightDirection);
    vector("LIGHT_IRRADIANCE", scene.lightIrradiance);
    text += "#define SCENE_SHAPE " + std::to_string(static_cast<int>(scene.shape)) + "\n";
    scalar("CAMERA_NEAR", scene.nearDistance);
    scalar("CAMERA_FAR", scene.farDistance);
    scalar("SCENE_HEIGHT", scene.planeHeight);
    vector("SCENE_CENTER", scene.sphereCenter);
    scalar("SCENE_RADIUS", scene.sphereRadius);
    text += "#define SCENE_PERTURBATION " + std::to_string(static_cast<int>(scene.perturbation)) + "\n";
    scalar("SCENE_AMPLITUDE", scene.amplitude);
    scalar("SCENE_FREQUENCY", scene.frequency);
    scalar("SCENE_TANGENT_ANGLE", scene.tangentAngleDegrees * kDegrees);
    text += std::string("#define SCENE_TANGENT_BROKEN ") + (scene.tangentBroken ? "1" : "0") + "\n";
    scalar("SCENE_TANGENT_CELLS", scene.tangentCellsPerUnit);
    // Per material, GLSL arrays indexed by SurfacePoint.material (harness/trade/shaders/shading.glsl).
    const std::size_t count = scene.materials.size();
    auto array = [&](const char* name, auto value) {
        text += std::string("#define ") + name + " float[" + std::to_string(count) + "](";
        for (std::size_t i = 0; i < count; ++i) {
            std::snprintf(line, sizeof line, "%s%.9g", i ? ", " : "", double(value(scene.materials[i])));
            text += line;
        }
        text += ")\n";
    };
    text += "#define MATERIAL_COUNT " + std::to_string(count) + "\n";
    scalar("MATERIAL_STRIPE_WIDTH", scene.stripeWidth);
    array("MATERIAL_ALPHA_X", [](const Material& m) { return m.alphaX; });
    array("MATERIAL_ALPHA_Y", [](const Material& m) { return m.alphaY; });
    array("MATERIAL_F0", [](const Material& m) { return m.f0; });
    array("MATERIAL_DIFFUSE", [](const Material& m) { return m.diffuse; });
    array("MATERIAL_HAS_NORMAL_MAP", [](const Material& m) { return m.hasNormalMap() ? 1.0 : 0.0; });
    array("MATERIAL_HAS_ROUGHNESS_MAP", [](const Material& m) { return m.hasRoughnessMap() ? 1.0 : 0.0; });
    array("MATERIAL_TILES_PER_UNIT", [](const Material& m) { return m.normalMap ? m.normalMap->tilesPerUnit : 1.0; });
    text += std::string("#define SCENE_NORMAL_MAPPED ") + (scene.normalMapped() ? "1" : "0") + "\n";
    if (scene.shape == Shape::Model) {
        // A mesh scene's maps sit in slots of three textures, one per mapped material (maps.cpp,
        // sceneTextures), -1 for none; each material's UV transform as two rows.
        const std::vector<int> slots = materialMapSlots(scene);
        text += "#define MATERIAL_MAP_SLOT int[" + std::to_string(count) + "](";
        for (std::size_t i = 0; i < count; ++i) text += (i ? ", " : "") + std::to_string(slots[i]);
        text += ")\n#define TRADE_MAP_SLOT_COUNT " + std::to_string(std::max(1, *std::max_element(slots.begin(), slots.end()) + 1)) + "\n";
        // Clear coats (pixel.glsl, tradeCoated): each material's coat lobe, itself where it has none
        // (then with weight 0, so that every pixel runs the same filters in uniform control flow).
        bool coated = false;
        text += "#define MATERIAL_COAT_LAYER int[" + std::to_string(count) + "](";
        for (std::size_t i = 0; i < count; ++i) {
            const int layer = scene.materials[i].coatLayer;
            coated |= layer >= 0;
            text += (i ? ", " : "") + std::to_string(layer >= 0 ? layer : int(i));
        }
        text += ")\n";
        array("MATERIAL_COAT_FACTOR", [](const Material& m) { return m.coatLayer >= 0 ? m.coatFactor : 0.0; });
        text += std::string("#define SCENE_COATED ") + (coated ? "1" : "0") + "\n";
        for (int row = 0; row < 2; ++row) {
            text += "#define MATERIAL_UV_ROW" + std::to_string(row) + " vec3[" + std::to_string(count) + "](";
            for (std::size_t i = 0; i < count; ++i) {
                const auto& m = scene.materials[i].uvTransform;
                std::snprintf(line, sizeof line, "%svec3(%.9g, %.9g, %.9g)", i ? ", " : "", m[3 * row], m[3 * row + 1], m[3 * row + 2]);
                text += line;
            }
            text += ")\n";
        }
    }
    scalar("SIGMA2", scene.sigma2);
    scalar("KAPPA", scene.kappa);
    return text;
}

} // namespace specaa::trade
