// specaa trade: a scene is a small JSON file (schema in docs/trade.md): one analytic surface, a
// pinhole camera, one directional light and one GGX material, or up to four in stripes, each
// optionally with a normal map and a roughness map. Nothing else is modelled.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace specaa::prefilter {
struct NormalMap;
struct RoughnessMap;
} // namespace specaa::prefilter

namespace specaa::trade {

struct Model;

using Vec3 = std::array<double, 3>;

enum class Shape { Plane, Sphere, Model }; // Model: a glTF asset's triangles (trade/model.hpp)
enum class Perturbation { None, Bumps, Ridges };

constexpr std::size_t kMaxMaterials = 4;

// A tangent-space normal map laid over the surface's (u, v) coordinates.
struct NormalMapSource {
    std::string builtin;        // a built-in map (builtinNormalMapNames()), or empty
    std::filesystem::path file; // otherwise an image file (a relative path is taken from the scene file's folder)
    double tilesPerUnit = 1;    // map repeats per world unit of u and v
    bool greenDown = false;     // DirectX convention: green is -v (OpenGL's, the default, is +v)
};

struct Material {
    std::string name = "material";
    double alphaX = 0.1, alphaY = 0.1; // GGX alpha (not perceptual, not squared) along t and b
    double f0 = 0.04;
    double diffuse = 0; // Lambert albedo
    std::optional<NormalMapSource> normalMap;
    std::filesystem::path roughnessMap; // perceptual roughness, same tiling and size as the normal map;
                                        // replaces alphaX = alphaY (isotropic materials only); empty: none
    int roughnessMapChannel = 0;        // which channel holds it (glTF's metallicRoughness: 1)
    // A glTF material's maps, decoded by the model loader: a normal map (or, for a roughness
    // texture alone, a flat one of its size that carries it through the same chain) and its
    // roughness; the UV transform uv' = (m0 u + m1 v + m2, m3 u + m4 v + m5).
    std::shared_ptr<const prefilter::NormalMap> mapTexels;
    bool mapTexelsAreNormals = false;
    std::shared_ptr<const prefilter::RoughnessMap> roughnessTexels;
    std::array<double, 6> uvTransform{1, 0, 0, 0, 1, 0};
    // A glTF clear coat (KHR_materials_clearcoat): the index of the material that is this one's
    // coat lobe, and its clearcoatFactor; a coat lobe itself sets coatOf to its base's index. Coat
    // lobes are materials of the scene (their maps take slots, the filters run on them) that no
    // pixel is labelled with: the per-material figures are the base's, coat included.
    int coatLayer = -1;
    double coatFactor = 0;
    int coatOf = -1;

    [[nodiscard]] bool anisotropic() const { return alphaX != alphaY; }
    [[nodiscard]] bool hasNormalMap() const { return normalMap.has_value() || (mapTexels && mapTexelsAreNormals); }
    [[nodiscard]] bool hasRoughnessMap() const { return !roughnessMap.empty() || roughnessTexels != nullptr; }
    [[nodiscard]] bool hasMaps() const { return normalMap.has_value() || mapTexels != nullptr; }
};

struct Scene {
    std::string name;
    std::string about; // why the scene exists (which filter family is at stake)
    Vec3 cameraPosition{0, -4, 3};
    Vec3 cameraTarget{0, 0, 0};
    Vec3 cameraUp{0, 0, 1};
    double fovYDegrees = 40;
    Vec3 lightDirection{0, 1, 1}; // towards the light (normalised by the shader)
    Vec3 lightIrradiance{1, 1, 1};
    Shape shape = Shape::Plane;
    double planeHeight = 0; // plane z = planeHeight, normal +z
    Vec3 sphereCenter{0, 0, 0};
    double sphereRadius = 1;
    Perturbation perturbation = Perturbation::None;
    double amplitude = 0;           // world units
    double frequency = 0;           // radians per world unit
    double tangentAngleDegrees = 0; // turns the surface's tangent in its plane
    bool tangentBroken = false;     // a random extra angle per cell
    double tangentCellsPerUnit = 1;
    std::vector<Material> materials{Material{}};    // one, or up to kMaxMaterials in stripes
    double stripeWidth = 1;                         // world units of u per material stripe (material i covers stripes i, i + n, ...)
    double exposure = 1;                            // the tone map is x e / (1 + x e) per channel
    std::shared_ptr<const Model> model;             // Shape::Model: the asset (its materials are `materials`, in order)
    double nearDistance = 0.01, farDistance = 1000; // Shape::Model: the depth range along the camera's forward axis
    double sigma2 = 0.159154943091895336;           // Gaussian pixel filter of the reference and the filters, px^2
    double kappa = 0.18;

    [[nodiscard]] bool anisotropic() const
    {
        for (const Material& m : materials) {
            if (m.anisotropic()) return true;
        }
        return false;
    }
    [[nodiscard]] bool normalMapped() const
    {
        for (const Material& m : materials) {
            if (m.hasMaps()) return true;
        }
        return false;
    }
};

// Names of the built-in scenes (harness/trade/scenes/<name>.json under the source root), in
// report order.
[[nodiscard]] const std::vector<std::string>& builtinSceneNames();
// Names of the built-in normal maps: the project's procedural ones and, from Debian's
// assimp-testmodels, Khronos' ClearCoatTest maps (docs/trade.md says where each comes from).
[[nodiscard]] const std::vector<std::string>& builtinNormalMapNames();
// Where a built-in third-party map (a normal map, or the clearcoat-roughness-stripes roughness map)
// is read from, in Debian's assimp-testmodels; empty for the project's procedural maps.
[[nodiscard]] std::string builtinMapFile(const std::string& name);
[[nodiscard]] std::filesystem::path builtinScenePath(const std::filesystem::path& sourceRoot, const std::string& name);

// Reads and checks a scene file. Throws specaa::Error with one line naming the file and the field
// ("scene F: field material.alphaX: must be a number in [0.001, 1]"); never echoes unbounded text.
[[nodiscard]] Scene loadScene(const std::filesystem::path& path);

// Which slot of three map textures each material reads (maps.cpp's sceneTextures order): one per
// material for the analytic scenes; for a model, one per distinct set of maps, -1 for none.
[[nodiscard]] std::vector<int> materialMapSlots(const Scene& scene);

// The scene as GLSL #defines for harness/trade/shaders (SCENE_*, CAMERA_*, LIGHT_*, MATERIAL_*,
// SIGMA2, KAPPA).
[[nodiscard]] std::string sceneDefines(const Scene& scene);

} // namespace specaa::trade
