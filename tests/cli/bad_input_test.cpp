// Hostile and careless input: every case ends in bounded time and memory with one clear line and
// the documented exit status (2 for usage and setup errors, 1 for a conformance failure).
#include "common/process.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

namespace {

using specaa::test::copyOfHeaders;
using specaa::test::expectOneLineError;
using specaa::test::lineCount;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;
using specaa::test::sharedBody;

constexpr int kConformanceFailure = 1;

std::string evalCommand(const std::string& function, const std::filesystem::path& input, const std::string& extra = "")
{
    return "eval --function " + function + " --language glsl " + extra + " --input " + input.string();
}

std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text)
{
    std::ofstream(path) << text;
    return path;
}

// ---- 1. include cycles ------------------------------------------------------------------------

TEST(BadInput, HeaderThatIncludesItselfStopsAndNamesTheFile)
{
    const auto root = copyOfHeaders("include-self");
    const auto header = root / "glsl" / "specaa.glsl";
    writeFile(header, "#include \"specaa.glsl\"\n" + readFile(header));
    const auto result = runSpecaa("conform --language glsl --function specaaFilterIsotropic --count 0 --shader-root " + root.string());
    expectOneLineError(result, "#include nested more than 32 deep");
    EXPECT_NE(result.err.find("specaa.glsl"), std::string::npos) << result.err;
}

TEST(BadInput, HeaderIncludedTwiceAtEveryLevelEndsWithoutExponentialWork)
{
    // Without a limit on the number of includes this is 2^32 expansions.
    const auto root = copyOfHeaders("include-twice");
    writeFile(root / "hlsl" / "specaa_intrinsics.hlsl", "#include \"specaa_intrinsics.hlsl\"\n#include \"specaa_intrinsics.hlsl\"\n");
    const auto result = runSpecaa("conform --language hlsl --function specaaFilterIsotropic --count 0 --shader-root " + root.string());
    expectOneLineError(result, "specaa_intrinsics.hlsl");
}

TEST(BadInput, CycleBetweenTwoHeaders)
{
    const auto root = copyOfHeaders("include-cycle");
    writeFile(sharedBody(root), "#include \"cycle.h\"\n");
    writeFile(sharedBody(root, "cycle.h"), "#include \"specaa_body.h\"\n");
    const auto result = runSpecaa("conform --language glsl --function specaaFilterIsotropic --count 0 --shader-root " + root.string());
    expectOneLineError(result, "#include nested more than 32 deep");
}

// ---- 2. deep nesting in eval --------------------------------------------------------------------

TEST(BadInput, EvalArgumentNestedOneHundredThousandDeep)
{
    const auto dir = scratchDirectory("eval-deep");
    const std::size_t depth = 100000;
    // The vector argument itself nested 100,000 deep, as the error message once serialised it.
    const auto input = writeFile(dir / "deep.json", "[[" + std::string(depth, '[') + "0.5" + std::string(depth, ']') + "]]");
    expectOneLineError(runSpecaa(evalCommand("specaaProjectedHalfvector", input)), "argument halfvectorTS[0]: nested deeper than a vector");
}

TEST(BadInput, EvalNamesTheEntriesOfAMatrixArgument)
{
    // A 2x2 roughness matrix is its upper triangle, [xx, xy, yy]: written as rows, or with 4 numbers,
    // the message says so.
    const auto dir = scratchDirectory("eval-matrix");
    const auto rows = writeFile(dir / "rows.json", "[[[[0.1, 0], [0, 0.1]], [0, 0, 1]]]");
    expectOneLineError(runSpecaa(evalCommand("specaaGgxMatrixD", rows)), "a symmetric 2x2 matrix is 3 numbers [xx, xy, yy]");
    const auto four = writeFile(dir / "four.json", "[[[0.1, 0, 0, 0.1], [0, 0, 1]]]");
    expectOneLineError(runSpecaa(evalCommand("specaaGgxMatrixD", four)), "more than 3 numbers (a symmetric 2x2 matrix is [xx, xy, yy])");
    const auto two = writeFile(dir / "two.json", "[[[0.1, 0], [0, 0, 1]]]");
    expectOneLineError(runSpecaa(evalCommand("specaaGgxMatrixD", two)), "3 numbers (a symmetric 2x2 matrix as [xx, xy, yy]), got 2");
}

