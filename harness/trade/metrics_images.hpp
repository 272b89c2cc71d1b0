// specaa trade: the metrics and image files of metrics.hpp that go through OpenImageIO, in a module
// of their own (libspecaa_trade_images.so, common/module.hpp) loaded on first use, so that runs that
// compare and write no image do not load OpenImageIO's ~260 libraries. metrics.cpp calls them after
// its own checks (equal sizes, the mask's size and pixel count).
#pragma once

#include "trade/metrics.hpp"

#include <cstddef>
#include <filesystem>
#include <vector>

namespace specaa::trade {

struct MetricsImages {
    int (*blackenNonFinite)(Image& image);
    // maskedPixels > 0: the pixels the mask keeps (every pixel for an empty mask).
    double (*rmse)(const Image& a, const Image& b, const PixelMask& mask, std::size_t maskedPixels);
    double (*meanValue)(const Image& image, const PixelMask& mask, std::size_t maskedPixels);
    void (*writeImages)(const std::filesystem::path& stem, const Image& linear, const Image& toneMapped);
    Image (*displayEncoded)(const Image& toneMapped);
    Image (*errorHeatMap)(const Image& toneMappedA, const Image& toneMappedB, double fullScale);
    std::vector<unsigned char> (*displayBytes)(const Image& display);
    void (*writeDisplayImage)(const std::filesystem::path& path, const Image& display);
    void (*writeLinearExr)(const std::filesystem::path& path, const Image& linear);
    bool (*hasImageFormat)(const std::filesystem::path& path); // a writer for the path's extension
    const char* backend;                                       // what metricsBackend() says
};

// The module's table, loaded on first call. Throws specaa::Error if the module cannot be loaded.
[[nodiscard]] const MetricsImages& metricsImages();

} // namespace specaa::trade
