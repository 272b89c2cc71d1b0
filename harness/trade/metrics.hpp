// specaa trade: image metrics and image files, through OpenImageIO.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <vector>

namespace specaa::trade {

// RGB float image from the renderer's RGBA32F pixels (alpha dropped).
[[nodiscard]] OIIO::ImageBuf linearImage(const std::vector<float>& rgba, int width, int height);

// Sets NaN and Inf pixels black (ImageBufAlgo::fixNonFinite) and returns how many there were.
int blackenNonFinite(OIIO::ImageBuf& image);

// The fixed tone map of every tone-mapped figure: y = x e / (1 + x e) per channel (Reinhard),
// in [0, 1) for x >= 0; e is the scene's exposure.
[[nodiscard]] OIIO::ImageBuf toneMapped(const OIIO::ImageBuf& linear, double exposure);

// RMSE over all pixels and channels (OpenImageIO's ImageBufAlgo::compare).
[[nodiscard]] double rmse(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b);

// Mean over pixels and channels (ImageBufAlgo::computePixelStats).
[[nodiscard]] double meanValue(const OIIO::ImageBuf& image);

// Per-pixel temporal statistics of tone-mapped frames (channel mean), for flicker.
class TemporalStatistics {
public:
    void add(const OIIO::ImageBuf& toneMappedFrame);
    // Mean over pixels of the per-pixel temporal standard deviation; 0 before two frames.
    [[nodiscard]] double meanStandardDeviation() const;

private:
    std::vector<double> sum_, sumOfSquares_;
    int frames_ = 0;
};

// Writes stem.exr (linear, float) and stem.png (tone-mapped, gamma 2.2, 8 bit). Throws
// specaa::Error naming the file on failure.
void writeImages(const std::filesystem::path& stem, const OIIO::ImageBuf& linear, const OIIO::ImageBuf& toneMapped);

// Writes a PNG heat map of |a - b| (tone-mapped, channel mean), `fullScale` mapped to the top of
// the "inferno" colour map.
void writeErrorMap(const std::filesystem::path& path, const OIIO::ImageBuf& toneMappedA, const OIIO::ImageBuf& toneMappedB,
                   double fullScale);

} // namespace specaa::trade