// ---- 3. report paths --------------------------------------------------------------------------

TEST(BadInput, ReportPathsAreCheckedBeforeAnyDeviceWork)
{
    const auto dir = scratchDirectory("report-paths");
    // No Vulkan driver at all: a path error must come first, so the run never reached the device.
    const std::string noDevice = "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json";
    expectOneLineError(runSpecaa("conform --json /nonexistent/folder/report.json", noDevice), "--json '/nonexistent/folder/report.json'");
    expectOneLineError(runSpecaa("conform --junit " + dir.string(), noDevice), "is a directory");
    expectOneLineError(runSpecaa("conform --json ''", noDevice), "--json");
    expectOneLineError(runSpecaa("conform --junit ''", noDevice), "--junit");
}

TEST(BadInput, ConformanceFailureStaysExitOneWhenAReportCannotBeWritten)
{
    // /dev/full passes the early check (it exists and is writable) and fails on write: the failing
    // run must still exit 1, and the valid JUnit report must still be written.
    const auto root = copyOfHeaders("report-write-failure");
    const auto body = sharedBody(root);
    std::string text = readFile(body);
    const std::string from = "SPECAA_T variance = sigma2 * (";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "SPECAA_T variance = SPECAA_T(3.0) * sigma2 * (");
    writeFile(body, text);
    const auto dir = scratchDirectory("report-write-failure-out");
    const auto result = runSpecaa("conform --language hlsl --precision fp32 --no-preserve --count 256 --function specaaFilterIsotropic "
                                  "--json /dev/full --junit " +
                                  (dir / "report.xml").string() + " --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, kConformanceFailure) << result.out << result.err;
    EXPECT_NE(result.err.find("--json"), std::string::npos) << result.err;
    EXPECT_NE(readFile(dir / "report.xml").find("inputs failed"), std::string::npos);
}

// The README's exit status: 1 also when a report could not be written (it exited 2). A device
// target (/dev/full) is written in place, never replaced by a renamed file.
TEST(BadInput, PassingRunWithAnUnwritableReportExitsOne)
{
    const auto result = runSpecaa("conform --precision fp32 --no-preserve --count 16 --function specaaAlphaFromAlpha2 --json /dev/full");
    EXPECT_EQ(result.exitCode, kConformanceFailure) << result.err;
    EXPECT_EQ(lineCount(result.err), 1) << result.err;
    EXPECT_NE(result.err.find("--json '/dev/full': write failed"), std::string::npos) << result.err;
    struct stat status {};
    ASSERT_EQ(stat("/dev/full", &status), 0);
    EXPECT_TRUE(S_ISCHR(status.st_mode)) << "/dev/full must still be the device";
}

// A full disk (a 512-byte file-size limit, SIGXFSZ ignored) leaves no truncated report and no
// temporary beside it; the report that is written names specaa's version and the shader tree.
TEST(BadInput, ReportsAreWholeOrAbsentAndNameTheirVersion)
{
    const auto dir = scratchDirectory("report-whole-or-absent");
    const std::string run = "conform --precision fp32 --no-preserve --count 16 --function specaaAlphaFromAlpha2 --json ";
    const auto full = runSpecaa(run + (dir / "full.json").string(), "", "ulimit -f 1; trap '' XFSZ; ");
    EXPECT_EQ(full.exitCode, kConformanceFailure) << full.err;
    EXPECT_NE(full.err.find("write failed"), std::string::npos) << full.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "no report and no temporary are left";
    const auto whole = runSpecaa(run + (dir / "whole.json").string());
    ASSERT_EQ(whole.exitCode, 0) << whole.err;
    const auto report = nlohmann::json::parse(readFile(dir / "whole.json"));
    EXPECT_EQ(report["specaa"]["version"], SPECAA_VERSION);
    EXPECT_EQ(report["specaa"]["shaderTree"], std::string(SPECAA_SOURCE_DIR));
    EXPECT_TRUE(report["specaa"]["shaderTreeCommit"].is_null() || report["specaa"]["shaderTreeCommit"].get<std::string>().size() == 40);
}

