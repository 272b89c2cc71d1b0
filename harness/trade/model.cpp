// Over 600 lines for one reason: the glTF loader checks an asset as the format nests it (buffers, accessors, meshes, materials, textures), each check one line of error.
#include "trade/model.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace specaa::trade {

namespace {

std::string shown(const std::filesystem::path& path) { return pathForMessage(path.string()); }

class Failure {
public:
    explicit Failure(const std::filesystem::path& file) : prefix_("model " + shown(file) + ": ") {}
    [[noreturn]] void fail(const std::string& why) const { throw Error(prefix_ + why); }
    [[nodiscard]] const std::string& prefix() const { return prefix_; }

private:
    std::string prefix_;
};

// --- Reading the file ------------------------------------------------------------------------

// The extensions the study reads; any other used one is named as ignored, any other required one refused.
const std::set<std::string> kReadExtensions{"KHR_materials_clearcoat", "KHR_texture_transform"};

bool isGlb(const std::string& bytes) { return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0; }

// glTF 1.0 has another schema, and a required extension the study does not read changes what the
// data means: both are refused from the JSON before tinygltf reads it as plain glTF 2.0.
void checkDocument(const std::string& bytes, const Failure& failure)
{
    std::string text;
    if (isGlb(bytes)) {
        std::uint32_t version = 0, jsonLength = 0, jsonType = 0;
        if (bytes.size() >= 20) {
            std::memcpy(&version, bytes.data() + 4, 4);
            std::memcpy(&jsonLength, bytes.data() + 12, 4);
            std::memcpy(&jsonType, bytes.data() + 16, 4);
        }
        if (version != 2) failure.fail("a binary glTF of version " + std::to_string(version) + ": only glTF 2.0 is read");
        if (jsonType != 0x4E4F534AU || std::uint64_t(jsonLength) + 20 > bytes.size()) failure.fail("a binary glTF whose first chunk is not its JSON");
        text = bytes.substr(20, jsonLength);
    }
    const nlohmann::json document = nlohmann::json::parse(isGlb(bytes) ? text : bytes, nullptr, false);
    if (document.is_discarded()) failure.fail("not JSON nor a binary glTF (.glb)");
    const auto asset = document.is_object() ? document.find("asset") : document.end();
    if (!document.is_object() || asset == document.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string()) {
        failure.fail("no asset.version: not a glTF 2.0 file");
    }
    const std::string version = (*asset)["version"];
    if (version.rfind("2.", 0) != 0)
        failure.fail("glTF " + quoteBounded(version, 12) + ": only glTF 2.0 is read (convert older assets, e.g. with gltf-pipeline)");
    const auto required = document.find("extensionsRequired");
    if (required != document.end() && required->is_array()) {
        for (const auto& extension : *required) {
            if (extension.is_string() && !kReadExtensions.count(extension.get<std::string>())) {
                failure.fail("it requires extension " + quoteBounded(extension.get<std::string>(), 48) + ", which the study does not read");
            }
        }
    }
}

// Every file tinygltf opens (buffers, images) is a regular file within the limit.
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*)
{
    try {
        const std::string bytes = readRegularFile("file", path, kMaxModelFileBytes);
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const Error& e) {
        if (err) *err += e.what();
        return false;
    }
}
bool fileExists(const std::string& path, void*)
{
    std::error_code error;
    return std::filesystem::exists(path, error);
}
std::string expandFilePath(const std::string& path, void*) { return path; }
bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*)
{
    if (err) *err += "the study writes no files into an asset";
    return false;
}

// Images are kept encoded (decoded later, only where a material needs them): width 0 marks that.
bool keepEncoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size, void*)
{
    image->image.assign(bytes, bytes + size);
    image->width = image->height = 0;
    return true;
}

tinygltf::Model readAsset(const std::filesystem::path& file, const Failure& failure)
{
    const std::string bytes = readRegularFile("model", file, kMaxModelFileBytes);
    checkDocument(bytes, failure);
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, nullptr});
    loader.SetImageLoader(&keepEncoded, nullptr);
    tinygltf::Model model;
    std::string error, warning;
    std::error_code ignored;
    const std::string folder = std::filesystem::absolute(file, ignored).parent_path().string();
    const bool ok = isGlb(bytes) ? loader.LoadBinaryFromMemory(&model, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                               static_cast<unsigned>(bytes.size()), folder)
                                 : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(), static_cast<unsigned>(bytes.size()), folder);
    if (!ok) failure.fail(boundedLine(error.empty() ? warning : error, 200));
    return model;
}

// --- Accessors -------------------------------------------------------------------------------

struct AccessorName {
    std::string attribute;
    int mesh = 0, primitive = 0;
};

