#include "prefilter/prefilter.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "specaa/model.hpp"

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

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

// A file's pixels, every channel: unorm codes (8- or 16-bit) or floats, each kept at its own width.
struct RawImage {
    int width = 0;
    int height = 0;
    int channels = 0;
    double maxCode = 0.0;                 // 255 or 65535 for unorm channels, 0 for float ones
    std::vector<std::uint8_t> codes8;     // 8-bit unorm: the stored integers
    std::vector<std::uint16_t> codes16;   // 16-bit unorm
    std::vector<float> values;            // float: the stored values (half and float exactly)
};

// Image libraries (libpng through OpenImageIO) print their own warnings on stderr; the error that
// reaches the user is OpenImageIO's, in specaa's one line. stderr is closed for the read.
class SilencedStderr {
public:
    SilencedStderr()
    {
        std::fflush(stderr);
        saved_ = ::dup(STDERR_FILENO);
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
        if (null >= 0) ::close(null);
    }
    ~SilencedStderr()
    {
        std::fflush(stderr);
        if (saved_ >= 0) {
            ::dup2(saved_, STDERR_FILENO);
            ::close(saved_);
        }
    }
    SilencedStderr(const SilencedStderr&) = delete;
    SilencedStderr& operator=(const SilencedStderr&) = delete;

private:
    int saved_ = -1;
};

// Any image file is at most this large (an 8192 x 8192 RGBA float EXR without compression is 1 GiB).
constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{3} << 30;

// Reads `what` (e.g. "normal map") from `path`: a regular file (a device or FIFO would never end),
// an image of minChannels to 4 channels. `channelsWanted` words the refusal ("2, 3 or 4").
RawImage readImage(const std::filesystem::path& path, const std::string& what, int minChannels, const char* channelsWanted)
{
    requireRegularFile(what, path, kMaxImageFileBytes);
    const std::string named = what + " " + shown(path);
    const SilencedStderr silenced;
    // create() then open(), so that a failed open's error is taken (and cleared) from the input
    // itself: OpenImageIO 2.4's static open() leaves it allocated (LeakSanitizer reports it).
    // create() picks the reader by extension; an unknown one falls back to open()'s probing.
    auto in = OIIO::ImageInput::create(path.string());
    if (in) {
        OIIO::ImageSpec opened;
        if (!in->open(path.string(), opened)) {
            const std::string reason = in->geterror();
            throw Error(named + ": not an image OpenImageIO can read (" + boundedLine(reason, 200) + ")");
        }
    } else {
        (void)OIIO::geterror(); // create's "no reader for this extension"
        in = OIIO::ImageInput::open(path.string());
        if (!in) throw Error(named + ": not an image OpenImageIO can read (" + boundedLine(OIIO::geterror(), 200) + ")");
    }
    const OIIO::ImageSpec& spec = in->spec();
    RawImage raw;
    raw.width = spec.width;
    raw.height = spec.height;
    raw.channels = spec.nchannels;
    if (spec.deep) throw Error(named + ": a deep image (one sample list per pixel), not a texture");
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1) {
        throw Error(named + ": " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                    (spec.depth != 1 ? " x " + std::to_string(spec.depth) : "") + " texels, not a 2D image with texels");
    }
    if (spec.width > kMaxSide || spec.height > kMaxSide) {
        throw Error(named + ": " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " texels, above the " +
                    std::to_string(kMaxSide) + " per side this tool accepts");
    }
    if (spec.nchannels < minChannels || spec.nchannels > 4) {
        throw Error(named + ": " + std::to_string(spec.nchannels) + (spec.nchannels == 1 ? " channel" : " channels") + " (a " + what +
                    " has " + channelsWanted + ")");
    }
    const std::size_t count = static_cast<std::size_t>(raw.width) * raw.height * raw.channels;
    bool ok = false;
    switch (spec.format.basetype) {
    case OIIO::TypeDesc::UINT8:
        raw.maxCode = 255.0;
        raw.codes8.resize(count);
        ok = in->read_image(0, 0, 0, raw.channels, OIIO::TypeDesc::UINT8, raw.codes8.data());
        break;
    case OIIO::TypeDesc::UINT16:
        raw.maxCode = 65535.0;
        raw.codes16.resize(count);
        ok = in->read_image(0, 0, 0, raw.channels, OIIO::TypeDesc::UINT16, raw.codes16.data());
        break;
    case OIIO::TypeDesc::HALF:
    case OIIO::TypeDesc::FLOAT:
    case OIIO::TypeDesc::DOUBLE:
        raw.values.resize(count);
        ok = in->read_image(0, 0, 0, raw.channels, OIIO::TypeDesc::FLOAT, raw.values.data());
        break;
    default:
        throw Error(named + ": pixel format " + spec.format.c_str() + " (read: 8- or 16-bit unsigned, half, float)");
    }
    if (!ok) throw Error(named + ": cannot read its pixels (" + boundedLine(in->geterror(), 200) + ")");
    return raw;
}