// Every option that takes a value refuses an empty one, and every number option NaN and Inf (CLI11
// read "" as 0 or the default, and NaN passed every range check).
TEST(BadInput, EmptyAndNonFiniteValuesAreRefused)
{
    expectOneLineError(runSpecaa("conform --count ''"), "--count: an empty value");
    expectOneLineError(runSpecaa("prefilter x.png --output out --alpha ''"), "--alpha: an empty value");
    expectOneLineError(runSpecaa("trade --margin nan"), "--margin: not a finite number");
    expectOneLineError(runSpecaa("trade --max-anisotropy nan"), "--max-anisotropy: not a finite number");
    expectOneLineError(runSpecaa("trade --taa --taa-blend nan"), "--taa-blend: not a finite number");
    expectOneLineError(runSpecaa("trade --taa-blend 0.5"), "--taa-blend requires --taa");
    expectOneLineError(runSpecaa("bench --fp32-lanes nan --clock-mhz 100"), "--fp32-lanes: not a finite number");
    expectOneLineError(runSpecaa("diagnose x.glsl --entry f --kind isotropic --sigma2 -nan"), "--sigma2: not a finite number");
}

// A FIFO as eval's --input blocked the command; a device never ended. Both are refused up front.
TEST(BadInput, EvalInputMustBeARegularFile)
{
    const auto dir = scratchDirectory("eval-fifo");
    ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
    expectOneLineError(runSpecaa(evalCommand("specaaAlphaFromAlpha2", dir / "fifo")), "not a regular file");
    expectOneLineError(runSpecaa(evalCommand("specaaAlphaFromAlpha2", "/dev/zero")), "not a regular file");
}

// Infinite bounds stay [lo, hi] arrays (a brace pair of two strings was an object, and the
// interval was lost), and each output says whether NaN is allowed.
TEST(BadInput, EvalBoundsStayArraysAndSayWhenNaNIsAllowed)
{
    const auto dir = scratchDirectory("eval-infinite-bounds");
    const auto input = writeFile(dir / "inf.json", R"([[[0.5, 0.5], ["Inf", "-Inf"], [0, 1], 0.25]])");
    const auto result = runSpecaa(evalCommand("specaaFilterAnisotropic", input));
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto report = nlohmann::json::parse(result.out);
    const auto& first = report["results"][0];
    ASSERT_TRUE(first["allowed"].is_array());
    for (const auto& row : first["allowed"]) {
        ASSERT_TRUE(row.is_array()) << first["allowed"];
        for (const auto& bounds : row) {
            ASSERT_TRUE(bounds.is_array() && bounds.size() == 2) << first["allowed"];
        }
    }
    ASSERT_TRUE(first["nanAllowed"].is_array());
    EXPECT_TRUE(first["nanAllowed"][0][0].is_boolean());
    EXPECT_EQ(report["specaa"]["version"], SPECAA_VERSION);
}

// ---- 4. eval limits and memory ------------------------------------------------------------------

std::filesystem::path writeScalarInputs(const std::filesystem::path& path, std::size_t count)
{
    std::ofstream file(path);
    file << "[";
    for (std::size_t i = 0; i < count; ++i) file << (i ? ",[0.5]" : "[0.5]");
    file << "]";
    return path;
}

TEST(BadInput, EvalRefusesMoreInputsThanOneEvaluationTakes)
{
    const auto dir = scratchDirectory("eval-too-many");
    constexpr std::size_t kMaxInputs = std::size_t{65535} * 64;
    const auto input = writeScalarInputs(dir / "many.json", kMaxInputs + 1);
    expectOneLineError(runSpecaa(evalCommand("specaaAlphaFromAlpha2", input)), "more than 4194240 inputs");
}

long peakChildResidentKiB()
{
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    return usage.ru_maxrss;
}