// An accessor's elements as doubles, `components` per element, each checked against its view and
// buffer; normalised integers decoded as glTF says (unsigned k / (2^n - 1)).
std::vector<double> readAccessor(const tinygltf::Model& model, int index, int components, bool integerAllowed, const AccessorName& name,
                                 const Failure& failure)
{
    const std::string what = "accessor " + std::to_string(index) + " (" + name.attribute + " of mesh " + std::to_string(name.mesh) + " primitive " +
                             std::to_string(name.primitive) + ")";
    if (index < 0 || std::size_t(index) >= model.accessors.size()) failure.fail(what + ": no such accessor");
    const tinygltf::Accessor& accessor = model.accessors[std::size_t(index)];
    if (accessor.sparse.isSparse) failure.fail(what + ": sparse accessors are not read");
    const int type = accessor.type == TINYGLTF_TYPE_SCALAR ? 1
                     : accessor.type == TINYGLTF_TYPE_VEC2 ? 2
                     : accessor.type == TINYGLTF_TYPE_VEC3 ? 3
                     : accessor.type == TINYGLTF_TYPE_VEC4 ? 4
                                                           : 0;
    if (type != components) failure.fail(what + ": " + std::to_string(components) + " components expected");
    std::size_t componentBytes = 0;
    switch (accessor.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        componentBytes = 4;
        break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        componentBytes = 1;
        break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        componentBytes = 2;
        break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        componentBytes = 4;
        break;
    default:
        failure.fail(what + ": component type " + std::to_string(accessor.componentType) + " (read: float, unsigned byte, short or int)");
    }
    const bool isFloat = accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (!isFloat && !integerAllowed && !accessor.normalized) failure.fail(what + ": must be float or normalised");
    const std::uint64_t count = accessor.count;
    if (count > (std::uint64_t{1} << 32)) failure.fail(what + ": " + std::to_string(count) + " elements");
    std::vector<double> values;
    if (accessor.bufferView < 0) { // glTF: all zeros
        values.assign(count * std::size_t(components), 0.0);
        return values;
    }
    if (std::size_t(accessor.bufferView) >= model.bufferViews.size())
        failure.fail(what + ": buffer view " + std::to_string(accessor.bufferView) + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[std::size_t(accessor.bufferView)];
    if (view.buffer < 0 || std::size_t(view.buffer) >= model.buffers.size()) failure.fail(what + ": its buffer view names no buffer");
    const std::vector<unsigned char>& buffer = model.buffers[std::size_t(view.buffer)].data;
    const std::uint64_t elementBytes = componentBytes * std::uint64_t(components);
    const std::uint64_t stride = view.byteStride ? view.byteStride : elementBytes;
    if (stride < elementBytes)
        failure.fail(what + ": byte stride " + std::to_string(stride) + " is below its element's " + std::to_string(elementBytes));
    const std::uint64_t viewEnd = std::uint64_t(view.byteOffset) + view.byteLength;
    if (viewEnd > buffer.size()) {
        failure.fail(what + ": its buffer view ends at byte " + std::to_string(viewEnd) + " of a " + std::to_string(buffer.size()) + "-byte buffer");
    }
    const std::uint64_t needed = count == 0 ? 0 : std::uint64_t(accessor.byteOffset) + (count - 1) * stride + elementBytes;
    if (needed > view.byteLength) {
        failure.fail(what + ": " + std::to_string(count) + " elements need " + std::to_string(needed) + " bytes, its buffer view has " +
                     std::to_string(view.byteLength));
    }
    values.resize(count * std::size_t(components));
    const unsigned char* base = buffer.data() + view.byteOffset + accessor.byteOffset;
    const double maxCode = componentBytes == 1 ? 255.0 : componentBytes == 2 ? 65535.0 : 4294967295.0;
    for (std::uint64_t i = 0; i < count; ++i) {
        const unsigned char* element = base + i * stride;
        for (int c = 0; c < components; ++c) {
            const unsigned char* at = element + std::size_t(c) * componentBytes;
            double v = 0;
            if (isFloat) {
                float f = 0;
                std::memcpy(&f, at, 4);
                if (!std::isfinite(f)) failure.fail(what + ": element " + std::to_string(i) + " is not finite");
                v = f;
            } else {
                std::uint32_t k = 0;
                if (componentBytes == 1)
                    k = at[0];
                else if (componentBytes == 2) {
                    std::uint16_t s = 0;
                    std::memcpy(&s, at, 2);
                    k = s;
                } else
                    std::memcpy(&k, at, 4);
                v = accessor.normalized ? k / maxCode : double(k);
            }
            values[std::size_t(i) * std::size_t(components) + std::size_t(c)] = v;
        }
    }
    return values;
}

// --- Images ----------------------------------------------------------------------------------

// Width and height from a PNG's IHDR or a JPEG's SOF marker, before any decoding, so that no
// header can ask the decoder for more than kMaxSide texels a side. False for anything else.
bool imageSize(const std::vector<unsigned char>& bytes, int& width, int& height)
{
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    auto be = [&](std::size_t at, int n) {
        std::uint32_t v = 0;
        for (int i = 0; i < n; ++i) v = (v << 8) | bytes[at + std::size_t(i)];
        return v;
    };
    if (bytes.size() >= 24 && std::memcmp(bytes.data(), png, 8) == 0 && std::memcmp(bytes.data() + 12, "IHDR", 4) == 0) {
        width = int(std::min<std::uint32_t>(be(16, 4), 1U << 30));
        height = int(std::min<std::uint32_t>(be(20, 4), 1U << 30));
        return true;
    }
    if (bytes.size() >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
        std::size_t at = 2;
        while (at + 9 < bytes.size()) {
            if (bytes[at] != 0xFF) return false;
            const unsigned marker = bytes[at + 1];
            if (marker == 0xFF) {
                ++at;
                continue;
            }
            const std::size_t length = be(at + 2, 2);
            const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
            if (frame) {
                height = int(be(at + 5, 2));
                width = int(be(at + 7, 2));
                return true;
            }
            if (length < 2) return false;
            at += 2 + length;
        }
    }
    return false;
}

bool powerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

struct Decoded {
    int width = 0, height = 0, channels = 0;
    double maxCode = 255;
    std::vector<unsigned char> texels; // 8- or 16-bit codes, channels per texel
    [[nodiscard]] double value(std::size_t texel, int channel) const
    {
        const std::size_t at = texel * std::size_t(channels) + std::size_t(channel);
        if (maxCode > 255) {
            std::uint16_t code = 0;
            std::memcpy(&code, texels.data() + 2 * at, 2);
            return code / maxCode;
        }
        return texels[at] / maxCode;
    }
};

std::string imageName(const tinygltf::Model& model, int image)
{
    const std::string& name = model.images[std::size_t(image)].name;
    return "image " + std::to_string(image) + (name.empty() ? "" : " " + quoteBounded(name, 40));
}

// Decodes a glTF image (PNG or JPEG, glTF 2.0's core formats) with its size checked first.
Decoded decodeImage(const tinygltf::Model& model, int image, const Failure& failure)
{
    const std::string name = imageName(model, image);
    const tinygltf::Image& source = model.images[std::size_t(image)];
    int width = 0, height = 0;
    if (!imageSize(source.image, width, height)) failure.fail(name + ": not a PNG or JPEG image (glTF 2.0's image formats)");
    if (width < 1 || height < 1 || width > prefilter::kMaxSide || height > prefilter::kMaxSide) {
        failure.fail(name + ": " + std::to_string(width) + " x " + std::to_string(height) + " texels (1 to " + std::to_string(prefilter::kMaxSide) +
                     " a side)");
    }
    if (!powerOfTwo(width) || !powerOfTwo(height)) {
        failure.fail(name + ": " + std::to_string(width) + " x " + std::to_string(height) +
                     " texels: the study's mip chains need power-of-two sides (resize it, as engines do on import)");
    }
    tinygltf::Image decoded;
    decoded.name = source.name;
    std::string error, warning;
    // Expanded to RGBA (the loader's default): a grey image's value lands in G too, where glTF's
    // metallicRoughness texture keeps roughness.
    if (!tinygltf::LoadImageData(&decoded, image, &error, &warning, width, height, source.image.data(), int(source.image.size()), nullptr)) {
        failure.fail(name + ": " + boundedLine(error, 160));
    }
    Decoded result;
    result.width = decoded.width;
    result.height = decoded.height;
    result.channels = decoded.component;
    result.maxCode = decoded.bits == 16 ? 65535.0 : 255.0;
    result.texels = std::move(decoded.image);
    return result;
}

// --- Materials -------------------------------------------------------------------------------

constexpr double kMinPerceptualRoughness = 0.031622776601683794; // sqrt(0.001): the study's alpha floor

const tinygltf::Value* extensionValue(const tinygltf::ExtensionMap& extensions, const char* name)
{
    const auto found = extensions.find(name);
    return found == extensions.end() || !found->second.IsObject() ? nullptr : &found->second;
}
double numberOr(const tinygltf::Value& object, const char* key, double fallback)
{
    return object.Has(key) && object.Get(key).IsNumber() ? object.Get(key).GetNumberAsDouble() : fallback;
}

struct TextureReference {
    int index = -1, texCoord = 0;
    const tinygltf::Value* transform = nullptr; // its KHR_texture_transform, if any
};
// A textureInfo inside an extension's JSON (tinygltf parses those as plain values).
TextureReference referenceOf(const tinygltf::Value& object, const char* key)
{
    TextureReference reference;
    if (!object.Has(key) || !object.Get(key).IsObject()) return reference;
    const tinygltf::Value& info = object.Get(key);
    reference.index = info.Has("index") && info.Get("index").IsNumber() ? info.Get("index").GetNumberAsInt() : -1;
    reference.texCoord = info.Has("texCoord") && info.Get("texCoord").IsNumber() ? info.Get("texCoord").GetNumberAsInt() : 0;
    if (info.Has("extensions") && info.Get("extensions").Has("KHR_texture_transform") &&
        info.Get("extensions").Get("KHR_texture_transform").IsObject()) {
        reference.transform = &info.Get("extensions").Get("KHR_texture_transform");
    }
    return reference;
}
template <class Info> TextureReference referenceOf(const Info& info)
{
    return TextureReference{info.index, info.texCoord, extensionValue(info.extensions, "KHR_texture_transform")};
}

// The texture's image, its KHR_texture_transform and its sampler's wrap modes checked.
ModelTexture textureOf(const tinygltf::Model& model, TextureReference reference, const std::string& where, std::vector<std::string>& notes,
                       const Failure& failure)
{
    if (reference.index < 0 || std::size_t(reference.index) >= model.textures.size()) {
        failure.fail(where + ": texture " + std::to_string(reference.index) + " does not exist (the asset has " +
                     std::to_string(model.textures.size()) + ")");
    }
    if (reference.texCoord != 0) failure.fail(where + ": texCoord " + std::to_string(reference.texCoord) + " (only TEXCOORD_0 is read)");
    const tinygltf::Texture& texture = model.textures[std::size_t(reference.index)];
    if (texture.source < 0 || std::size_t(texture.source) >= model.images.size())
        failure.fail(where + ": texture " + std::to_string(reference.index) + " has no image");
    ModelTexture result;
    result.image = texture.source;
    result.name = imageName(model, texture.source);
    if (texture.sampler >= 0 && std::size_t(texture.sampler) < model.samplers.size()) {
        const tinygltf::Sampler& sampler = model.samplers[std::size_t(texture.sampler)];
        if ((sampler.wrapS != -1 && sampler.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT) ||
            (sampler.wrapT != -1 && sampler.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT)) {
            notes.push_back(where + ": its sampler's clamp or mirror wrap is read as REPEAT (the study's sampler)");
        }
    }
    if (const tinygltf::Value* transform = reference.transform) {
        double offset[2] = {0, 0}, scale[2] = {1, 1};
        if (transform->Has("offset") && transform->Get("offset").IsArray() && transform->Get("offset").ArrayLen() == 2) {
            for (int i = 0; i < 2; ++i) offset[i] = transform->Get("offset").Get(i).GetNumberAsDouble();
        }
        if (transform->Has("scale") && transform->Get("scale").IsArray() && transform->Get("scale").ArrayLen() == 2) {
            for (int i = 0; i < 2; ++i) scale[i] = transform->Get("scale").Get(i).GetNumberAsDouble();
        }
        const double rotation = numberOr(*transform, "rotation", 0.0);
        if (transform->Has("texCoord")) failure.fail(where + ": KHR_texture_transform's texCoord (only TEXCOORD_0 is read)");
        for (double x : {offset[0], offset[1], scale[0], scale[1], rotation}) {
            if (!std::isfinite(x) || std::fabs(x) > 1e6)
                failure.fail(where + ": KHR_texture_transform holds a value that is not finite or above 1e6");
        }
        // uv' = T R S uv, R's columns (cos, sin) and (-sin, cos) (the extension's definition).
        const double c = std::cos(rotation), s = std::sin(rotation);
        result.uvTransform = {c * scale[0], -s * scale[1], offset[0], s * scale[0], c * scale[1], offset[1]};
    }
    return result;
}

// Resamples a power-of-two roughness map to another power-of-two size: a box average of alpha2
// where it shrinks (the chain's own average), texel replication where it grows.
prefilter::RoughnessMap resampled(const prefilter::RoughnessMap& map, int width, int height)
{
    if (map.width == width && map.height == height) return map;
    prefilter::RoughnessMap out;
    out.width = width;
    out.height = height;
    out.perceptualRoughness.resize(std::size_t(width) * height);
    const int boxX = std::max(1, map.width / width), boxY = std::max(1, map.height / height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const int sx = int(std::int64_t(x) * map.width / width), sy = int(std::int64_t(y) * map.height / height);
            double alpha2 = 0;
            for (int dy = 0; dy < boxY; ++dy) {
                for (int dx = 0; dx < boxX; ++dx) {
                    const double r = map.perceptualRoughness[std::size_t(sy + dy) * map.width + std::size_t(sx + dx)];
                    alpha2 += r * r * r * r;
                }
            }
            out.perceptualRoughness[std::size_t(y) * width + x] = float(std::sqrt(std::sqrt(alpha2 / (boxX * boxY))));
        }
    }
    return out;
}

