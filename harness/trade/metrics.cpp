#include "trade/metrics.hpp"

#include "error.hpp"

#include <OpenImageIO/imagebufalgo.h>

#include <cmath>

namespace specaa::trade {

namespace {

void check(bool ok, const OIIO::ImageBuf& image, const char* what)
{
    if (!ok || image.has_error()) throw Error(std::string("OpenImageIO: ") + what + ": " + image.geterror());
}

} // namespace

OIIO::ImageBuf linearImage(const std::vector<float>& rgba, int width, int height)
{
    OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    std::vector<float> rgb(std::size_t(width) * height * 3);
    for (std::size_t i = 0; i < std::size_t(width) * height; ++i) {
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = rgba[4 * i + c];
    }
    check(image.set_pixels(image.roi(), OIIO::TypeDesc::FLOAT, rgb.data()), image, "set_pixels");
    return image;
}

int blackenNonFinite(OIIO::ImageBuf& image)
{
    int fixed = 0;
    check(OIIO::ImageBufAlgo::fixNonFinite(image, image, OIIO::ImageBufAlgo::NONFINITE_BLACK, &fixed), image, "fixNonFinite");
    return fixed;
}

OIIO::ImageBuf toneMapped(const OIIO::ImageBuf& linear, double exposure)
{
    OIIO::ImageBuf exposed = OIIO::ImageBufAlgo::mul(linear, static_cast<float>(exposure));
    OIIO::ImageBuf denominator = OIIO::ImageBufAlgo::add(exposed, 1.0F);
    OIIO::ImageBuf result = OIIO::ImageBufAlgo::div(exposed, denominator);
    check(true, result, "tone map");
    return result;
}

double rmse(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b)
{
    // Thresholds only count warnings and failures, which are not used here.
    constexpr float kNoThreshold = 1e30F;
    OIIO::ImageBufAlgo::CompareResults result = OIIO::ImageBufAlgo::compare(a, b, kNoThreshold, kNoThreshold);
    if (result.error) throw Error("OpenImageIO: compare failed: " + OIIO::geterror());
    return result.rms_error;
}

double meanValue(const OIIO::ImageBuf& image)
{
    OIIO::ImageBufAlgo::PixelStats stats = OIIO::ImageBufAlgo::computePixelStats(image);
    double sum = 0;
    for (float average : stats.avg) sum += average;
    return stats.avg.empty() ? 0.0 : sum / static_cast<double>(stats.avg.size());
}

void TemporalStatistics::add(const OIIO::ImageBuf& frame)
{
    const OIIO::ImageSpec& spec = frame.spec();
    const std::size_t pixels = std::size_t(spec.width) * spec.height;
    std::vector<float> rgb(pixels * spec.nchannels);
    frame.get_pixels(frame.roi(), OIIO::TypeDesc::FLOAT, rgb.data());
    if (sum_.empty()) {
        sum_.assign(pixels, 0.0);
        sumOfSquares_.assign(pixels, 0.0);
    }
    if (sum_.size() != pixels) throw Error("internal: frames of different sizes");
    for (std::size_t i = 0; i < pixels; ++i) {
        double value = 0;
        for (int c = 0; c < spec.nchannels; ++c) value += rgb[i * spec.nchannels + c];
        value /= spec.nchannels;
        sum_[i] += value;
        sumOfSquares_[i] += value * value;
    }
    ++frames_;
}

double TemporalStatistics::meanStandardDeviation() const
{
    if (frames_ < 2) return 0;
    double total = 0;
    for (std::size_t i = 0; i < sum_.size(); ++i) {
        const double mean = sum_[i] / frames_;
        const double variance = std::max(0.0, (sumOfSquares_[i] - frames_ * mean * mean) / (frames_ - 1));
        total += std::sqrt(variance);
    }
    return total / static_cast<double>(sum_.size());
}

void writeImages(const std::filesystem::path& stem, const OIIO::ImageBuf& linear, const OIIO::ImageBuf& toneMappedImage)
{
    const std::string exr = stem.string() + ".exr", png = stem.string() + ".png";
    if (!linear.write(exr, OIIO::TypeDesc::FLOAT)) throw Error("cannot write " + exr + ": " + linear.geterror());
    OIIO::ImageBuf display = OIIO::ImageBufAlgo::pow(toneMappedImage, 1.0F / 2.2F);
    if (!display.write(png, OIIO::TypeDesc::UINT8)) throw Error("cannot write " + png + ": " + display.geterror());
}

void writeErrorMap(const std::filesystem::path& path, const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, double fullScale)
{
    OIIO::ImageBuf difference = OIIO::ImageBufAlgo::absdiff(a, b);
    const int channels = difference.nchannels();
    std::vector<float> weights(channels, static_cast<float>(1.0 / (channels * fullScale)));
    OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::channel_sum(difference, weights);
    OIIO::ImageBuf clamped = OIIO::ImageBufAlgo::clamp(scaled, 0.0F, 1.0F);
    OIIO::ImageBuf heat = OIIO::ImageBufAlgo::color_map(clamped, 0, "inferno");
    check(true, heat, "color_map");
    if (!heat.write(path.string(), OIIO::TypeDesc::UINT8)) throw Error("cannot write " + path.string() + ": " + heat.geterror());
}

} // namespace specaa::trade