TEST(BadInput, EvalMemoryPerInputStaysWithinItsBudget)
{
    // The budget: every value is held at most four times (the parsed inputs with the vector's
    // growth slack, the device buffer, the output copy), 4 x 4 bytes per float of input and output:
    // 16 x (11 + 1) = 192 bytes per input of specaaFilterIsotropic. The fixed cost (driver, glslang)
    // cancels in the difference between two sizes. A document held in memory costs over 1 KB per input.
    const auto dir = scratchDirectory("eval-memory");
    auto writeInputs = [&](const std::string& name, std::size_t count) {
        std::ofstream file(dir / name);
        file << "[";
        for (std::size_t i = 0; i < count; ++i) file << (i ? "," : "") << "[0.25,[0.1,0.2,0.3],[0.05,-0.02,0.01],0.25,0.18]";
        file << "]";
        return dir / name;
    };
    constexpr std::size_t kSmall = std::size_t{1} << 14, kLarge = std::size_t{1} << 19;
    const auto small = writeInputs("small.json", kSmall);
    const auto large = writeInputs("large.json", kLarge);
    // In the sanitizer build, AddressSanitizer's quarantine would hold every freed buffer; without it
    // its cost is the 1/8 shadow of what the program touches. (Ignored by uninstrumented builds.)
    const std::string noQuarantine = "ASAN_OPTIONS=quarantine_size_mb=0:detect_leaks=1:halt_on_error=1";
    ASSERT_EQ(runSpecaa(evalCommand("specaaFilterIsotropic", small), noQuarantine).exitCode, 0);
    const long smallKiB = peakChildResidentKiB();
    ASSERT_EQ(runSpecaa(evalCommand("specaaFilterIsotropic", large), noQuarantine).exitCode, 0);
    const long largeKiB = peakChildResidentKiB();
    const double bytesPerInput = static_cast<double>(largeKiB - smallKiB) * 1024.0 / static_cast<double>(kLarge - kSmall);
    RecordProperty("bytesPerInput", std::to_string(bytesPerInput));
    EXPECT_LE(bytesPerInput, 192.0) << "peak " << smallKiB << " KiB at " << kSmall << " inputs, " << largeKiB << " KiB at " << kLarge;
}

// ---- 5. no silent input changes -----------------------------------------------------------------

TEST(BadInput, EvalKeepsNegativeZeroAndShowsRoundedInputs)
{
    const auto dir = scratchDirectory("eval-negative-zero");
    const auto input = writeFile(dir / "in.json", "[[-0], [0.1], [0.5]]");
    const auto result = runSpecaa(evalCommand("specaaAlpha2FromAlpha", input));
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto report = nlohmann::json::parse(result.out);
    const auto& results = report["results"];
    ASSERT_EQ(results.size(), 3U);
    // -0 is a float value: used as written, so no inputUsed entry.
    EXPECT_FALSE(results[0].contains("inputUsed")) << results[0];
    ASSERT_TRUE(results[1].contains("inputUsed")) << results[1]; // 0.1 is not a float
    EXPECT_EQ(results[1]["inputUsed"][0].get<double>(), static_cast<double>(0.1F));
    EXPECT_FALSE(results[2].contains("inputUsed")); // 0.5 is exact
}

TEST(BadInput, EvalNegativeZeroReachesTheDevice)
{
    // specaaProjectedHalfvector returns its input's x and y: a -0 written must come back as -0.
    const auto dir = scratchDirectory("eval-negative-zero-device");
    const auto input = writeFile(dir / "in.json", "[[[-0, -0.0, 1]]]");
    const auto result = runSpecaa(evalCommand("specaaProjectedHalfvector", input));
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(result.out.find("\"output\":[-0.0,-0.0]"), std::string::npos) << result.out;
}