ModelMaterial readMaterial(const tinygltf::Model& model, int index, std::set<std::string>& names, std::vector<std::string>& notes,
                           const Failure& failure)
{
    ModelMaterial m;
    const tinygltf::Material& source = model.materials[std::size_t(index)];
    std::string name = source.name.empty() ? "material " + std::to_string(index) : boundedLine(source.name, 40);
    for (int k = 2; names.count(name); ++k) name = boundedLine(source.name, 40) + " (" + std::to_string(k) + ")";
    names.insert(name);
    m.name = name;
    const std::string where = "material " + quoteBounded(m.name, 40);
    const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
    const double metallic = std::clamp(pbr.metallicFactor, 0.0, 1.0);
    double luminance = 1.0;
    if (pbr.baseColorFactor.size() == 4)
        luminance = 0.2126 * pbr.baseColorFactor[0] + 0.7152 * pbr.baseColorFactor[1] + 0.0722 * pbr.baseColorFactor[2];
    if (!std::isfinite(luminance) || !std::isfinite(pbr.roughnessFactor)) failure.fail(where + ": a factor is not finite");
    luminance = std::clamp(luminance, 0.0, 1.0);
    m.f0 = 0.04 * (1.0 - metallic) + luminance * metallic;
    m.diffuse = luminance * (1.0 - metallic);
    m.perceptualRoughness = std::clamp(pbr.roughnessFactor, 0.0, 1.0);
    if (m.perceptualRoughness < kMinPerceptualRoughness) {
        notes.push_back(where + ": roughness " + std::to_string(m.perceptualRoughness) + " is raised to the study's floor 0.0316 (alpha 0.001)");
        m.perceptualRoughness = kMinPerceptualRoughness;
    }
    if (pbr.baseColorTexture.index >= 0) notes.push_back(where + ": baseColorTexture ignored (the study shades baseColorFactor's luminance)");
    if (source.emissiveTexture.index >= 0 ||
        (source.emissiveFactor.size() == 3 && source.emissiveFactor[0] + source.emissiveFactor[1] + source.emissiveFactor[2] > 0)) {
        notes.push_back(where + ": emission ignored (it does not alias with the specular lobe)");
    }
    if (source.occlusionTexture.index >= 0) notes.push_back(where + ": occlusionTexture ignored (one directional light, no ambient term)");
    if (source.alphaMode != "OPAQUE" && !source.alphaMode.empty())
        notes.push_back(where + ": alphaMode " + boundedLine(source.alphaMode, 8) + " rendered as OPAQUE");
    if (pbr.metallicRoughnessTexture.index >= 0) {
        m.roughnessTexture = textureOf(model, referenceOf(pbr.metallicRoughnessTexture), where + " metallicRoughnessTexture", notes, failure);
    }
    if (source.normalTexture.index >= 0) {
        m.normalTexture = textureOf(model, referenceOf(source.normalTexture), where + " normalTexture", notes, failure);
        m.normalScale = source.normalTexture.scale;
        if (!std::isfinite(m.normalScale) || std::fabs(m.normalScale) > 1e3) failure.fail(where + ": normalTexture.scale is not finite or above 1e3");
    }
    if (m.normalTexture && m.roughnessTexture && m.normalTexture->uvTransform != m.roughnessTexture->uvTransform) {
        failure.fail(where + ": its normal and roughness textures have different KHR_texture_transforms (the study's maps share one)");
    }
    if (const tinygltf::Value* coat = extensionValue(source.extensions, "KHR_materials_clearcoat")) {
        const double factor = numberOr(*coat, "clearcoatFactor", 0.0), coatRoughness = numberOr(*coat, "clearcoatRoughnessFactor", 0.0);
        if (!std::isfinite(factor) || !std::isfinite(coatRoughness)) failure.fail(where + ": a KHR_materials_clearcoat factor is not finite");
        m.clearcoat = std::clamp(factor, 0.0, 1.0);
        if (m.clearcoat > 0) {
            ModelMaterial lobe;
            lobe.name = m.name + " coat";
            const std::string coatWhere = where + " KHR_materials_clearcoat";
            // The coat's Fresnel (IOR 1.5) is the layering weight in the shader; its lobe has none.
            lobe.f0 = 1;
            lobe.diffuse = 0;
            lobe.perceptualRoughness = std::clamp(coatRoughness, 0.0, 1.0);
            if (lobe.perceptualRoughness < kMinPerceptualRoughness) {
                notes.push_back(coatWhere + ": clearcoatRoughnessFactor " + std::to_string(lobe.perceptualRoughness) +
                                " is raised to the study's floor 0.0316 (alpha 0.001)");
                lobe.perceptualRoughness = kMinPerceptualRoughness;
            }
            if (referenceOf(*coat, "clearcoatTexture").index >= 0) {
                notes.push_back(coatWhere + ": clearcoatTexture ignored (the coat is shaded at clearcoatFactor everywhere)");
            }
            const TextureReference roughnessReference = referenceOf(*coat, "clearcoatRoughnessTexture");
            if (roughnessReference.index >= 0)
                lobe.roughnessTexture = textureOf(model, roughnessReference, coatWhere + " clearcoatRoughnessTexture", notes, failure);
            const TextureReference normalReference = referenceOf(*coat, "clearcoatNormalTexture");
            if (normalReference.index >= 0) {
                lobe.normalTexture = textureOf(model, normalReference, coatWhere + " clearcoatNormalTexture", notes, failure);
                lobe.normalScale = numberOr(coat->Get("clearcoatNormalTexture"), "scale", 1.0);
                if (!std::isfinite(lobe.normalScale) || std::fabs(lobe.normalScale) > 1e3) {
                    failure.fail(coatWhere + ": clearcoatNormalTexture.scale is not finite or above 1e3");
                }
            }
            if (lobe.normalTexture && lobe.roughnessTexture && lobe.normalTexture->uvTransform != lobe.roughnessTexture->uvTransform) {
                failure.fail(coatWhere + ": its normal and roughness textures have different KHR_texture_transforms (the study's maps share one)");
            }
            m.coat = std::make_shared<const ModelMaterial>(std::move(lobe));
        }
    }
    return m;
}

