#include "trade/maps.hpp"

#include "common/error.hpp"

#include "prefilter/prefilter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>

namespace specaa::trade {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kProceduralSide = 512;

// A reproducible stream of uniform numbers in [0, 1) (SplitMix64): the procedural maps must be the
// same texels on every machine, which std:: distributions do not promise.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    double next()
    {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
    double between(double lo, double hi) { return lo + (hi - lo) * next(); }

private:
    std::uint64_t state_;
};

// A tileable height field in texel units, row 0 at the top.
struct HeightField {
    int side = 0;
    std::vector<double> height;
    double& at(int x, int y) { return height[std::size_t(((y % side) + side) % side) * side + std::size_t(((x % side) + side) % side)]; }
    double at(int x, int y) const { return const_cast<HeightField*>(this)->at(x, y); }
};

// Unit normals from central differences, n = normalize(-dh/du, -dh/dv, 1), v up the image
// (OpenGL's green), the slopes scaled so that their RMS over the map is rmsSlope.
std::vector<float> normalsOf(const HeightField& field, double rmsSlope)
{
    const int n = field.side;
    std::vector<double> du(std::size_t(n) * n), dv(du.size());
    double sum2 = 0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const std::size_t i = std::size_t(y) * n + x;
            du[i] = 0.5 * (field.at(x + 1, y) - field.at(x - 1, y));
            dv[i] = -0.5 * (field.at(x, y + 1) - field.at(x, y - 1)); // rows run down, v up
            sum2 += du[i] * du[i] + dv[i] * dv[i];
        }
    }
    const double scale = sum2 > 0 ? rmsSlope / std::sqrt(sum2 / double(du.size())) : 0.0;
    std::vector<float> normals(du.size() * 3);
    for (std::size_t i = 0; i < du.size(); ++i) {
        const double x = -scale * du[i], y = -scale * dv[i], length = std::sqrt(x * x + y * y + 1.0);
        normals[3 * i] = float(x / length);
        normals[3 * i + 1] = float(y / length);
        normals[3 * i + 2] = float(1.0 / length);
    }
    return normals;
}

// Streaks along u: a profile across v (white noise smoothed over about 1.5 texels), its rows
// bent gently along u, and its depth varying slowly along each streak.
HeightField brushed(int side)
{
    Random random(0xB2C5ED);
    std::vector<double> noise(side), profile(side, 0.0);
    for (double& value : noise) value = random.between(-1, 1);
    for (int y = 0; y < side; ++y) {
        for (int k = -4; k <= 4; ++k) profile[y] += noise[std::size_t((y + k + side) % side)] * std::exp(-0.5 * k * k / 2.25);
    }
    std::vector<double> phase(side);
    for (double& value : phase) value = random.between(0, 2 * kPi);
    HeightField field{side, std::vector<double>(std::size_t(side) * side)};
    for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
            const double bend = 1.5 * std::sin(2 * kPi * 2 * x / side); // whole periods: tileable
            const double row = y + bend;
            const int row0 = int(std::floor(row));
            const double t = row - row0;
            const double h =
                (1 - t) * profile[std::size_t(((row0 % side) + side) % side)] + t * profile[std::size_t(((row0 + 1) % side + side) % side)];
            field.at(x, y) = h * (0.75 + 0.25 * std::cos(2 * kPi * x / side + phase[std::size_t(y)]));
        }
    }
    return field;
}

// Round dents of a raised-cosine profile (slope 0 at the centre and the rim, as a ball-peen
// leaves them) on a jittered 8 x 8 grid; where two overlap the deeper wins, as a later blow does.
HeightField hammered(int side)
{
    Random random(0x4A33E2);
    const int cells = 8;
    const double cell = double(side) / cells;
    struct Dent {
        double x, y, radius;
    };
    std::vector<Dent> dents;
    for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) {
            dents.push_back({(i + random.between(0.2, 0.8)) * cell, (j + random.between(0.2, 0.8)) * cell, cell * random.between(0.55, 0.8)});
        }
    }
    HeightField field{side, std::vector<double>(std::size_t(side) * side, 0.0)};
    for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
            double h = 0;
            for (const Dent& d : dents) {
                // The nearest copy of the dent on the torus.
                double dx = std::remainder(x + 0.5 - d.x, double(side)), dy = std::remainder(y + 0.5 - d.y, double(side));
                const double r2 = dx * dx + dy * dy;
                if (r2 < d.radius * d.radius) h = std::min(h, -0.5 * d.radius * (1.0 + std::cos(kPi * std::sqrt(r2) / d.radius)));
            }
            field.at(x, y) = h;
        }
    }
    return field;
}

