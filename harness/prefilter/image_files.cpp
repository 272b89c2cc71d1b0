// The module libspecaa_prefilter_images.so: prefilter's image files through OpenImageIO. Built with
// hidden symbols; its one entry is specaaPrefilterImageFiles.
#include "prefilter/image_files.hpp"
#include "prefilter/prefilter.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace specaa::prefilter {

namespace {

std::string shown(const std::filesystem::path& path) { return quoteBounded(path.string(), 120); }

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
        throw Error(named + ": " + std::to_string(spec.nchannels) + (spec.nchannels == 1 ? " channel" : " channels") + " (a " + what + " has " +
                    channelsWanted + ")");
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

} // namespace specaa::prefilter

extern "C" __attribute__((visibility("default"))) const specaa::prefilter::ImageFiles* specaaPrefilterImageFiles()
{
    static const specaa::prefilter::ImageFiles table{&specaa::prefilter::readImage, &specaa::prefilter::writeExr, "OpenImageIO " OIIO_VERSION_STRING};
    return &table;
}