// Decoded maps shared between materials that read the same image the same way.
struct MapCache {
    std::map<std::pair<int, double>, std::shared_ptr<const prefilter::NormalMap>> normals;                 // (image, scale)
    std::map<std::pair<int, int>, std::shared_ptr<const prefilter::NormalMap>> flats;                      // (width, height)
    std::map<std::tuple<int, double, int, int>, std::shared_ptr<const prefilter::RoughnessMap>> roughness; // (image, factor, size)
};

// Decodes the textures a material's maps need into the prefilter's maps, sized alike.
void decodeMaps(const tinygltf::Model& model, ModelMaterial& m, MapCache& cache, const Failure& failure)
{
    const std::string where = "material " + quoteBounded(m.name, 40);
    std::optional<prefilter::RoughnessMap> roughness;
    if (m.roughnessTexture) {
        const Decoded image = decodeImage(model, m.roughnessTexture->image, failure);
        prefilter::RoughnessMap map;
        map.width = image.width;
        map.height = image.height;
        map.perceptualRoughness.resize(std::size_t(image.width) * image.height);
        const int channel = image.channels >= 3 ? 1 : 0; // G; a grey image's one value
        for (std::size_t t = 0; t < map.perceptualRoughness.size(); ++t) {
            const double r = image.value(t, channel) * m.perceptualRoughness;
            map.perceptualRoughness[t] = float(std::max(r, kMinPerceptualRoughness));
        }
        roughness = std::move(map);
    }
    if (m.normalTexture) {
        auto& shared = cache.normals[{m.normalTexture->image, m.normalScale}];
        if (!shared) {
            const Decoded image = decodeImage(model, m.normalTexture->image, failure);
            if (image.channels < 3)
                failure.fail(where + " normalTexture: " + m.normalTexture->name + " has " + std::to_string(image.channels) +
                             " channels (RGB expected)");
            shared = std::make_shared<prefilter::NormalMap>(prefilter::normalMapFromValues(
                image.width, image.height, 3, true, [&](std::size_t t, int c) { return image.value(t, c); }, prefilter::GreenConvention::OpenGL,
                failure.prefix() + m.normalTexture->name, m.normalScale));
        }
        m.normalTexels = shared;
    } else if (roughness) {
        // A flat normal map of the roughness map's size carries it through the same chain.
        auto& shared = cache.flats[{roughness->width, roughness->height}];
        if (!shared) {
            auto flat = std::make_shared<prefilter::NormalMap>();
            flat->width = roughness->width;
            flat->height = roughness->height;
            flat->normalsTS.assign(std::size_t(flat->width) * flat->height * 3, 0.0F);
            for (std::size_t t = 0; t < flat->normalsTS.size(); t += 3) flat->normalsTS[t + 2] = 1.0F;
            flat->source = "flat normal map for " + where;
            shared = flat;
        }
        m.normalTexels = shared;
    }
    if (roughness) {
        auto& shared = cache.roughness[{m.roughnessTexture->image, m.perceptualRoughness, m.normalTexels->width, m.normalTexels->height}];
        if (!shared) shared = std::make_shared<prefilter::RoughnessMap>(resampled(*roughness, m.normalTexels->width, m.normalTexels->height));
        m.roughnessTexels = shared;
    }
}

