// specaa trade --model: the glTF loader on Debian's assimp-testmodels (read from /usr/share at run
// time, never copied) and on broken assets of its own, and a small study of a real asset.
#include "common/process.hpp"

#include "common/error.hpp"
#include "trade/model.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>

namespace {

using nlohmann::json;
using specaa::test::expectOneLineError;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

const std::filesystem::path kSamples = "/usr/share/assimp/models/glTF2";

// Missing samples are a failure, never a skip: the package is in the README's list.
std::filesystem::path sample(const std::string& relative)
{
    const std::filesystem::path path = kSamples / relative;
    EXPECT_TRUE(std::filesystem::exists(path)) << path << " is missing: apt-get install assimp-testmodels";
    return path;
}

std::string loadError(const std::filesystem::path& file)
{
    try {
        (void)specaa::trade::loadModel(file);
    } catch (const specaa::Error& e) {
        return e.what();
    }
    return {};
}

std::string base64(const std::string& bytes)
{
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::uint32_t a = std::uint8_t(bytes[i]), b = i + 1 < bytes.size() ? std::uint8_t(bytes[i + 1]) : 0,
                            c = i + 2 < bytes.size() ? std::uint8_t(bytes[i + 2]) : 0;
        const std::uint32_t n = (a << 16) | (b << 8) | c;
        out += alphabet[(n >> 18) & 63];
        out += alphabet[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[n & 63] : '=';
    }
    return out;
}

template <typename T> std::string bytesOf(const std::vector<T>& values)
{
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A unit quad in z = 0 facing +z, two triangles: positions, normals, UVs and indices in one
// embedded buffer; `edit` changes the document before it is written.
std::filesystem::path writeQuad(const std::filesystem::path& dir, const std::string& name, const std::function<void(json&)>& edit,
                                std::vector<float> uvs = {0, 0, 1, 0, 1, 1, 0, 1})
{
    const std::vector<float> positions{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> normals{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<std::uint16_t> indices{0, 1, 2, 0, 2, 3};
    const std::string buffer = bytesOf(positions) + bytesOf(normals) + bytesOf(uvs) + bytesOf(indices);
    json document;
    document["asset"] = {{"version", "2.0"}};
    document["scene"] = 0;
    document["scenes"] = json::array({json{{"nodes", {0}}}});
    document["nodes"] = json::array({json{{"mesh", 0}}});
    json primitive = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}};
    document["meshes"] = json::array({json{{"primitives", json::array({primitive})}}});
    document["materials"] = json::array({json{{"name", "quad"}, {"pbrMetallicRoughness", {{"roughnessFactor", 0.2}, {"metallicFactor", 1.0}}}}});
    document["buffers"] = json::array({json{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}});
    auto view = [](int offset, int length) { return json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}}; };
    document["bufferViews"] = json::array({view(0, 48), view(48, 48), view(96, 32), view(128, 12)});
    auto accessor = [](int view, int type, int count, const char* shape) {
        return json{{"bufferView", view}, {"componentType", type}, {"count", count}, {"type", shape}};
    };
    document["accessors"] =
        json::array({accessor(0, 5126, 4, "VEC3"), accessor(1, 5126, 4, "VEC3"), accessor(2, 5126, 4, "VEC2"), accessor(3, 5123, 6, "SCALAR")});
    document["accessors"][0]["min"] = {0, 0, 0};
    document["accessors"][0]["max"] = {1, 1, 0};
    edit(document);
    const std::filesystem::path path = dir / (name + ".gltf");
    std::ofstream(path) << document.dump();
    return path;
}

