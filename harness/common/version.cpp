#include "common/version.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <cctype>
#include <sstream>

namespace specaa {

namespace {

std::string firstLine(const std::filesystem::path& path)
{
    try {
        std::string text = readRegularFile("git file", path, 1 << 20);
        const std::size_t end = text.find('\n');
        return end == std::string::npos ? text : text.substr(0, end);
    } catch (const Error&) {
        return "";
    }
}

bool isCommit(const std::string& text)
{
    if (text.size() != 40) return false;
    for (char c : text) {
        if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
    }
    return true;
}

} // namespace

const char* specaaVersion() { return SPECAA_VERSION; }

std::string gitCommitOf(const std::filesystem::path& root)
{
    std::error_code error;
    std::filesystem::path gitDirectory = root / ".git";
    if (std::filesystem::is_regular_file(gitDirectory, error)) { // a worktree: "gitdir: PATH"
        const std::string line = firstLine(gitDirectory);
        if (line.rfind("gitdir: ", 0) != 0) return "";
        std::filesystem::path target = line.substr(8);
        gitDirectory = target.is_absolute() ? target : root / target;
    }
    if (!std::filesystem::is_directory(gitDirectory, error)) return "";
    const std::string head = firstLine(gitDirectory / "HEAD");
    if (isCommit(head)) return head; // detached
    if (head.rfind("ref: ", 0) != 0) return "";
    const std::string ref = head.substr(5);
    // A worktree keeps HEAD itself and the refs in the common folder it names.
    std::filesystem::path common = gitDirectory;
    if (const std::string named = firstLine(gitDirectory / "commondir"); !named.empty()) {
        common = std::filesystem::path(named).is_absolute() ? std::filesystem::path(named) : gitDirectory / named;
    }
    for (const auto& folder : {gitDirectory, common}) {
        if (const std::string loose = firstLine(folder / ref); isCommit(loose)) return loose;
    }
    try {
        std::istringstream packed(readRegularFile("git packed-refs", common / "packed-refs", 64 << 20));
        std::string line;
        while (std::getline(packed, line)) {
            if (line.size() > 41 && line.compare(41, std::string::npos, ref) == 0 && isCommit(line.substr(0, 40))) return line.substr(0, 40);
        }
    } catch (const Error&) {}
    return "";
}

std::string versionLine(const std::filesystem::path& shaderRoot)
{
    const std::string commit = gitCommitOf(shaderRoot);
    return std::string("specaa ") + specaaVersion() + ", shader tree " + quoteBounded(shaderRoot.string(), 200) +
           (commit.empty() ? " (commit unknown)" : " at " + commit);
}

} // namespace specaa