// --- Geometry --------------------------------------------------------------------------------

glm::dmat4 localTransform(const tinygltf::Node& node, const Failure& failure, int index)
{
    const std::string where = "node " + std::to_string(index);
    for (const std::vector<double>* values : {&node.matrix, &node.translation, &node.rotation, &node.scale}) {
        for (double v : *values) {
            if (!std::isfinite(v)) failure.fail(where + ": its transform is not finite");
        }
    }
    if (node.matrix.size() == 16) {
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[std::size_t(4 * c + r)];
        }
        return m;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (node.translation.size() == 3) t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
    if (node.rotation.size() == 4)
        r = glm::mat4_cast(glm::normalize(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])));
    if (node.scale.size() == 3)
        s = glm::dmat4(glm::dvec4(node.scale[0], 0, 0, 0), glm::dvec4(0, node.scale[1], 0, 0), glm::dvec4(0, 0, node.scale[2], 0),
                       glm::dvec4(0, 0, 0, 1));
    return t * r * s;
}

// Per-vertex tangents for a primitive without TANGENT: the sum over its triangles of each
// triangle's dP/du, orthogonalised against the vertex normal, w from the sum of dP/dv' (v' = -v,
// image up, the bitangent glTF's normal maps point green along). MikkTSpace differs in splitting
// vertices where the frames of adjacent triangles disagree and in weighting by the corner angle;
// on a connected UV layout without mirrored seams the two agree to the weighting.
void generateTangents(std::vector<MeshVertex>& vertices, std::size_t first, const std::vector<std::uint32_t>& indices, std::size_t firstIndex,
                      const std::string& where, const Failure& failure)
{
    const std::size_t count = vertices.size() - first;
    std::vector<glm::dvec3> tangent(count, glm::dvec3(0.0)), bitangent(count, glm::dvec3(0.0));
    for (std::size_t i = firstIndex; i + 2 < indices.size(); i += 3) {
        const std::uint32_t k[3] = {indices[i], indices[i + 1], indices[i + 2]};
        const MeshVertex& a = vertices[k[0]];
        const MeshVertex& b = vertices[k[1]];
        const MeshVertex& c = vertices[k[2]];
        const glm::dvec3 e1(b.position[0] - a.position[0], b.position[1] - a.position[1], b.position[2] - a.position[2]);
        const glm::dvec3 e2(c.position[0] - a.position[0], c.position[1] - a.position[1], c.position[2] - a.position[2]);
        const double du1 = b.uv[0] - a.uv[0], dv1 = -(b.uv[1] - a.uv[1]), du2 = c.uv[0] - a.uv[0], dv2 = -(c.uv[1] - a.uv[1]);
        const double det = du1 * dv2 - du2 * dv1;
        if (!(std::fabs(det) > 1e-20)) continue; // a triangle without UV area adds nothing
        const glm::dvec3 t = (e1 * dv2 - e2 * dv1) / det, s = (e2 * du1 - e1 * du2) / det;
        for (std::uint32_t v : k) {
            tangent[v - first] += t;
            bitangent[v - first] += s;
        }
    }
    for (std::size_t v = 0; v < count; ++v) {
        MeshVertex& vertex = vertices[first + v];
        const glm::dvec3 n(vertex.normal[0], vertex.normal[1], vertex.normal[2]);
        glm::dvec3 t = tangent[v] - n * glm::dot(n, tangent[v]);
        const double length = glm::length(t);
        if (!(length > 1e-12 * (glm::length(tangent[v]) + 1e-300)) || !(length > 0)) {
            failure.fail(where + ": vertex " + std::to_string(v) +
                         "'s texture coordinates give no tangent (a degenerate UV layout); give the primitive a TANGENT attribute");
        }
        t /= length;
        const double w = glm::dot(glm::cross(n, t), bitangent[v]) < 0.0 ? -1.0 : 1.0;
        for (int c = 0; c < 3; ++c) vertex.tangent[c] = float(t[c]);
        vertex.tangent[3] = float(w);
    }
}

struct Builder {
    const tinygltf::Model& gltf;
    const Failure& failure;
    Model& model;
    std::vector<bool> materialNeedsTangents;
    std::set<std::string> ignoredOnce;
    std::size_t triangles = 0;

    void note(const std::string& text)
    {
        if (ignoredOnce.insert(text).second) model.notes.push_back(text);
    }

