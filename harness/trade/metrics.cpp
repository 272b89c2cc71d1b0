#include "trade/metrics.hpp"

#include "common/command.hpp"
#include "common/error.hpp"
#include "common/files.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#if SPECAA_TRADE_OPENIMAGEIO
#include "common/module.hpp"
#include "trade/metrics_images.hpp"
#endif

namespace specaa::trade {

namespace {

void requireSameSize(const Image& a, const Image& b)
{
    if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) throw Error("internal: images of different sizes");
}

// Pixels in the mask, and the factor that turns a mean over every pixel of a masked image into
// the mean over the mask's pixels.
std::size_t maskedCount(const PixelMask& mask, const Image& image)
{
    if (mask.empty()) return std::size_t(image.width) * image.height;
    if (mask.size() != std::size_t(image.width) * image.height) throw Error("internal: mask of another size");
    return std::size_t(std::count_if(mask.begin(), mask.end(), [](unsigned char m) { return m != 0; }));
}

} // namespace

Image linearImage(const std::vector<float>& rgba, int width, int height)
{
    Image image{width, height, std::vector<float>(std::size_t(width) * height * 3)};
    for (std::size_t i = 0; i < std::size_t(width) * height; ++i) {
        for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = rgba[4 * i + c];
    }
    return image;
}

Image toneMapped(const Image& linear, double exposure)
{
    Image result = linear;
    const auto e = static_cast<float>(exposure);
    for (float& value : result.rgb) value = value * e / (1.0F + value * e);
    return result;
}

#if SPECAA_TRADE_OPENIMAGEIO

const MetricsImages& metricsImages()
{
    static const MetricsImages* table =
        static_cast<const MetricsImages*>(loadModuleTable("libspecaa_trade_images.so", SPECAA_TRADE_IMAGES_MODULE, "specaaTradeMetricsImages"));
    return *table;
}

bool imagesSupported() { return true; }
const char* metricsBackend() { return metricsImages().backend; }

int blackenNonFinite(Image& image) { return metricsImages().blackenNonFinite(image); }

double rmse(const Image& a, const Image& b, const PixelMask& mask)
{
    requireSameSize(a, b);
    const std::size_t count = maskedCount(mask, a);
    return count == 0 ? 0.0 : metricsImages().rmse(a, b, mask, count);
}

double meanValue(const Image& image, const PixelMask& mask)
{
    const std::size_t count = maskedCount(mask, image);
    return count == 0 ? 0.0 : metricsImages().meanValue(image, mask, count);
}

void writeImages(const std::filesystem::path& stem, const Image& linear, const Image& toneMappedImage)
{
    metricsImages().writeImages(stem, linear, toneMappedImage);
}

Image displayEncoded(const Image& toneMappedImage) { return metricsImages().displayEncoded(toneMappedImage); }

Image errorHeatMap(const Image& a, const Image& b, double fullScale)
{
    requireSameSize(a, b);
    return metricsImages().errorHeatMap(a, b, fullScale);
}

std::vector<unsigned char> displayBytes(const Image& display) { return metricsImages().displayBytes(display); }

void writeDisplayImage(const std::filesystem::path& path, const Image& display) { metricsImages().writeDisplayImage(path, display); }

void writeLinearExr(const std::filesystem::path& path, const Image& linear) { metricsImages().writeLinearExr(path, linear); }

void checkImageOutputPath(const std::string& option, const std::filesystem::path& path)
{
    checkReportPath(option, path.string());
    if (!metricsImages().hasImageFormat(path)) {
        throw Error(option + " " + quoteBounded(path.string(), 120) + ": no image format for its extension (.png, .exr, .tif, ...)");
    }
}

void writeErrorMap(const std::filesystem::path& path, const Image& a, const Image& b, double fullScale)
{
    writeDisplayImage(path, errorHeatMap(a, b, fullScale));
}

#else // own loops, the same definitions

bool imagesSupported() { return false; }
const char* metricsBackend() { return "own loops (built without OpenImageIO)"; }

int blackenNonFinite(Image& image)
{
    int fixed = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        if (!std::isfinite(image.rgb[i]) || !std::isfinite(image.rgb[i + 1]) || !std::isfinite(image.rgb[i + 2])) {
            image.rgb[i] = image.rgb[i + 1] = image.rgb[i + 2] = 0.0F;
            ++fixed;
        }
    }
    return fixed;
}

