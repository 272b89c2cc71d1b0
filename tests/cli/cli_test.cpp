// Bad input gets one clear line on stderr and a non-zero exit, never a crash or a hang.
#include "catalogue/functions.hpp"
#include "common/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using specaa::test::copyOfHeaders;
using specaa::test::expectOneLineError;
using specaa::test::lineCount;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

TEST(Cli, UnknownOption) { expectOneLineError(runSpecaa("conform --no-such-option"), "no-such-option"); }

TEST(Cli, BadOptionValue) { expectOneLineError(runSpecaa("conform --count many"), "--count"); }

TEST(Cli, MissingSubcommand) { expectOneLineError(runSpecaa(""), "subcommand"); }

TEST(Cli, UnknownFunction)
{
    expectOneLineError(runSpecaa("conform --function specaaNoSuchFilter"), "unknown function 'specaaNoSuchFilter'");
    const auto dir = scratchDirectory("unknown-function");
    std::ofstream(dir / "in.json") << "[]";
    expectOneLineError(runSpecaa("eval --function specaaNoSuchFilter --language glsl --input " + (dir / "in.json").string()), "unknown function");
    expectOneLineError(runSpecaa("cost --function specaaNoSuchFilter"), "unknown function 'specaaNoSuchFilter'");
    expectOneLineError(runSpecaa("cost --function specaaFilterIsotropic --function specaaFilterIsotropic"), "given twice");
    expectOneLineError(runSpecaa("cost --shader-root /nonexistent"), "shader header not found");
    expectOneLineError(runSpecaa("cost --json /nonexistent/dir/cost.json"), "--json");
}

TEST(Cli, MissingInputFile)
{
    expectOneLineError(runSpecaa("eval --function specaaFilterIsotropic --language glsl --input /nonexistent/inputs.json"),
                       "--input '/nonexistent/inputs.json': no such file");
}

TEST(Cli, MalformedInputs)
{
    const auto dir = scratchDirectory("malformed-inputs");
    std::ofstream(dir / "bad.json") << "[[0.5, [1, 2], [0, 0, 0], 0.25, 0.18]]";
    expectOneLineError(runSpecaa("eval --function specaaFilterIsotropic --language glsl --input " + (dir / "bad.json").string()),
                       "argument dndx: expected an array of 3 numbers");
    std::ofstream(dir / "broken.json") << "[[0.5,";
    expectOneLineError(runSpecaa("eval --function specaaFilterIsotropic --language glsl --input " + (dir / "broken.json").string()), "invalid JSON");
}

TEST(Cli, MissingShaderRoot)
{
    expectOneLineError(runSpecaa("conform --shader-root /nonexistent/specaa"), "shader header not found: /nonexistent/specaa/glsl/specaa.glsl");
}

TEST(Cli, ShaderCompileErrorNamesFileAndLine)
{
    const auto root = copyOfHeaders("compile-error");
    // Break line 20 of the shared body: the message must point there.
    const auto body = specaa::test::sharedBody(root);
    std::string text = specaa::test::readFile(body);
    std::size_t position = 0;
    for (int line = 1; line < 20; ++line) position = text.find('\n', position) + 1;
    text.insert(position, "this is not GLSL;\n");
    std::ofstream(body) << text;
    const auto result = runSpecaa("conform --language glsl --function specaaFilterIsotropic --shader-root " + root.string());
    expectOneLineError(result, "shader compile error: ");
    EXPECT_NE(result.err.find("specaa_body.h:20:"), std::string::npos) << result.err;
}

TEST(Cli, OneShaderTreeOptionInEveryCommandAndItsOldSpelling)
{
    // --shader-root names the tree in every command; trade and view's old --source-root still works.
    for (const char* command :
         {"conform", "eval --function specaaFilterIsotropic --language glsl --input x.json", "study", "cost", "trade", "view"}) {
        expectOneLineError(runSpecaa(std::string(command) + " --shader-root /nonexistent/specaa"), "shader header not found");
    }
    expectOneLineError(runSpecaa("trade --source-root /nonexistent/specaa"), "shader header not found");
    expectOneLineError(runSpecaa("view --source-root /nonexistent/specaa"), "shader header not found");
}