    void addPrimitive(const glm::dmat4& world, int meshIndex, int primitiveIndex)
    {
        const tinygltf::Primitive& primitive = gltf.meshes[std::size_t(meshIndex)].primitives[std::size_t(primitiveIndex)];
        const std::string where = "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(primitiveIndex);
        const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            note("primitives of mode " + std::to_string(mode) + " (points or lines) ignored: they have no specular lobe to filter");
            return;
        }
        if (!primitive.targets.empty()) note("morph targets ignored: the meshes are drawn in their rest pose");
        const auto attribute = [&](const char* name) {
            const auto found = primitive.attributes.find(name);
            return found == primitive.attributes.end() ? -1 : found->second;
        };
        if (attribute("POSITION") < 0) failure.fail(where + ": no POSITION");
        const AccessorName name{"POSITION", meshIndex, primitiveIndex};
        const std::vector<double> positions = readAccessor(gltf, attribute("POSITION"), 3, false, name, failure);
        const std::size_t count = positions.size() / 3;
        std::vector<double> normals, tangents, uvs;
        if (attribute("NORMAL") >= 0) normals = readAccessor(gltf, attribute("NORMAL"), 3, false, {"NORMAL", meshIndex, primitiveIndex}, failure);
        if (attribute("TANGENT") >= 0) tangents = readAccessor(gltf, attribute("TANGENT"), 4, false, {"TANGENT", meshIndex, primitiveIndex}, failure);
        if (attribute("TEXCOORD_0") >= 0)
            uvs = readAccessor(gltf, attribute("TEXCOORD_0"), 2, false, {"TEXCOORD_0", meshIndex, primitiveIndex}, failure);
        for (const auto* values : {&normals, &tangents, &uvs}) {
            if (!values->empty() && values->size() / (values == &tangents ? 4 : values == &uvs ? 2 : 3) != count) {
                failure.fail(where + ": its attributes have different counts");
            }
        }
        std::vector<std::uint32_t> corners;
        if (primitive.indices >= 0) {
            const std::vector<double> read = readAccessor(gltf, primitive.indices, 1, true, {"indices", meshIndex, primitiveIndex}, failure);
            corners.reserve(read.size());
            for (std::size_t i = 0; i < read.size(); ++i) {
                if (read[i] >= double(count)) {
                    failure.fail(where + ": index " + std::to_string(i) + " is " + std::to_string(std::uint64_t(read[i])) + ", past its " +
                                 std::to_string(count) + " vertices");
                }
                corners.push_back(std::uint32_t(read[i]));
            }
        } else {
            for (std::size_t i = 0; i < count; ++i) corners.push_back(std::uint32_t(i));
        }
        std::vector<std::uint32_t> list; // triangle list in the primitive's vertices
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            list.assign(corners.begin(), corners.begin() + std::ptrdiff_t(corners.size() / 3 * 3));
        } else {
            for (std::size_t i = 2; i < corners.size(); ++i) {
                if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
                    list.insert(list.end(), {corners[0], corners[i - 1], corners[i]});
                else if (i % 2 == 0)
                    list.insert(list.end(), {corners[i - 2], corners[i - 1], corners[i]});
                else
                    list.insert(list.end(), {corners[i - 1], corners[i - 2], corners[i]});
            }
        }
        triangles += list.size() / 3;
        if (triangles > kMaxModelTriangles) failure.fail("more than " + std::to_string(kMaxModelTriangles) + " triangles after instancing by nodes");

        std::uint32_t material = 0;
        if (primitive.material >= 0) {
            if (std::size_t(primitive.material) >= gltf.materials.size())
                failure.fail(where + ": material " + std::to_string(primitive.material) + " does not exist");
            material = std::uint32_t(primitive.material);
        } else {
            material = std::uint32_t(gltf.materials.size()); // the default material, appended
        }
        const bool mapped = material < materialNeedsTangents.size() && materialNeedsTangents[material];
        if (mapped && uvs.empty()) failure.fail(where + ": its material has a normal or roughness texture and the primitive no TEXCOORD_0");

        const glm::dmat3 linear(world);
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
        const double determinant = glm::determinant(linear);
        if (!(std::fabs(determinant) > 1e-30) || !std::isfinite(determinant)) failure.fail(where + ": its node's transform is singular");
        // Without NORMAL the glTF specification asks for flat normals: one vertex per corner.
        const bool flat = normals.empty();
        const std::size_t first = model.vertices.size(), firstIndex = model.indices.size();
        auto makeVertex = [&](std::uint32_t k) {
            MeshVertex v{};
            const glm::dvec3 p = glm::dvec3(world * glm::dvec4(positions[3 * k], positions[3 * k + 1], positions[3 * k + 2], 1.0));
            for (int c = 0; c < 3; ++c) v.position[c] = float(p[c]);
            if (!flat) {
                const glm::dvec3 n0(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]);
                const double length = glm::length(n0);
                if (!(std::fabs(length - 1.0) <= 0.01)) {
                    failure.fail(where + ": NORMAL of vertex " + std::to_string(k) + " has length " + std::to_string(length) +
                                 " (glTF requires unit normals)");
                }
                const glm::dvec3 n = glm::normalize(normalMatrix * n0);
                for (int c = 0; c < 3; ++c) v.normal[c] = float(n[c]);
            }
            if (!tangents.empty()) {
                const glm::dvec3 t0(tangents[4 * k], tangents[4 * k + 1], tangents[4 * k + 2]);
                const double w = tangents[4 * k + 3];
                if (!(std::fabs(glm::length(t0) - 1.0) <= 0.01) || !(std::fabs(std::fabs(w) - 1.0) <= 1e-6)) {
                    failure.fail(where + ": TANGENT of vertex " + std::to_string(k) + " is not a unit vector with w = +-1");
                }
                const glm::dvec3 t = glm::normalize(linear * t0);
                for (int c = 0; c < 3; ++c) v.tangent[c] = float(t[c]);
                v.tangent[3] = float(determinant < 0 ? -w : w); // a mirroring transform turns the bitangent over
            }
            if (!uvs.empty()) {
                v.uv[0] = float(uvs[2 * k]);
                v.uv[1] = float(uvs[2 * k + 1]);
            }
            v.material = material;
            return v;
        };
        if (flat) {
            for (std::size_t i = 0; i + 2 < list.size(); i += 3) {
                MeshVertex corner[3] = {makeVertex(list[i]), makeVertex(list[i + 1]), makeVertex(list[i + 2])};
                const glm::dvec3 a(corner[0].position[0], corner[0].position[1], corner[0].position[2]);
                const glm::dvec3 b(corner[1].position[0], corner[1].position[1], corner[1].position[2]);
                const glm::dvec3 c(corner[2].position[0], corner[2].position[1], corner[2].position[2]);
                glm::dvec3 n = glm::cross(b - a, c - a) * (determinant < 0 ? -1.0 : 1.0);
                const double length = glm::length(n);
                n = length > 0 ? n / length : glm::dvec3(0, 0, 1); // a triangle of no area covers no pixel
                for (MeshVertex& v : corner) {
                    for (int k = 0; k < 3; ++k) v.normal[k] = float(n[k]);
                    model.indices.push_back(std::uint32_t(model.vertices.size()));
                    model.vertices.push_back(v);
                }
            }
            model.generatedNormalVertices += list.size();
            note("primitives without NORMAL get flat normals, as the glTF specification asks");
        } else {
            for (std::size_t k = 0; k < count; ++k) model.vertices.push_back(makeVertex(std::uint32_t(k)));
            for (std::uint32_t k : list) model.indices.push_back(std::uint32_t(first + k));
        }
        if (determinant < 0) {
            for (std::size_t i = firstIndex; i + 2 < model.indices.size(); i += 3) std::swap(model.indices[i + 1], model.indices[i + 2]);
        }
        if (mapped && tangents.empty()) {
            generateTangents(model.vertices, first, model.indices, firstIndex, where, failure);
            model.generatedTangentVertices += model.vertices.size() - first;
        } else if (tangents.empty()) {
            for (std::size_t v = first; v < model.vertices.size(); ++v) { // any frame around the normal: no map reads it
                MeshVertex& vertex = model.vertices[v];
                const glm::dvec3 n(vertex.normal[0], vertex.normal[1], vertex.normal[2]);
                const glm::dvec3 helper = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
                const glm::dvec3 t = glm::normalize(helper - n * glm::dot(n, helper));
                for (int c = 0; c < 3; ++c) vertex.tangent[c] = float(t[c]);
                vertex.tangent[3] = 1.0F;
            }
        }
    }

    void visit(int index, const glm::dmat4& parent, std::vector<int>& path)
    {
        if (index < 0 || std::size_t(index) >= gltf.nodes.size()) failure.fail("node " + std::to_string(index) + " does not exist");
        if (std::find(path.begin(), path.end(), index) != path.end())
            failure.fail("node " + std::to_string(index) + " is its own ancestor (recursive nodes)");
        if (path.size() >= kMaxModelNodeDepth) failure.fail("nodes nested deeper than " + std::to_string(kMaxModelNodeDepth));
        const tinygltf::Node& node = gltf.nodes[std::size_t(index)];
        const glm::dmat4 world = parent * localTransform(node, failure, index);
        if (node.skin >= 0) note("skins ignored: skinned meshes are drawn in their bind pose");
        if (node.camera >= 0 && !model.camera && std::size_t(node.camera) < gltf.cameras.size()) {
            const tinygltf::Camera& camera = gltf.cameras[std::size_t(node.camera)];
            if (camera.type == "perspective" && camera.perspective.yfov > 0 && camera.perspective.yfov < 3.1) {
                ModelCamera c;
                const glm::dvec3 position(world * glm::dvec4(0, 0, 0, 1)), forward(world * glm::dvec4(0, 0, -1, 0)),
                    up(world * glm::dvec4(0, 1, 0, 0));
                c.position = {position.x, position.y, position.z};
                c.target = {position.x + forward.x, position.y + forward.y, position.z + forward.z};
                c.up = {up.x, up.y, up.z};
                c.fovYDegrees = camera.perspective.yfov * 180.0 / 3.14159265358979323846;
                model.camera = c;
            } else {
                note("camera " + std::to_string(node.camera) + " is not a perspective camera: ignored");
            }
        }
        if (node.mesh >= 0) {
            if (std::size_t(node.mesh) >= gltf.meshes.size())
                failure.fail("node " + std::to_string(index) + ": mesh " + std::to_string(node.mesh) + " does not exist");
            for (std::size_t p = 0; p < gltf.meshes[std::size_t(node.mesh)].primitives.size(); ++p) addPrimitive(world, node.mesh, int(p));
        }
        path.push_back(index);
        for (int child : node.children) visit(child, world, path);
        path.pop_back();
    }
};

} // namespace

