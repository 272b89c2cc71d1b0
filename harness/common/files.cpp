#include "common/files.hpp"

#include "common/error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

namespace specaa {

namespace {

std::string shown(const std::string& what, const std::filesystem::path& path) { return what + " " + quoteBounded(path.string(), 160); }

std::string reasonOf(int error)
{
    switch (error) {
    case ENOENT:
        return "no such file";
    case ENOTDIR:
        return "a part of the path is not a folder";
    case ELOOP:
        return "a loop of symbolic links";
    case EACCES:
    case EPERM:
        return "permission denied";
    case ENAMETOOLONG:
        return "the path is too long";
    default:
        return std::strerror(error);
    }
}

// The refusal for a stat result, or "" when it names a regular file within the limit.
std::string refusalOf(const struct stat& status, std::uintmax_t maxBytes)
{
    if (S_ISDIR(status.st_mode)) return "a folder, not a file";
    if (!S_ISREG(status.st_mode)) return "not a regular file (a device, FIFO or socket)";
    if (static_cast<std::uintmax_t>(status.st_size) > maxBytes) {
        return "larger than " + std::to_string(maxBytes) + " bytes (" + std::to_string(status.st_size) + ")";
    }
    return "";
}

} // namespace

void requireRegularFile(const std::string& what, const std::filesystem::path& path, std::uintmax_t maxBytes)
{
    struct stat status {};
    if (::stat(path.c_str(), &status) != 0) throw Error(shown(what, path) + ": " + reasonOf(errno));
    if (const std::string refusal = refusalOf(status, maxBytes); !refusal.empty()) throw Error(shown(what, path) + ": " + refusal);
}

std::string readRegularFile(const std::string& what, const std::filesystem::path& path, std::uintmax_t maxBytes)
{
    requireRegularFile(what, path, maxBytes);
    // O_NONBLOCK: should the path have become a FIFO since the check, open must not wait for a writer.
    const int descriptor = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (descriptor < 0) throw Error(shown(what, path) + ": " + reasonOf(errno));
    struct Closer {
        int descriptor;
        ~Closer() { ::close(descriptor); }
    } closer{descriptor};
    struct stat status {};
    if (::fstat(descriptor, &status) != 0) throw Error(shown(what, path) + ": " + reasonOf(errno));
    if (const std::string refusal = refusalOf(status, maxBytes); !refusal.empty()) throw Error(shown(what, path) + ": " + refusal);
    std::string text;
    char buffer[1 << 16];
    for (;;) {
        const ssize_t count = ::read(descriptor, buffer, sizeof buffer);
        if (count < 0 && errno == EINTR) continue;
        if (count < 0) throw Error(shown(what, path) + ": read error: " + reasonOf(errno));
        if (count == 0) break;
        if (text.size() + static_cast<std::size_t>(count) > maxBytes)
            throw Error(shown(what, path) + ": grew past " + std::to_string(maxBytes) + " bytes while read");
        text.append(buffer, static_cast<std::size_t>(count));
    }
    return text;
}

void writeFileAtomically(const std::string& what, const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write)
{
    // A target that is no regular file (/dev/stdout, a FIFO, /dev/full) is written in place: a
    // rename would replace the device or pipe with a file.
    struct stat status {};
    if (::stat(path.c_str(), &status) == 0 && !S_ISREG(status.st_mode)) {
        if (S_ISDIR(status.st_mode)) throw Error(shown(what, path) + ": a folder, not a file");
        try {
            write(path);
        } catch (const Error& e) {
            throw Error(shown(what, path) + ": " + e.what());
        }
        return;
    }
    // The temporary keeps the target's extension (image writers choose the format by it).
    std::random_device entropy;
    std::string name = path.stem().string();
    name.insert(0, 1, '.');
    name.append(".partial-").append(std::to_string(entropy() % 1000000)).append(path.extension().string());
    const std::filesystem::path temporary = path.parent_path() / name;
    auto discard = [&] {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
    };
    try {
        write(temporary);
    } catch (const Error& e) {
        discard();
        throw Error(shown(what, path) + ": " + e.what());
    } catch (...) {
        discard();
        throw;
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        discard();
        throw Error(shown(what, path) + ": cannot replace it: " + reasonOf(error));
    }
}

void writeTextFileAtomically(const std::string& what, const std::filesystem::path& path, const std::string& text)
{
    writeFileAtomically(what, path, [&](const std::filesystem::path& temporary) {
        std::ofstream file(temporary, std::ios::binary | std::ios::trunc); // the target itself where it is a device or FIFO
        if (!file) throw Error(std::string("cannot create it: ") + reasonOf(errno));
        file.write(text.data(), static_cast<std::streamsize>(text.size()));
        file.flush();
        if (!file) throw Error("write failed (is the disk full?)");
        file.close();
        if (!file) throw Error("write failed (is the disk full?)");
    });
}

} // namespace specaa
