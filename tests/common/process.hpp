// Runs the specaa binary the way a user does and captures its exit status and output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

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

// The shared body under a shader tree (glsl/ and hlsl/ include it as ../include/specaa/shader/).
inline std::filesystem::path sharedBody(const std::filesystem::path& root, const std::string& file = "specaa_body.h")
{
    return root / "include" / "specaa" / "shader" / file;
}

// Copies glsl/, hlsl/ and the shared body they include, so a test can break a header without
// touching the real ones.
inline std::filesystem::path copyOfHeaders(const std::string& name)
{
    const std::filesystem::path dir = scratchDirectory(name);
    const std::filesystem::path source(SPECAA_SOURCE_DIR);
    for (const char* language : {"glsl", "hlsl"}) std::filesystem::copy(source / language, dir / language);
    std::filesystem::create_directories(sharedBody(dir).parent_path());
    std::filesystem::copy(sharedBody(source).parent_path(), sharedBody(dir).parent_path());
    return dir;
}

// Every run is bounded: a command that hangs (the defect some tests guard against) is killed
// after this long and fails its test with exit 124 instead of stalling the suite. The longest
// command of the suite, the default conform run, takes about 60 s and under the sanitizers about
// 150 s on 2 cores: 600 s leaves room for a loaded machine and still ends a hang.
inline constexpr int kProcessTimeoutSeconds = 600;

// `arguments` and `environment` ("NAME=value ...") are shell words; tests pass fixed strings.
// `shellPrefix` runs first in the same shell (e.g. "ulimit -f 1; trap '' XFSZ;").
inline ProcessResult runSpecaa(const std::string& arguments, const std::string& environment = "", const std::string& shellPrefix = "")
{
    const std::filesystem::path dir = std::filesystem::path(SPECAA_TEST_TMP);
    std::filesystem::create_directories(dir);
    // ctest may run tests in parallel, each in its own process: pid and counter keep names apart.
    static int counter = 0;
    const std::string stem = (dir / ("process-" + std::to_string(getpid()) + "-" + std::to_string(++counter))).string();
    const std::string command = shellPrefix + "timeout -k 5 " + std::to_string(kProcessTimeoutSeconds) + " " +
                                (environment.empty() ? "" : "env " + environment + " ") + std::string(SPECAA_BINARY) + " " + arguments + " >" + stem +
                                ".out 2>" + stem + ".err </dev/null";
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

inline constexpr int kUsageOrSetupError = 2;
// The longest error line any input may produce: messages quote at most a few dozen characters of
// a user's value and cut tool diagnostics at 500 (harness/error.hpp).
inline constexpr std::size_t kMaxErrorLineBytes = 700;

// Bad input's contract: exit 2 and one bounded line on stderr that says `expected`.
inline void expectOneLineError(const ProcessResult& result, const std::string& expected)
{
    EXPECT_EQ(result.exitCode, kUsageOrSetupError) << result.err;
    EXPECT_EQ(lineCount(result.err), 1) << result.err;
    EXPECT_LE(result.err.size(), kMaxErrorLineBytes) << result.err.substr(0, 200);
    EXPECT_NE(result.err.find("specaa: error: "), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
}

} // namespace specaa::test
