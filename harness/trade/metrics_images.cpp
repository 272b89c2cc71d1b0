// The module libspecaa_trade_images.so: trade's metrics and image files through OpenImageIO
// (ImageBufAlgo's compare, pixel statistics, colour map; EXR and PNG writes). Built with hidden
// symbols; its one entry is specaaTradeMetricsImages. The callers in metrics.cpp check sizes and
// masks first.
#include "trade/metrics_images.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>

#include <cmath>
#include <string>

namespace specaa::trade {

// A namespace of its own: metrics.hpp declares the same names for the host's forwarding functions.
namespace openimageio {

// A read-only view of an Image as an ImageBuf (no copy).
OIIO::ImageBuf view(const Image& image)
{
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
    return OIIO::ImageBuf(spec, const_cast<float*>(image.rgb.data()));
}

void check(bool ok, const OIIO::ImageBuf& image, const char* what)
{
    if (!ok || image.has_error()) throw Error(std::string("OpenImageIO: ") + what + ": " + image.geterror());
}

// The mask as a 3-channel 0/1 image, to multiply an Image by.
OIIO::ImageBuf maskImage(const PixelMask& mask, int width, int height)
{
    OIIO::ImageBuf buf(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    std::vector<float> values(mask.size() * 3);
    for (std::size_t i = 0; i < mask.size(); ++i) values[3 * i] = values[3 * i + 1] = values[3 * i + 2] = mask[i] ? 1.0F : 0.0F;
    check(buf.set_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, values.data()), buf, "set_pixels");
    return buf;
}

int blackenNonFinite(Image& image)
{
    OIIO::ImageBuf buf = view(image);
    int fixed = 0;
    check(OIIO::ImageBufAlgo::fixNonFinite(buf, buf, OIIO::ImageBufAlgo::NONFINITE_BLACK, &fixed), buf, "fixNonFinite");
    return fixed; // in place: buf wraps image.rgb
}

double rmse(const Image& a, const Image& b, const PixelMask& mask, std::size_t count)
{
    // Thresholds only count warnings and failures, which are not used here.
    constexpr float kNoThreshold = 1e30F;
    OIIO::ImageBufAlgo::CompareResults result{};
    if (mask.empty()) {
        result = OIIO::ImageBufAlgo::compare(view(a), view(b), kNoThreshold, kNoThreshold);
    } else {
        const OIIO::ImageBuf m = maskImage(mask, a.width, a.height);
        result = OIIO::ImageBufAlgo::compare(OIIO::ImageBufAlgo::mul(view(a), m), OIIO::ImageBufAlgo::mul(view(b), m), kNoThreshold, kNoThreshold);
    }
    if (result.error) throw Error("OpenImageIO: compare failed: " + OIIO::geterror());
    // Outside the mask both products are 0: the mean square over every pixel is the masked one
    // times count / pixels.
    return result.rms_error * std::sqrt(double(a.width) * a.height / double(count));
}

double meanValue(const Image& image, const PixelMask& mask, std::size_t count)
{
    OIIO::ImageBufAlgo::PixelStats stats =
        mask.empty() ? OIIO::ImageBufAlgo::computePixelStats(view(image))
                     : OIIO::ImageBufAlgo::computePixelStats(OIIO::ImageBufAlgo::mul(view(image), maskImage(mask, image.width, image.height)));
    double sum = 0;
    for (float average : stats.avg) sum += average;
    const double scale = double(image.width) * image.height / double(count);
    return stats.avg.empty() ? 0.0 : scale * sum / static_cast<double>(stats.avg.size());
}

void writeImages(const std::filesystem::path& stem, const Image& linear, const Image& toneMappedImage)
{
    const std::string exr = stem.string() + ".exr", png = stem.string() + ".png";
    OIIO::ImageBuf linearBuf = view(linear);
    writeFileAtomically("cannot write", exr, [&](const std::filesystem::path& temporary) {
        if (!linearBuf.write(temporary.string(), OIIO::TypeDesc::FLOAT)) throw Error(boundedLine(linearBuf.geterror(), 200));
    });
    OIIO::ImageBuf display = OIIO::ImageBufAlgo::pow(view(toneMappedImage), 1.0F / 2.2F);
    writeFileAtomically("cannot write", png, [&](const std::filesystem::path& temporary) {
        if (!display.write(temporary.string(), OIIO::TypeDesc::UINT8)) throw Error(boundedLine(display.geterror(), 200));
    });
}

Image fromBuf(const OIIO::ImageBuf& buf, const char* what)
{
    check(!buf.has_error(), buf, what);
    const OIIO::ImageSpec& spec = buf.spec();
    Image image{spec.width, spec.height, std::vector<float>(std::size_t(spec.width) * spec.height * 3)};
    check(buf.get_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, image.rgb.data()), buf, what);
    return image;
}

Image displayEncoded(const Image& toneMappedImage) { return fromBuf(OIIO::ImageBufAlgo::pow(view(toneMappedImage), 1.0F / 2.2F), "pow"); }

Image errorHeatMap(const Image& a, const Image& b, double fullScale)
{
    OIIO::ImageBuf difference = OIIO::ImageBufAlgo::absdiff(view(a), view(b));
    const int channels = difference.nchannels();
    std::vector<float> weights(channels, static_cast<float>(1.0 / (channels * fullScale)));
    OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::channel_sum(difference, weights);
    OIIO::ImageBuf clamped = OIIO::ImageBufAlgo::clamp(scaled, 0.0F, 1.0F);
    return fromBuf(OIIO::ImageBufAlgo::color_map(clamped, 0, "inferno"), "color_map");
}

std::vector<unsigned char> displayBytes(const Image& display)
{
    std::vector<unsigned char> bytes(display.rgb.size());
    OIIO::ImageBuf buf = view(display);
    check(buf.get_pixels(OIIO::ROI(0, display.width, 0, display.height, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, bytes.data()), buf, "get_pixels");
    return bytes;
}

void writeDisplayImage(const std::filesystem::path& path, const Image& display)
{
    OIIO::ImageBuf buf = view(display);
    writeFileAtomically("cannot write", path, [&](const std::filesystem::path& temporary) {
        if (!buf.write(temporary.string(), OIIO::TypeDesc::UINT8)) throw Error(boundedLine(buf.geterror(), 200));
    });
}

void writeLinearExr(const std::filesystem::path& path, const Image& linear)
{
    OIIO::ImageBuf buf = view(linear);
    writeFileAtomically("cannot write", path, [&](const std::filesystem::path& temporary) {
        if (!buf.write(temporary.string(), OIIO::TypeDesc::FLOAT)) throw Error(boundedLine(buf.geterror(), 200));
    });
}

bool hasImageFormat(const std::filesystem::path& path)
{
    const auto output = OIIO::ImageOutput::create(path.string());
    if (!output) (void)OIIO::geterror(); // "no writer for this extension", said by the caller
    return output != nullptr;
}

} // namespace openimageio

} // namespace specaa::trade

extern "C" __attribute__((visibility("default"))) const specaa::trade::MetricsImages* specaaTradeMetricsImages()
{
    using namespace specaa::trade::openimageio;
    static const specaa::trade::MetricsImages table{&blackenNonFinite,
                                                    &rmse,
                                                    &meanValue,
                                                    &writeImages,
                                                    &displayEncoded,
                                                    &errorHeatMap,
                                                    &displayBytes,
                                                    &writeDisplayImage,
                                                    &writeLinearExr,
                                                    &hasImageFormat,
                                                    "OpenImageIO " OIIO_VERSION_STRING " (ImageBufAlgo::compare)"};
    return &table;
}
