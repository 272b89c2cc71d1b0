// Runs the specaa binary the way a user does and captures its exit status and output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace specaa::test {

struct ProcessResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

inline std::string readFile(const std::filesystem::path& path)
{
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

inline std::filesystem::path scratchDirectory(const std::string& name)
{
    std::filesystem::path dir = std::filesystem::path(SPECAA_TEST_TMP) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Copies glsl/ and hlsl/ so a test can break a header without touching the real ones.
inline std::filesystem::path copyOfHeaders(const std::string& name)
{
    const std::filesystem::path dir = scratchDirectory(name);
    for (const char* language : {"glsl", "hlsl"}) {
        std::filesystem::copy(std::filesystem::path(SPECAA_SOURCE_DIR) / language, dir / language);
    }
    return dir;
}

// `arguments` and `environment` ("NAME=value ...") are shell words; tests pass fixed strings.
inline ProcessResult runSpecaa(const std::string& arguments, const std::string& environment = "")
{
    const std::filesystem::path dir = std::filesystem::path(SPECAA_TEST_TMP);
    std::filesystem::create_directories(dir);
    // ctest may run tests in parallel, each in its own process: pid and counter keep names apart.
    static int counter = 0;
    const std::string stem = (dir / ("process-" + std::to_string(getpid()) + "-" + std::to_string(++counter))).string();
    const std::string command = (environment.empty() ? "" : "env " + environment + " ") + std::string(SPECAA_BINARY) + " " +
                                arguments + " >" + stem + ".out 2>" + stem + ".err </dev/null";
    const int status = std::system(command.c_str());
    ProcessResult result;
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = readFile(stem + ".out");
    result.err = readFile(stem + ".err");
    return result;
}

inline int lineCount(const std::string& text)
{
    int lines = 0;
    for (char c : text) lines += c == '\n';
    return lines;
}

} // namespace specaa::test