TEST(BadInput, EvalRefusesNumbersBeyondTheTargetFormat)
{
    const auto dir = scratchDirectory("eval-range");
    const auto fp32 = writeFile(dir / "fp32.json", "[[1e39]]");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", fp32)), "fp32.json'");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", fp32)), "argument alpha: '1e+39' is beyond the fp32 range");
    const auto fp16 = writeFile(dir / "fp16.json", "[[70000]]");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", fp16, "--precision fp16")), "'70000' is beyond the fp16 range");
    const auto huge = writeFile(dir / "huge.json", "[[1e400]]");
    const auto result = runSpecaa(evalCommand("specaaAlpha2FromAlpha", huge));
    expectOneLineError(result, "--input '" + huge.string() + "': input 0, argument alpha: '1e400' is beyond the fp32 range");
}

TEST(BadInput, EvalRefusesBadStructureNamingTheInput)
{
    const auto dir = scratchDirectory("eval-structure");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "a.json", "[[0.5], [true]]"))),
                       "input 1, argument alpha: expected a number");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "b.json", "[[0.5, 0.5]]"))), "more than the 1 arguments");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "c.json", "{\"alpha\": 1}"))), "expected an array of inputs");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "d.json", "[[\"" + std::string(100000, 'x') + "\"]]"))),
                       "a string token longer than 64 characters");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "e.json", "[[1" + std::string(100000, '0') + "]]"))),
                       "a number token longer than 256 characters");
}

// ---- 6. numbers are never wrapped -----------------------------------------------------------------

TEST(BadInput, NumbersAreNeverWrapped)
{
    expectOneLineError(runSpecaa("conform --seed -1"), "--seed: '-1' is not a whole number");
    expectOneLineError(runSpecaa("conform --seed 99999999999999999999999"), "--seed: '99999999999999999999999' is not a whole number");
    expectOneLineError(runSpecaa("conform --device 99999999999999999999999 --count 0"), "--device '99999999999999999999999': no such device");
    expectOneLineError(runSpecaa("conform --count 2e40"), "--count: '2e40' is not a whole number from 0 to 1099511627776");
    expectOneLineError(runSpecaa("conform --count 1.5"), "--count: '1.5'");
}

