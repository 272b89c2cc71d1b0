#include "prefilter/prefilter.hpp"
#include "prefilter/image_files.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/module.hpp"
#include "specaa/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <regex>
#include <string>

namespace specaa::prefilter {

namespace {

std::string shown(const std::filesystem::path& path) { return quoteBounded(path.string(), 120); }

// The value of channel c of texel i: a unorm code k of n bits as k / (2^n - 1) (in double), a float as stored.
double channelValue(const RawImage& raw, std::size_t texel, int channel)
{
    const std::size_t at = texel * static_cast<std::size_t>(raw.channels) + static_cast<std::size_t>(channel);
    if (!raw.codes8.empty()) return raw.codes8[at] / raw.maxCode;
    if (!raw.codes16.empty()) return raw.codes16[at] / raw.maxCode;
    return raw.values[at];
}

} // namespace

const ImageFiles& imageFiles()
{
    static const ImageFiles* table =
        static_cast<const ImageFiles*>(loadModuleTable("libspecaa_prefilter_images.so", SPECAA_PREFILTER_IMAGES_MODULE, "specaaPrefilterImageFiles"));
    return *table;
}

NormalMap loadNormalMap(const std::filesystem::path& path, GreenConvention green)
{
    const RawImage raw = imageFiles().read(path, "normal map", 2, "2, 3 or 4: x, y[, z[, ignored]]");
    return normalMapFromValues(
        raw.width, raw.height, raw.channels, raw.maxCode > 0.0, [&](std::size_t texel, int channel) { return channelValue(raw, texel, channel); },
        green, "normal map " + shown(path));
}

RoughnessMap loadRoughnessMap(const std::filesystem::path& path, int channel)
{
    const RawImage raw = imageFiles().read(path, "roughness map", 1, "1 to 4");
    const int channels = raw.channels;
    if (channel < 0 || channel >= channels) {
        throw Error("roughness map " + shown(path) + ": channel " + std::to_string(channel) + " asked for, the file has " + std::to_string(channels));
    }
    RoughnessMap map;
    map.width = raw.width;
    map.height = raw.height;
    const std::size_t texels = static_cast<std::size_t>(raw.width) * raw.height;
    map.perceptualRoughness.resize(texels);
    for (std::size_t t = 0; t < texels; ++t) {
        const double v = channelValue(raw, t, channel);
        if (!(v >= 0.0 && v <= 1.0)) {
            throw Error("roughness map " + shown(path) + ": " + texelName(t, raw.width) + " is " + std::to_string(v) + ", outside [0, 1]");
        }
        map.perceptualRoughness[t] = static_cast<float>(v);
    }
    return map;
}

bool isOutputFileName(const std::string& name)
{
    static const std::regex pattern("(average_normal|lean_mean_slope|lean_second_moments|roughness)_mip[0-9]+\\.exr");
    return std::regex_match(name, pattern);
}

std::vector<std::filesystem::path> writeLevel(const std::filesystem::path& directory, const Outputs& outputs, std::size_t level, const MipLevel& mip,
                                              const std::vector<float>* roughness)
{
    std::vector<std::filesystem::path> written;
    const auto write = [&](const std::string& stem, const std::vector<std::string>& channels, const float* data) {
        const std::filesystem::path file = directory / (stem + "_mip" + std::to_string(level) + ".exr");
        imageFiles().writeExr(file, mip.width, mip.height, channels, data);
        written.push_back(file);
    };
    if (outputs.mips) write("average_normal", {"R", "G", "B"}, mip.averageNormal.data());
    if (outputs.lean) {
        write("lean_mean_slope", {"R", "G"}, mip.meanSlope.data());
        write("lean_second_moments", {"R", "G", "B"}, mip.secondMoments.data());
    }
    if (outputs.roughness) {
        if (roughness == nullptr || roughness->size() != static_cast<std::size_t>(mip.width) * mip.height) {
            throw Error("roughness level " + std::to_string(level) + " is missing or of the wrong size");
        }
        write("roughness", {"Y"}, roughness->data());
    }
    return written;
}

} // namespace specaa::prefilter