// The value of channel c of texel i: a unorm code k of n bits as k / (2^n - 1) (in double), a float as stored.
double channelValue(const RawImage& raw, std::size_t texel, int channel)
{
    const std::size_t at = texel * static_cast<std::size_t>(raw.channels) + static_cast<std::size_t>(channel);
    if (!raw.codes8.empty()) return raw.codes8[at] / raw.maxCode;
    if (!raw.codes16.empty()) return raw.codes16[at] / raw.maxCode;
    return raw.values[at];
}

void writeExr(const std::filesystem::path& file, int width, int height, const std::vector<std::string>& channels, const float* data)
{
    // A full disk or a failed write leaves no truncated EXR: the file appears only once complete.
    writeFileAtomically("cannot write", file, [&](const std::filesystem::path& temporary) {
        auto out = OIIO::ImageOutput::create(temporary.string());
        if (!out) throw Error(boundedLine(OIIO::geterror(), 200));
        OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
        spec.channelnames = channels;
        spec.attribute("oiio:ColorSpace", "Linear");
        spec.attribute("compression", "zip");
        if (!out->open(temporary.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, data) || !out->close()) {
            throw Error(boundedLine(out->geterror(), 200));
        }
    });
}

} // namespace

NormalMap loadNormalMap(const std::filesystem::path& path, GreenConvention green)
{
    const RawImage raw = readImage(path, "normal map", 2, "2, 3 or 4: x, y[, z[, ignored]]");
    return normalMapFromValues(raw.width, raw.height, raw.channels, raw.maxCode > 0.0,
                               [&](std::size_t texel, int channel) { return channelValue(raw, texel, channel); }, green, "normal map " + shown(path));
}

RoughnessMap loadRoughnessMap(const std::filesystem::path& path, int channel)
{
    const RawImage raw = readImage(path, "roughness map", 1, "1 to 4");
    const int channels = raw.channels;
    if (channel < 0 || channel >= channels) {
        throw Error("roughness map " + shown(path) + ": channel " + std::to_string(channel) + " asked for, the file has " +
                    std::to_string(channels));
    }
    RoughnessMap map;
    map.width = raw.width;
    map.height = raw.height;
    const std::size_t texels = static_cast<std::size_t>(raw.width) * raw.height;
    map.perceptualRoughness.resize(texels);
    for (std::size_t t = 0; t < texels; ++t) {
        const double v = channelValue(raw, t, channel);
        if (!(v >= 0.0 && v <= 1.0)) {
            throw Error("roughness map " + shown(path) + ": " + texelName(t, raw.width) + " is " + std::to_string(v) +
                        ", outside [0, 1]");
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

std::vector<std::filesystem::path> writeLevel(const std::filesystem::path& directory, const Outputs& outputs, std::size_t level,
                                              const MipLevel& mip, const std::vector<float>* roughness)
{
    std::vector<std::filesystem::path> written;
    const auto write = [&](const std::string& stem, const std::vector<std::string>& channels, const float* data) {
        const std::filesystem::path file = directory / (stem + "_mip" + std::to_string(level) + ".exr");
        writeExr(file, mip.width, mip.height, channels, data);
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