// A flat plate with 160 straight scratches of V section, 1 to 2.5 texels wide at random angles.
HeightField scratches(int side)
{
    Random random(0x5C7A7C);
    HeightField field{side, std::vector<double>(std::size_t(side) * side, 0.0)};
    for (int s = 0; s < 160; ++s) {
        const double cx = random.between(0, side), cy = random.between(0, side), angle = random.between(0, kPi);
        const double halfLength = random.between(20, 120), halfWidth = random.between(0.5, 1.25), depth = halfWidth * random.between(0.5, 1.0);
        const double ux = std::cos(angle), uy = std::sin(angle);
        const int reach = int(std::ceil(halfLength + halfWidth)) + 1;
        for (int y = int(cy) - reach; y <= int(cy) + reach; ++y) {
            for (int x = int(cx) - reach; x <= int(cx) + reach; ++x) {
                const double px = x + 0.5 - cx, py = y + 0.5 - cy;
                const double along = px * ux + py * uy, across = std::abs(-px * uy + py * ux);
                if (std::abs(along) > halfLength || across > halfWidth) continue;
                field.at(x, y) = std::min(field.at(x, y), -depth * (1.0 - across / halfWidth));
            }
        }
    }
    return field;
}

} // namespace

std::vector<float> proceduralNormalMap(const std::string& name, int side)
{
    if (name == "brushed") return normalsOf(brushed(side), 0.2);
    if (name == "hammered") return normalsOf(hammered(side), 0.3);
    if (name == "scratches") return normalsOf(scratches(side), 0.15);
    throw Error("internal: no procedural normal map " + name);
}

namespace {

prefilter::NormalMap loadSource(const NormalMapSource& source)
{
    const std::string file = source.builtin.empty() ? std::string() : builtinMapFile(source.builtin);
    if (!source.builtin.empty() && file.empty()) {
        prefilter::NormalMap map;
        map.width = map.height = kProceduralSide;
        map.normalsTS = proceduralNormalMap(source.builtin, kProceduralSide);
        map.source = "built-in normal map " + source.builtin;
        return map;
    }
#if SPECAA_TRADE_OPENIMAGEIO
    if (source.builtin.empty()) {
        return prefilter::loadNormalMap(source.file, source.greenDown ? prefilter::GreenConvention::DirectX : prefilter::GreenConvention::OpenGL);
    }
    if (!std::filesystem::exists(file)) {
        throw Error("built-in normal map " + source.builtin +
                    " is read from Debian's assimp-testmodels (apt-get install assimp-testmodels): " + file + " is missing");
    }
    return prefilter::loadNormalMap(file, prefilter::GreenConvention::OpenGL); // glTF's convention
#else
    // readsImageFiles() refuses such scenes before any device work; this is the last guard.
    throw Error("normal map " + (file.empty() ? source.file.string() : file) +
                ": image files need OpenImageIO (this specaa was built with SPECAA_TRADE_OPENIMAGEIO=OFF)");
#endif
}

// Box-averaged levels of a one-channel map, as a GPU's generated mip chain of it would hold.
std::vector<std::vector<float>> averagedLevels(const std::vector<float>& finest, int width, int height, std::size_t levels)
{
    std::vector<std::vector<float>> result{finest};
    for (std::size_t k = 1; k < levels; ++k) {
        const std::vector<float>& above = result.back();
        const int w = std::max(1, width >> (k - 1)), h = std::max(1, height >> (k - 1));
        const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
        std::vector<float> level(std::size_t(nw) * nh);
        for (int y = 0; y < nh; ++y) {
            for (int x = 0; x < nw; ++x) {
                double sum = 0;
                int count = 0;
                for (int dy = 0; dy < (h > 1 ? 2 : 1); ++dy) {
                    for (int dx = 0; dx < (w > 1 ? 2 : 1); ++dx, ++count) sum += above[std::size_t(2 * y + dy) * w + std::size_t(2 * x + dx)];
                }
                level[std::size_t(y) * nw + x] = float(sum / count);
            }
        }
        result.push_back(std::move(level));
    }
    return result;
}

} // namespace

