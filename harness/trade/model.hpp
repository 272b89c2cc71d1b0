// specaa trade: a user's own glTF 2.0 asset (.gltf with its buffers and images, or .glb) as the
// study's scene: its triangles in world space with their vertex normals, tangents and texture
// coordinates, and per glTF material what the GGX study models (roughness factor and texture,
// normal texture and scale, KHR_texture_transform, KHR_materials_clearcoat's roughness and normal).
// Read through tinygltf (Debian's libtinygltf-dev); docs/trade.md, "Your own asset", says why that
// library, what is read, what is named as ignored and what is refused.
#pragma once

#include "prefilter/prefilter.hpp"
#include "trade/renderer.hpp"
#include "trade/scene.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace specaa::trade {

// What the loader accepts, so that every input ends in bounded time and memory.
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{1} << 30; // the .gltf/.glb and each file it names
inline constexpr std::size_t kMaxModelTriangles = std::size_t{1} << 24;       // after instancing by nodes
inline constexpr std::size_t kMaxModelNodeDepth = 64;
inline constexpr std::size_t kMaxModelMaterials = 64;

// One glTF texture a material reads: the decoded image as the study's prefilter wants it.
struct ModelTexture {
    int image = -1;                                      // glTF image index (for names and sharing)
    std::string name;                                    // "image 3 'RibsNormal'"
    std::array<double, 6> uvTransform{1, 0, 0, 0, 1, 0}; // KHR_texture_transform: uv' = (m0 u + m1 v + m2, m3 u + m4 v + m5)
};

// A glTF material as the study shades it (or, as ModelMaterial::coat, its clear-coat lobe).
struct ModelMaterial {
    std::string name;                             // the glTF name (made unique), or "material N"
    double perceptualRoughness = 1;               // roughnessFactor
    double f0 = 0.04, diffuse = 0;                // from baseColorFactor's luminance and metallicFactor
    std::optional<ModelTexture> roughnessTexture; // metallicRoughnessTexture, channel G
    std::optional<ModelTexture> normalTexture;
    double normalScale = 1;
    std::shared_ptr<const prefilter::NormalMap> normalTexels;       // normalTexture decoded, its scale applied
    std::shared_ptr<const prefilter::RoughnessMap> roughnessTexels; // channel G times roughnessFactor
    // KHR_materials_clearcoat, where clearcoatFactor > 0: the coat's lobe as a material of its own
    // (f0 1 and no diffuse term: the layering's Fresnel weight is applied in the shader), with
    // clearcoatRoughnessFactor and clearcoatRoughnessTexture as its roughness and
    // clearcoatNormalTexture as its normal map (none: the vertex normal, as the extension says).
    double clearcoat = 0; // clearcoatFactor
    std::shared_ptr<const ModelMaterial> coat;
};

struct ModelCamera {
    std::array<double, 3> position{0, 0, 0}, target{0, 0, -1}, up{0, 1, 0};
    double fovYDegrees = 40;
};

struct Model {
    std::filesystem::path file;
    std::string name;                   // the file's stem
    std::vector<MeshVertex> vertices;   // world space, material index per vertex
    std::vector<std::uint32_t> indices; // triangle list, counter-clockwise front faces
    std::vector<ModelMaterial> materials;
    std::optional<ModelCamera> camera; // the scene's first camera node, if any
    std::array<double, 3> boundsMin{0, 0, 0}, boundsMax{0, 0, 0};
    std::size_t generatedTangentVertices = 0, generatedNormalVertices = 0;
    std::vector<std::string> notes; // what was ignored or constructed, one line each, once
};

// Reads and checks the asset. Throws specaa::Error with one line naming the file and the cause
// ("model F: accessor 3 (POSITION of mesh 0 primitive 1): element 7 is not finite"); refuses glTF 1.0,
// files past kMaxModelFileBytes, data past its buffer, indices past the vertices, non-finite or
// zero-length vectors, recursive nodes, no scene, zero triangles, normal maps whose UVs cannot give
// a tangent, images that are not PNG or JPEG or are larger than prefilter::kMaxSide. Images are
// decoded (tinygltf's own decoder, in every build) only where a material's or its coat's normal or
// roughness texture needs them.
[[nodiscard]] Model loadModel(const std::filesystem::path& file);

// A camera that frames the bounds: from +z and a little above, looking at their centre, fov 40.
[[nodiscard]] ModelCamera framingCamera(const Model& model);

// What a user may set about the view of their asset (specaa trade --camera, --light).
struct ModelView {
    std::string camera; // "PX,PY,PZ,TX,TY,TZ,FOV" (world units, degrees); empty: the asset's first camera, else framingCamera
    std::string light;  // "X,Y,Z" towards the light; empty: from over the camera's right shoulder
    double roughness =
        0; // > 0: a what-if, every material's perceptual roughness (those with a roughness texture keep it, a clear coat keeps its own)
};

// The study's scene of an asset: its materials as the scene's (alpha = roughness^2), the camera
// and light, the depth range from the bounds. Throws specaa::Error (one line) for a bad --camera or
// --light, a camera inside the asset's bounds' near plane, or more distinct map sets than the
// study's texture slots (kMaxTextures / 3).
[[nodiscard]] Scene sceneFromModel(const std::shared_ptr<const Model>& model, const ModelView& view);

} // namespace specaa::trade