TEST(Cli, NoVulkanDevice)
{
    // The loader finds no driver at all: a clear error, not a crash or a silent pass.
    expectOneLineError(
        runSpecaa("conform --function specaaFilterIsotropic", "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json"),
        "no Vulkan device");
}

TEST(Cli, DeviceIndexOutOfRange) { expectOneLineError(runSpecaa("conform --device 99 --function specaaFilterIsotropic"), "--device '99'"); }

TEST(Cli, EvalPrintsDeviceOutputsAsJson)
{
    const auto dir = scratchDirectory("eval");
    std::ofstream(dir / "in.json") << R"([[0.25, [0.1, 0.2, 0.3], [0.05, -0.02, 0.01], 0.25, 0.18], [0.5, [0, 0, 0], [0, 0, 0], 0.25, 0.18]])";
    // --lang: the old spelling of --language, kept for one release.
    const auto result = runSpecaa("eval --validation --function specaaFilterIsotropic --lang hlsl --input " + (dir / "in.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto report = nlohmann::json::parse(result.out);
    ASSERT_EQ(report["results"].size(), 2U);
    EXPECT_EQ(report["results"][1]["output"].get<double>(), 0.5); // zero derivatives: alpha2 back exactly
    for (const auto& entry : report["results"]) EXPECT_TRUE(entry["pass"].get<bool>()) << entry;
}

} // namespace

TEST(Cli, ListNamesEveryFunctionAndTheMatrixEntries)
{
    const auto result = runSpecaa("list");
    ASSERT_EQ(result.exitCode, 0) << result.err;
    for (const auto& spec : specaa::functionRegistry()) EXPECT_NE(result.out.find(spec.name + "("), std::string::npos) << spec.name;
    EXPECT_NE(result.out.find("specaaGgxMatrixD(alpha2Matrix[xx, xy, yy], microNormalTS[3]) -> 1"), std::string::npos) << result.out;
}

// `specaa --version` was an error ("A subcommand is required"): it names the release and the
// default shader tree's commit where that tree is a git checkout.
TEST(Cli, VersionNamesTheReleaseAndTheShaderTree)
{
    const auto result = runSpecaa("--version");
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_EQ(result.out.rfind(std::string("specaa ") + SPECAA_VERSION + ", shader tree '" + SPECAA_SOURCE_DIR + "'", 0), 0U) << result.out;
    const bool commit = result.out.find("' at ") != std::string::npos, unknown = result.out.find("(commit unknown)") != std::string::npos;
    EXPECT_TRUE(commit != unknown) << result.out;
}

// The help and the README against the program (their lists drifted: five built-in scenes in the
// help where there are sixteen, 390 conform cases over 31 functions in the README).
TEST(Cli, HelpAndReadmeSayWhatTheProgramDoes)
{
    const std::filesystem::path scenes = std::filesystem::path(SPECAA_SOURCE_DIR) / "harness" / "trade" / "scenes";
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(scenes)) {
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    }
    ASSERT_GE(names.size(), 16U);
    for (const char* command : {"trade", "view"}) {
        const auto help = runSpecaa(std::string(command) + " --help");
        ASSERT_EQ(help.exitCode, 0) << help.err;
        std::string flat; // CLI11 wraps long descriptions
        for (char c : help.out) flat += (c == '\n' || c == ' ') ? ' ' : c;
        for (const std::string& name : names) EXPECT_NE(flat.find(name), std::string::npos) << command << " --help lacks " << name;
    }
    const auto trade = runSpecaa("trade --help");
    EXPECT_NE(trade.out.find("[0.001, 1]"), std::string::npos) << "--taa-blend's help states the range it enforces";
    // The README's conform figures: 12 compute cases per function (2 languages x 3 precisions x
    // with and without the preserve mode), for the functions `specaa list` names.
    const std::size_t functions = specaa::functionRegistry().size();
    const std::string readme = specaa::test::readFile(std::filesystem::path(SPECAA_SOURCE_DIR) / "README.md");
    const std::string figure = std::to_string(12 * functions) + " compute cases (" + std::to_string(functions) + " functions";
    EXPECT_NE(readme.find(figure), std::string::npos) << "README.md should say: " << figure;
}