double rmse(const Image& a, const Image& b, const PixelMask& mask)
{
    requireSameSize(a, b);
    const std::size_t count = maskedCount(mask, a);
    double sum = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        if (!mask.empty() && !mask[i / 3]) continue;
        const double d = double(a.rgb[i]) - double(b.rgb[i]);
        sum += d * d;
    }
    return count == 0 ? 0.0 : std::sqrt(sum / double(3 * count));
}

double meanValue(const Image& image, const PixelMask& mask)
{
    const std::size_t count = maskedCount(mask, image);
    double sum = 0;
    for (std::size_t i = 0; i < image.rgb.size(); ++i) {
        if (mask.empty() || mask[i / 3]) sum += image.rgb[i];
    }
    return count == 0 ? 0.0 : sum / double(3 * count);
}

void writeImages(const std::filesystem::path&, const Image&, const Image&)
{
    throw Error("this specaa was built without OpenImageIO (SPECAA_TRADE_OPENIMAGEIO=OFF): pass --no-images");
}

void writeErrorMap(const std::filesystem::path&, const Image&, const Image&, double)
{
    throw Error("this specaa was built without OpenImageIO (SPECAA_TRADE_OPENIMAGEIO=OFF): pass --no-images");
}
Image displayEncoded(const Image&) { throw Error("this specaa was built without OpenImageIO"); }
Image errorHeatMap(const Image&, const Image&, double) { throw Error("this specaa was built without OpenImageIO"); }
std::vector<unsigned char> displayBytes(const Image&) { throw Error("this specaa was built without OpenImageIO"); }
void writeDisplayImage(const std::filesystem::path&, const Image&) { throw Error("this specaa was built without OpenImageIO"); }
void checkImageOutputPath(const std::string& option, const std::filesystem::path&)
{
    throw Error(option + ": this specaa was built without OpenImageIO");
}
void writeLinearExr(const std::filesystem::path&, const Image&) { throw Error("this specaa was built without OpenImageIO"); }

#endif

void TemporalStatistics::add(const Image& frame)
{
    const std::size_t pixels = std::size_t(frame.width) * frame.height;
    if (sum_.empty()) {
        sum_.assign(pixels, 0.0);
        sumOfSquares_.assign(pixels, 0.0);
    }
    if (sum_.size() != pixels) throw Error("internal: frames of different sizes");
    for (std::size_t i = 0; i < pixels; ++i) {
        const double value = (double(frame.rgb[3 * i]) + frame.rgb[3 * i + 1] + frame.rgb[3 * i + 2]) / 3.0;
        sum_[i] += value;
        sumOfSquares_[i] += value * value;
    }
    ++frames_;
}

void TemporalStatistics::addNoise(const Image& halfA, const Image& halfB)
{
    requireSameSize(halfA, halfB);
    const std::size_t pixels = std::size_t(halfA.width) * halfA.height;
    if (noiseVarianceSum_.empty()) noiseVarianceSum_.assign(pixels, 0.0);
    if (noiseVarianceSum_.size() != pixels) throw Error("internal: frames of different sizes");
    for (std::size_t i = 0; i < pixels; ++i) {
        const double a = (double(halfA.rgb[3 * i]) + halfA.rgb[3 * i + 1] + halfA.rgb[3 * i + 2]) / 3.0;
        const double b = (double(halfB.rgb[3 * i]) + halfB.rgb[3 * i + 1] + halfB.rgb[3 * i + 2]) / 3.0;
        noiseVarianceSum_[i] += 0.25 * (a - b) * (a - b);
    }
    ++noiseFrames_;
}

double TemporalStatistics::meanStandardDeviation(const PixelMask& mask, bool removeNoise) const
{
    if (frames_ < 2) return 0;
    if (!mask.empty() && mask.size() != sum_.size()) throw Error("internal: mask of another size");
    double total = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < sum_.size(); ++i) {
        if (!mask.empty() && !mask[i]) continue;
        const double mean = sum_[i] / frames_;
        const double noise = removeNoise && noiseFrames_ > 0 ? noiseVarianceSum_[i] / noiseFrames_ : 0.0;
        const double variance = std::max(0.0, (sumOfSquares_[i] - frames_ * mean * mean) / (frames_ - 1) - noise);
        total += std::sqrt(variance);
        ++count;
    }
    return count == 0 ? 0.0 : total / static_cast<double>(count);
}

} // namespace specaa::trade