TEST(BadInput, CountInExponentFormIsTakenExactly)
{
    const auto dir = scratchDirectory("count-exponent");
    const auto result = runSpecaa("conform --precision fp32 --no-preserve --language glsl --count 1e3 --function specaaAlphaFromAlpha2 --json " +
                                  (dir / "r.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto report = nlohmann::json::parse(readFile(dir / "r.json"));
    EXPECT_EQ(report["randomInputsPerFunction"].get<std::uint64_t>(), 1000U);
}

TEST(BadInput, DirectoryAsInputAndUnknownCommand)
{
    const auto dir = scratchDirectory("input-directory");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", dir)), "is a directory");
    expectOneLineError(runSpecaa("conformm --count 1"), "unknown command 'conformm'");
}

// ---- 7. nothing checked is not a success ---------------------------------------------------------

TEST(BadInput, NothingCheckedIsNotASuccess)
{
    const auto dir = scratchDirectory("nothing-checked");
    expectOneLineError(runSpecaa(evalCommand("specaaAlpha2FromAlpha", writeFile(dir / "empty.json", "[]"))), "no inputs");
    expectOneLineError(runSpecaa("conform --function specaaFilterIsotropic --function specaaFilterIsotropic"), "given twice");
}

// The fragment pass's three ways in: glslang for GLSL and for HLSL, and Slang for HLSL.
constexpr const char* kFragmentPassCompilers[] = {"--language glsl", "--language hlsl", "--language hlsl --compiler slang"};

TEST(BadInput, SkippedFragmentFormMustBeOneTheHeaderLacks)
{
    // Names are checked before any device work; a form the headers declare cannot be skipped
    // (its macro breaks the declaration), so the fragment pass never checks fewer forms unseen.
    expectOneLineError(runSpecaa("conform --skip-fragment-form specaaFilterIsotropic"), "is not a fragment form");
    expectOneLineError(runSpecaa("conform --skip-fragment-form specaaFilterIsotropicFragment --skip-fragment-form specaaFilterIsotropicFragment"),
                       "given twice");
    // Under the sanitizers: Slang's own leak on that macro error is suppressed (tests/lsan.supp). The
    // fast unwinder reaches Slang's frames; the full one would take minutes over its allocations.
    const std::string slangLeak = "LSAN_OPTIONS=suppressions=" + std::string(SPECAA_SOURCE_DIR) + "/tests/lsan.supp:print_suppressions=0";
    for (const char* compiler : kFragmentPassCompilers) {
        const bool slang = std::string(compiler).find("slang") != std::string::npos;
        expectOneLineError(runSpecaa(std::string("conform ") + compiler +
                                         " --precision fp32 --count 16 --no-preserve --skip-fragment-form specaaFilterIsotropicFragment",
                                     slang ? slangLeak : ""),
                           "--skip-fragment-form specaaFilterIsotropicFragment: the headers declare specaaFilterIsotropicFragment");
    }
}

// The web paste without its skips: the one line names every form it lacks (tests/CMakeLists.txt:
// SPECAA_WEB_PASTE_SKIPPED_FORMS) as the options that check the others, from each compiler's errors.
TEST(BadInput, AHeaderWithoutSomeFragmentFormsNamesThemAll)
{
    std::vector<std::string> lacking;
    std::istringstream list(SPECAA_WEB_PASTE_SKIPPED_FORMS);
    for (std::string name; std::getline(list, name, ',');) lacking.push_back(name);
    ASSERT_FALSE(lacking.empty());
    const std::string webRoot = std::string(SPECAA_SOURCE_DIR) + "/single/web";
    for (const char* compiler : kFragmentPassCompilers) {
        const auto result = runSpecaa(std::string("conform ") + compiler + " --precision fp32 --count 16 --no-preserve --shader-root " + webRoot);
        expectOneLineError(result, "headers lack the fragment forms");
        for (const std::string& name : lacking) {
            EXPECT_NE(result.err.find("--skip-fragment-form " + name + " "), std::string::npos) << compiler << ": " << name << "\n" << result.err;
        }
        std::size_t options = 0;
        for (std::size_t at = result.err.find("--skip-fragment-form "); at != std::string::npos;
             at = result.err.find("--skip-fragment-form ", at + 1)) {
            ++options;
        }
        EXPECT_EQ(options, lacking.size()) << compiler << ": " << result.err;
    }
}

// ---- 8. long runs -------------------------------------------------------------------------------

TEST(BadInput, LongRunShowsProgressOnATerminalAndAnEstimate)
{
    // script(1) gives the run a terminal; it is stopped once the estimate and a progress line are
    // on screen (after at most 60 s, however loaded the machine: the estimate needs 1 s of work).
    const auto dir = scratchDirectory("progress");
    const std::string log = (dir / "terminal.log").string();
    const std::string run =
        std::string(SPECAA_BINARY) + " conform --count 1e12 --language glsl --precision fp32 --no-preserve --function specaaFilterIsotropic";
    const std::string command = "script -qfec '" + run + "' " + log + " >/dev/null 2>&1 & pid=$!; " +
                                "for i in $(seq 600); do grep -q 'inputs to go at' " + log + " 2>/dev/null && grep -q ' left' " + log +
                                " && break; sleep 0.1; done; kill $pid; wait $pid";
    (void)std::system(command.c_str()); // std::system runs it with /bin/sh
    const std::string seen = readFile(log);
    EXPECT_NE(seen.find("conform: 0/1 cases"), std::string::npos) << seen.substr(0, 400);
    EXPECT_NE(seen.find("inputs to go at"), std::string::npos) << seen.substr(0, 400);
    EXPECT_NE(seen.find(" left"), std::string::npos) << seen.substr(0, 400);
}

TEST(BadInput, ReportsAndPipesCarryNoProgress)
{
    const auto dir = scratchDirectory("no-progress");
    const auto result = runSpecaa("conform --count 4096 --no-fragment --function specaaFilterIsotropic --json " + (dir / "r.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_EQ(result.err, "");
    EXPECT_EQ(result.out.find('\r'), std::string::npos);
    EXPECT_EQ(readFile(dir / "r.json").find('\r'), std::string::npos);
}

} // namespace