std::vector<TextureLevels> sceneTextures(const Scene& scene)
{
    if (!scene.normalMapped()) return {};
    std::vector<TextureLevels> textures;
    const std::vector<int> slots = materialMapSlots(scene);
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        const Material& material = scene.materials[m];
        if (slots[m] < 0 || std::size_t(slots[m]) * 3 < textures.size()) continue; // no maps, or a slot already filled
        const double engineAlpha = 0.5 * (material.alphaX + material.alphaY);
        if (!material.hasMaps()) {
            const float roughness = float(std::sqrt(engineAlpha));
            textures.push_back({1, 1, {{0.0F, 0.0F, 1.0F, 0.0F}}});
            textures.push_back({1, 1, {{0.0F, 0.0F, 0.0F, 0.0F}}});
            textures.push_back({1, 1, {{roughness, roughness, 0.0F, 0.0F}}});
            continue;
        }
        const prefilter::NormalMap map = material.mapTexels ? *material.mapTexels : loadSource(*material.normalMap);
        const std::vector<prefilter::MipLevel> mips = prefilter::buildMipChain(map);
        // base: the roughness map's own mips, read only where the material has one (shading.glsl).
        std::vector<std::vector<float>> base, baked;
        if (material.roughnessTexels) {
            baked = prefilter::bakeRoughness(mips, *material.roughnessTexels);
            base = averagedLevels(material.roughnessTexels->perceptualRoughness, material.roughnessTexels->width, material.roughnessTexels->height,
                                  mips.size());
        } else if (!material.roughnessMap.empty()) {
#if SPECAA_TRADE_OPENIMAGEIO
            if (!std::filesystem::exists(material.roughnessMap)) {
                throw Error("roughness map " + material.roughnessMap.string() +
                            " is missing (the built-in one comes with Debian's assimp-testmodels)");
            }
            const prefilter::RoughnessMap roughness = prefilter::loadRoughnessMap(material.roughnessMap, material.roughnessMapChannel);
            baked = prefilter::bakeRoughness(mips, roughness);
            base = averagedLevels(roughness.perceptualRoughness, roughness.width, roughness.height, mips.size());
#else
            throw Error("roughness map " + material.roughnessMap.string() +
                        ": image files need OpenImageIO (this specaa was built with SPECAA_TRADE_OPENIMAGEIO=OFF)");
#endif
        } else {
            baked = prefilter::bakeRoughness(mips, engineAlpha);
        }
        TextureLevels normal{std::uint32_t(map.width), std::uint32_t(map.height), {}}, slopes = normal, roughness = normal;
        for (std::size_t k = 0; k < mips.size(); ++k) {
            const prefilter::MipLevel& level = mips[k];
            const std::size_t texels = std::size_t(level.width) * level.height;
            std::vector<float> n(texels * 4), s(texels * 4), r(texels * 4, 0.0F);
            for (std::size_t i = 0; i < texels; ++i) {
                n[4 * i] = level.averageNormal[3 * i];
                n[4 * i + 1] = level.averageNormal[3 * i + 1];
                n[4 * i + 2] = level.averageNormal[3 * i + 2];
                n[4 * i + 3] = level.secondMoments[3 * i + 1];
                s[4 * i] = level.meanSlope[2 * i];
                s[4 * i + 1] = level.meanSlope[2 * i + 1];
                s[4 * i + 2] = level.secondMoments[3 * i];
                s[4 * i + 3] = level.secondMoments[3 * i + 2];
                r[4 * i] = base.empty() ? float(std::sqrt(engineAlpha)) : base[k][i];
                r[4 * i + 1] = baked[k][i];
            }
            normal.levels.push_back(std::move(n));
            slopes.levels.push_back(std::move(s));
            roughness.levels.push_back(std::move(r));
        }
        textures.push_back(std::move(normal));
        textures.push_back(std::move(slopes));
        textures.push_back(std::move(roughness));
    }
    return textures;
}

bool imageFilesSupported() { return SPECAA_TRADE_OPENIMAGEIO != 0; }

void requireImageFilesSupported(const Scene& scene)
{
    if (!imageFilesSupported() && readsImageFiles(scene)) {
        throw Error("scene " + scene.name +
                    " reads image files (its normal or roughness map): this specaa was built without OpenImageIO "
                    "(SPECAA_TRADE_OPENIMAGEIO=OFF), which runs the analytic scenes and the procedural maps only");
    }
}

bool readsImageFiles(const Scene& scene)
{
    return std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& material) {
        return !material.roughnessMap.empty() ||
               (material.normalMap && (material.normalMap->builtin.empty() || !builtinMapFile(material.normalMap->builtin).empty()));
    });
}

} // namespace specaa::trade