// A flat 4 x 4 normal map, PNG, beside the asset.
void writeFlatNormalPng(const std::filesystem::path& path)
{
    std::vector<unsigned char> texels(4 * 4 * 3);
    for (std::size_t i = 0; i < texels.size(); i += 3) texels[i] = 128, texels[i + 1] = 128, texels[i + 2] = 255;
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(4, 4, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
    ASSERT_TRUE(out->close());
}

void addNormalTexture(json& document, const std::string& uri)
{
    document["images"] = {{{"uri", uri}}};
    document["textures"] = {{{"source", 0}}};
    document["materials"][0]["normalTexture"] = {{"index", 0}};
}

TEST(Model, ReadsThePackagedSamplesWithTheirNodesAndMaps)
{
    const specaa::trade::Model engine = specaa::trade::loadModel(sample("2CylinderEngine-glTF-Binary/2CylinderEngine.glb"));
    // 75730 triangles in its meshes; nodes instance some of them more than once.
    EXPECT_GT(engine.indices.size() / 3, 75730U);
    EXPECT_TRUE(engine.camera.has_value()) << "its first camera is read";
    EXPECT_EQ(engine.generatedTangentVertices, 0U) << "no maps: no tangents needed";
    for (const specaa::trade::MeshVertex& v : engine.vertices) {
        const double length = std::sqrt(v.normal[0] * v.normal[0] + v.normal[1] * v.normal[1] + v.normal[2] * v.normal[2]);
        ASSERT_NEAR(length, 1.0, 1e-5) << "world-space normals stay unit through the node transforms";
    }
    const specaa::trade::Model coat = specaa::trade::loadModel(sample("ClearCoat-glTF/ClearCoatTest.gltf"));
    std::size_t mapped = 0;
    for (const specaa::trade::ModelMaterial& m : coat.materials) mapped += m.normalTexels && m.normalTexture ? 1 : 0;
    EXPECT_GE(mapped, 5U) << "ClearCoatTest's normal-mapped materials";
    EXPECT_GT(coat.generatedTangentVertices, 0U) << "it has no TANGENT: tangents are generated where maps are";
    // KHR_materials_clearcoat: each coated material carries its coat lobe with the coat's own
    // roughness (0.03, raised to the floor), roughness texture and normal map.
    std::map<std::string, const specaa::trade::ModelMaterial*> byName;
    for (const specaa::trade::ModelMaterial& m : coat.materials) byName[m.name] = &m;
    for (const char* name :
         {"Simple_Coated", "Partial_Coated", "RoughVariations_Coated", "BaseNorm_Coated", "CoatNorm_Coated", "SharedNorm_Coated"}) {
        ASSERT_TRUE(byName.count(name)) << name;
        ASSERT_TRUE(byName[name]->coat) << name << " is coated";
        EXPECT_EQ(byName[name]->clearcoat, 1.0) << name;
        EXPECT_EQ(byName[name]->coat->f0, 1.0) << name << ": the coat's Fresnel is the layering weight, not the lobe's";
    }
    for (const char* name : {"Simple_Base", "Simple_Coating", "CoatNorm_Coating"}) EXPECT_FALSE(byName.at(name)->coat) << name;
    EXPECT_NEAR(byName["Simple_Coated"]->coat->perceptualRoughness, 0.0316, 1e-4);
    EXPECT_NEAR(byName["Simple_Coated"]->perceptualRoughness, 0.44, 1e-6) << "the base keeps its own roughness";
    EXPECT_FALSE(byName["Simple_Coated"]->coat->normalTexels) << "no clearcoatNormalTexture: the coat has the vertex normal";
    EXPECT_TRUE(byName["CoatNorm_Coated"]->coat->normalTexture.has_value()) << "clearcoatNormalTexture";
    EXPECT_FALSE(byName["CoatNorm_Coated"]->normalTexture.has_value()) << "the base under it has no normal map";
    EXPECT_TRUE(byName["BaseNorm_Coated"]->normalTexture.has_value() && !byName["BaseNorm_Coated"]->coat->normalTexels)
        << "a mapped base under a smooth coat";
    EXPECT_TRUE(byName["RoughVariations_Coated"]->coat->roughnessTexels) << "clearcoatRoughnessTexture";
    bool notedCoatTexture = false;
    for (const std::string& note : coat.notes)
        notedCoatTexture |= note.find("'Partial_Coated' KHR_materials_clearcoat: clearcoatTexture ignored") != std::string::npos;
    EXPECT_TRUE(notedCoatTexture) << "what is not modelled is said";
}

TEST(Model, BrokenPackagedAssetsEndInOneLineNamingTheCause)
{
    const std::vector<std::pair<std::string, std::string>> cases{
        {"IndexOutOfRange/IndexOutOfRange.gltf", "past its 24 vertices"},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "past its 24 vertices"},
        {"MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
        {"SchemaFailures/sceneWrongType.gltf", "model "},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "not finite"},
        {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", "unit normals"},
        {"RecursiveNodes/RecursiveNodes.gltf", "recursive nodes"},
        {"TestNoRootNode/NoScene.gltf", "no scene"},
        {"TestNoRootNode/SceneWithoutNodes.gltf", "no triangles"},
        {"draco/2CylinderEngine.gltf", "KHR_draco_mesh_compression"},
        {"../glTF/BoxTextured-glTF/BoxTextured.gltf", "only glTF 2.0 is read"},
        {"../glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", "not a glTF 2.0 file"}, // glTF 1.0 without asset.version
    };
    for (const auto& [file, cause] : cases) {
        const std::string error = loadError(sample(file));
        EXPECT_NE(error.find(cause), std::string::npos) << file << ": " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << file;
        EXPECT_LT(error.size(), 400U) << file;
    }
}

TEST(Model, HostileAssetsOfItsOwnEndInOneLine)
{
    const auto dir = scratchDirectory("model-hostile-" + std::to_string(getpid()));
    writeFlatNormalPng(dir / "flat.png");
    std::ofstream(dir / "not-an-image.png") << "hello, not a PNG";
    const std::vector<std::tuple<std::string, std::function<void(json&)>, std::string>> cases{
        {"index-count-2-31", [](json& d) { d["accessors"][3]["count"] = std::uint64_t{1} << 31; }, "elements need"},
        {"buffer-4gb", [](json& d) { d["buffers"][0]["byteLength"] = std::uint64_t{1} << 32; }, "Failed to decode"},
        {"uri-not-base64", [](json& d) { d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@ not base64 @@@@"; }, "Failed to decode"},
        {"image-not-an-image", [](json& d) { addNormalTexture(d, "not-an-image.png"); }, "not a PNG or JPEG"},
        {"texture-past-the-end",
         [](json& d) {
             d["materials"][0]["normalTexture"] = {{"index", 5}};
         },
         "texture 5 does not exist"},
        {"zero-triangles", [](json& d) { d["accessors"][3]["count"] = 2; }, "no triangles"},
        {"view-past-the-buffer", [](json& d) { d["bufferViews"][0]["byteLength"] = 4096; }, "ends at byte 4096 of a 140-byte buffer"},
        {"required-extension",
         [](json& d) {
             d["extensionsRequired"] = {"KHR_mesh_quantization"};
             d["extensionsUsed"] = {"KHR_mesh_quantization"};
         },
         "KHR_mesh_quantization"},
    };
    for (const auto& [name, edit, cause] : cases) {
        const std::string error = loadError(writeQuad(dir, name, edit));
        EXPECT_NE(error.find(cause), std::string::npos) << name << ": " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << name;
        EXPECT_LT(error.size(), 400U) << name;
    }
    // Every corner at one UV: no tangent can be formed for the normal map.
    const std::string degenerate = loadError(
        writeQuad(dir, "degenerate-uv", [](json& d) { addNormalTexture(d, "flat.png"); }, {0.5F, 0.5F, 0.5F, 0.5F, 0.5F, 0.5F, 0.5F, 0.5F}));
    EXPECT_NE(degenerate.find("degenerate UV layout"), std::string::npos) << degenerate;
    // The same quad with a real layout loads, its generated tangent along +u; the quad's v grows
    // along +y, so the bitangent (image-up, against glTF's v) is -y = -cross(n, t): w = -1.
    const specaa::trade::Model quad = specaa::trade::loadModel(writeQuad(dir, "good", [](json& d) { addNormalTexture(d, "flat.png"); }));
    ASSERT_EQ(quad.vertices.size(), 4U);
    EXPECT_NEAR(quad.vertices[0].tangent[0], 1.0F, 1e-6F);
    EXPECT_EQ(quad.vertices[0].tangent[3], -1.0F) << "glTF's v grows down the image; the bitangent points up it, against +v";
}

TEST(Model, BadAssetsEndBeforeAnyDeviceWorkAndWriteNothing)
{
    const auto dir = scratchDirectory("model-cli-" + std::to_string(getpid()));
    for (const std::string& file : {sample("RecursiveNodes/RecursiveNodes.gltf").string(), (dir / "absent.glb").string(), std::string("/dev/zero")}) {
        const auto out = dir / "out";
        auto result = runSpecaa("trade --no-progress --model " + file + " --output " + out.string());
        expectOneLineError(result, "model ");
        EXPECT_FALSE(std::filesystem::exists(out)) << file << ": nothing is written for an asset that is refused";
    }
    auto camera =
        runSpecaa("trade --no-progress --no-images --model " + sample("BoxTextured-glTF-Binary/BoxTextured.glb").string() + " --camera 1,2,3");
    expectOneLineError(camera, "--camera: expected PX,PY,PZ,TX,TY,TZ,FOV");
}

// A small study of a real asset on the device: the mesh's supersampling converges on its
// reference (each accumulated pass its own nearest surface), every visible material gets advice
// by its glTF name, and validation stays silent.
TEST(Model, SmallStudyOfARealAssetConvergesAndAdvisesPerMaterial)
{
    const auto dir = scratchDirectory("model-study-" + std::to_string(getpid()));
    auto result = runSpecaa("trade --validation --no-progress --no-images --no-timing --size 48 --reference-samples 64 --frames 4 --model " +
                            sample("2CylinderEngine-glTF-Binary/2CylinderEngine.glb").string() +
                            " --model-roughness 0.2 --variant ss2x2 --variant ss4x4 --variant isotropic-jcgt --json " + (dir / "a.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.out << result.err;
    const json report = json::parse(readFile(dir / "a.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    std::map<std::string, double> rmse, bias;
    for (const json& v : scene["variants"]) {
        rmse[v["id"]] = v["rmseToneMapped"];
        bias[v["id"]] = v["bias"];
    }
    EXPECT_LT(rmse["ss4x4"], rmse["ss2x2"]);
    EXPECT_LT(rmse["ss2x2"], rmse["none"]);
    // The reference is the same rasterisation at 64 samples: 4x4 supersampling of it keeps its mean
    // within 2% (the silhouettes' coverage differs by at most a sample's share of edge pixels).
    EXPECT_NEAR(bias["ss4x4"], 1.0, 0.02);
    std::size_t advised = 0;
    for (const json& region : scene["materials"]) advised += region["name"].get<std::string>().rfind("Material_", 0) == 0 ? 1 : 0;
    EXPECT_GE(advised, 3U) << "the engine's visible materials, by their glTF names";
}

// The clear coat is shaded as the extension layers it: under a coat of weight 1, a base of radiance
// L_base and a coat lobe of radiance L_coat (without Fresnel) give (1 - F) L_base + F L_coat, F
// Schlick's at IOR 1.5 for n.v. Three quads seen head-on with the light behind the camera: the
// coated one, its base alone, and a bare metal of the coat's roughness with f0 1 (L_coat itself).
// Every view ray meets the quad within 14 degrees of its normal (camera 3 units away, fov 30), so
// F is 0.04 + 0.96 (1 - n.v)^5 = 0.04 to within 2e-8, and the reference means obey
// mean(coated) = 0.96 mean(base) + 0.04 mean(bare) up to float rounding of the sums (the three
// references shade the same samples; 1e-4 of the coat's term is far above float rounding, far below
// what a coat at the base's roughness or without its Fresnel weight would give).
TEST(Model, ClearCoatLayersItsOwnLobeUnderItsFresnelWeight)
{
    const auto dir = scratchDirectory("model-coat-" + std::to_string(getpid()));
    auto material = [](double baseColor, double roughness, bool coated) {
        json m = {{"name", "quad"},
                  {"pbrMetallicRoughness",
                   {{"baseColorFactor", {baseColor, baseColor, baseColor, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", roughness}}}};
        if (coated) m["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 1.0}, {"clearcoatRoughnessFactor", 0.3}};
        return m;
    };
    // The base: a rough dark metal (f0 0.2); the bare lobe: the coat's roughness at f0 1.
    const std::vector<std::pair<std::string, json>> quads{
        {"coated", material(0.2, 0.8, true)}, {"base", material(0.2, 0.8, false)}, {"bare", material(1.0, 0.3, false)}};
    std::map<std::string, double> mean;
    for (const auto& [name, m] : quads) {
        const auto file = writeQuad(dir, name, [&](json& d) {
            d["materials"][0] = m;
            if (name == "coated") d["extensionsUsed"] = {"KHR_materials_clearcoat"};
        });
        auto result =
            runSpecaa("trade --validation --no-progress --no-images --no-timing --size 32 --reference-samples 16 --frames 2 --variant none --model " +
                      file.string() + " --camera 0.5,0.5,3,0.5,0.5,0,30 --light 0,0,1 --json " + (dir / (name + ".json")).string());
        ASSERT_EQ(result.exitCode, 0) << result.out << result.err;
        const json report = json::parse(readFile(dir / (name + ".json")), nullptr, false);
        ASSERT_TRUE(report.is_object());
        mean[name] = report["scenes"][0]["reference"]["meanLinear"];
    }
    ASSERT_GT(mean["bare"], 0.0);
    ASSERT_GT(mean["base"], 0.0);
    EXPECT_NEAR(mean["coated"], 0.96 * mean["base"] + 0.04 * mean["bare"], 1e-4 * 0.04 * mean["bare"])
        << "coated " << mean["coated"] << ", base " << mean["base"] << ", bare coat lobe " << mean["bare"];
}

} // namespace