Model loadModel(const std::filesystem::path& file)
{
    const Failure failure(file);
    const tinygltf::Model gltf = readAsset(file, failure);
    Model model;
    model.file = file;
    model.name = file.stem().string();
    for (const std::string& extension : gltf.extensionsRequired) {
        if (!kReadExtensions.count(extension))
            failure.fail("it requires extension " + quoteBounded(extension, 48) + ", which the study does not read");
    }
    for (const std::string& extension : gltf.extensionsUsed) {
        if (!kReadExtensions.count(extension)) model.notes.push_back("extension " + quoteBounded(extension, 48) + " ignored");
    }
    if (gltf.scenes.empty()) failure.fail("no scene (its scenes array is empty or absent: nothing to draw)");
    if (gltf.materials.size() + 1 > kMaxModelMaterials)
        failure.fail(std::to_string(gltf.materials.size()) + " materials (the study reads up to " + std::to_string(kMaxModelMaterials - 1) + ")");
    std::set<std::string> names;
    for (std::size_t i = 0; i < gltf.materials.size(); ++i) model.materials.push_back(readMaterial(gltf, int(i), names, model.notes, failure));
    ModelMaterial fallback; // glTF's default material: metallic 1, roughness 1, white
    fallback.name = names.count("default material") ? "default material (glTF)" : "default material";
    fallback.f0 = 1.0;
    fallback.diffuse = 0.0;
    model.materials.push_back(fallback);

    Builder builder{gltf, failure, model, {}, {}, 0};
    for (const ModelMaterial& m : model.materials)
        builder.materialNeedsTangents.push_back(m.normalTexture.has_value() || m.roughnessTexture.has_value());
    const int sceneIndex = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
    if (std::size_t(sceneIndex) >= gltf.scenes.size()) failure.fail("scene " + std::to_string(sceneIndex) + " does not exist");
    std::vector<int> path;
    for (int root : gltf.scenes[std::size_t(sceneIndex)].nodes) builder.visit(root, glm::dmat4(1.0), path);
    if (model.indices.empty()) failure.fail("no triangles in scene " + std::to_string(sceneIndex) + " (nothing to draw)");

    // Only materials that some triangle uses are kept, renumbered in glTF order.
    std::vector<int> used(model.materials.size(), 0);
    for (const MeshVertex& v : model.vertices) used[v.material] = 1;
    std::vector<std::uint32_t> renumber(model.materials.size(), 0);
    std::vector<ModelMaterial> kept;
    for (std::size_t m = 0; m < model.materials.size(); ++m) {
        if (!used[m]) continue;
        renumber[m] = std::uint32_t(kept.size());
        kept.push_back(std::move(model.materials[m]));
    }
    model.materials = std::move(kept);
    for (MeshVertex& v : model.vertices) v.material = renumber[v.material];
    MapCache cache;
    for (ModelMaterial& m : model.materials) {
        decodeMaps(gltf, m, cache, failure);
        if (m.coat) {
            ModelMaterial coat = *m.coat;
            decodeMaps(gltf, coat, cache, failure);
            m.coat = std::make_shared<const ModelMaterial>(std::move(coat));
        }
    }

    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const MeshVertex& v : model.vertices) {
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(v.position[c])) failure.fail("a transformed position is not finite");
            lo[c] = std::min(lo[c], double(v.position[c]));
            hi[c] = std::max(hi[c], double(v.position[c]));
        }
    }
    model.boundsMin = {lo.x, lo.y, lo.z};
    model.boundsMax = {hi.x, hi.y, hi.z};
    if (!(glm::length(hi - lo) > 0)) failure.fail("its triangles have no extent");
    if (model.generatedTangentVertices > 0) {
        model.notes.push_back(
            std::to_string(model.generatedTangentVertices) +
            " vertices without TANGENT got per-vertex tangents from their UVs (docs/trade.md says how they differ from MikkTSpace)");
    }
    return model;
}

