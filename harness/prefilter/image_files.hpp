// specaa prefilter's image files, through OpenImageIO in a module of their own
// (libspecaa_prefilter_images.so, common/module.hpp), loaded when a run first reads or writes one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa::prefilter {

// A file's pixels, every channel: unorm codes (8- or 16-bit) or floats, each kept at its own width.
struct RawImage {
    int width = 0;
    int height = 0;
    int channels = 0;
    double maxCode = 0.0;               // 255 or 65535 for unorm channels, 0 for float ones
    std::vector<std::uint8_t> codes8;   // 8-bit unorm: the stored integers
    std::vector<std::uint16_t> codes16; // 16-bit unorm
    std::vector<float> values;          // float: the stored values (half and float exactly)
};

struct ImageFiles {
    // Reads `what` (e.g. "normal map") from `path`: a regular file of at most 3 GiB, subimage 0 and
    // mip level 0, a 2D image of minChannels to 4 channels and at most kMaxSide texels a side, in
    // 8- or 16-bit unsigned, half, float or double channels. `channelsWanted` words the refusal
    // ("2, 3 or 4"). Throws specaa::Error, one line naming the file, otherwise.
    RawImage (*read)(const std::filesystem::path& path, const std::string& what, int minChannels, const char* channelsWanted);
    // Writes a 32-bit float OpenEXR (zip, linear) with these channel names, complete or not at all.
    void (*writeExr)(const std::filesystem::path& file, int width, int height, const std::vector<std::string>& channels, const float* data);
    const char* version; // "OpenImageIO x.y.z"
};

// The module's table, loaded on first call. Throws specaa::Error if the module cannot be loaded.
[[nodiscard]] const ImageFiles& imageFiles();

} // namespace specaa::prefilter