ModelCamera framingCamera(const Model& model)
{
    const glm::dvec3 lo(model.boundsMin[0], model.boundsMin[1], model.boundsMin[2]), hi(model.boundsMax[0], model.boundsMax[1], model.boundsMax[2]);
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = 0.5 * glm::length(hi - lo);
    ModelCamera camera;
    camera.fovYDegrees = 40;
    // Far enough that the bounding sphere fits the vertical field of view, from +z and a little above (+y, glTF's up).
    const double distance = radius / std::sin(0.5 * camera.fovYDegrees * 3.14159265358979323846 / 180.0) * 1.05;
    const glm::dvec3 direction = glm::normalize(glm::dvec3(0.35, 0.45, 1.0));
    const glm::dvec3 position = centre + distance * direction;
    camera.position = {position.x, position.y, position.z};
    camera.target = {centre.x, centre.y, centre.z};
    camera.up = {0, 1, 0};
    return camera;
}

namespace {

// Comma-separated finite numbers, exactly `count` of them, each within 1e6.
std::vector<double> parseNumbers(const std::string& option, const std::string& text, std::size_t count, const char* form)
{
    const Error bad(option + ": expected " + form + " (" + std::to_string(count) + " finite numbers, each within 1e6)");
    if (text.size() > 256) throw bad;
    std::vector<double> values;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v) || std::fabs(v) > 1e6) throw bad;
        values.push_back(v);
    }
    if (values.size() != count || (!text.empty() && text.back() == ',')) throw bad;
    return values;
}

} // namespace

Scene sceneFromModel(const std::shared_ptr<const Model>& model, const ModelView& view)
{
    Scene scene;
    scene.name = model->name;
    scene.about = "glTF asset " + shown(model->file);
    if (view.roughness > 0) scene.about += ", every roughness factor set to " + std::to_string(view.roughness).substr(0, 6) + " (--model-roughness)";
    scene.shape = Shape::Model;
    scene.model = model;
    ModelCamera camera = model->camera ? *model->camera : framingCamera(*model);
    if (!view.camera.empty()) {
        const std::vector<double> v = parseNumbers("--camera", view.camera, 7, "PX,PY,PZ,TX,TY,TZ,FOV");
        camera.position = {v[0], v[1], v[2]};
        camera.target = {v[3], v[4], v[5]};
        camera.fovYDegrees = v[6];
        camera.up = {0, 1, 0};
        if (!(v[6] >= 1 && v[6] <= 150)) throw Error("--camera: the field of view must be in [1, 150] degrees");
    }
    const glm::dvec3 position(camera.position[0], camera.position[1], camera.position[2]),
        target(camera.target[0], camera.target[1], camera.target[2]);
    glm::dvec3 forward = target - position;
    if (!(glm::length(forward) > 0)) throw Error("--camera: the position and the target are the same point");
    forward = glm::normalize(forward);
    glm::dvec3 up(camera.up[0], camera.up[1], camera.up[2]);
    if (!(glm::length(glm::cross(forward, up)) > 1e-6)) up = std::fabs(forward.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    scene.cameraPosition = camera.position;
    scene.cameraTarget = camera.target;
    scene.cameraUp = {up.x, up.y, up.z};
    scene.fovYDegrees = camera.fovYDegrees;
    // The depth range: the bounding sphere along the view axis, the near plane no closer than
    // 1/10000 of the far one (24 bits of depth stay meaningful).
    const glm::dvec3 lo(model->boundsMin[0], model->boundsMin[1], model->boundsMin[2]),
        hi(model->boundsMax[0], model->boundsMax[1], model->boundsMax[2]);
    const double radius = 0.5 * glm::length(hi - lo), along = glm::dot(0.5 * (lo + hi) - position, forward);
    scene.farDistance = along + 1.01 * radius;
    if (!(scene.farDistance > 0)) throw Error("--camera: the asset is behind the camera");
    scene.nearDistance = std::max(scene.farDistance * 1e-4, along - 1.01 * radius);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, up)), cameraUp = glm::cross(right, forward);
    glm::dvec3 light = glm::normalize(-forward + 1.2 * cameraUp + 0.6 * right);
    if (!view.light.empty()) {
        const std::vector<double> v = parseNumbers("--light", view.light, 3, "X,Y,Z");
        light = glm::dvec3(v[0], v[1], v[2]);
        if (!(glm::length(light) > 0)) throw Error("--light: the direction has length 0");
        light = glm::normalize(light);
    }
    scene.lightDirection = {light.x, light.y, light.z};
    scene.lightIrradiance = {3, 3, 3};
    scene.materials.clear();
    auto sceneMaterial = [&](const ModelMaterial& m, double roughness) {
        Material material;
        material.name = m.name;
        material.alphaX = material.alphaY = roughness * roughness;
        material.f0 = m.f0;
        material.diffuse = m.diffuse;
        material.mapTexels = m.normalTexels;
        material.mapTexelsAreNormals = m.normalTexture.has_value();
        material.roughnessTexels = m.roughnessTexels;
        if (m.normalTexture)
            material.uvTransform = m.normalTexture->uvTransform;
        else if (m.roughnessTexture)
            material.uvTransform = m.roughnessTexture->uvTransform;
        return material;
    };
    for (const ModelMaterial& m : model->materials)
        scene.materials.push_back(sceneMaterial(m, view.roughness > 0 ? view.roughness : m.perceptualRoughness));
    // Coat lobes after every base material, so that a pixel's material index is its glTF one's; the
    // what-if roughness is the base's, a coat keeps its own.
    for (std::size_t i = 0; i < model->materials.size(); ++i) {
        const ModelMaterial& m = model->materials[i];
        if (!m.coat) continue;
        scene.materials[i].coatLayer = int(scene.materials.size());
        scene.materials[i].coatFactor = m.clearcoat;
        Material coat = sceneMaterial(*m.coat, m.coat->perceptualRoughness);
        coat.coatOf = int(i);
        scene.materials.push_back(std::move(coat));
    }
    const std::vector<int> slots = materialMapSlots(scene);
    const int used = 1 + *std::max_element(slots.begin(), slots.end());
    if (std::uint32_t(used) * 3 > kMaxTextures) {
        throw Error("model " + shown(model->file) + ": " + std::to_string(used) +
                    " distinct normal or roughness maps (the study has texture slots for " + std::to_string(kMaxTextures / 3) + ")");
    }
    return scene;
}

} // namespace specaa::trade
