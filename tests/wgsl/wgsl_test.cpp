// The WGSL files against the GLSL/HLSL body they are written out from (WGSL has no preprocessor,
// so nothing but this test keeps the hand-written twins honest), and WGSL's bad input.
#include "common/process.hpp"

#include "gpu/compiler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using specaa::test::expectOneLineError;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

const std::filesystem::path kSource(SPECAA_SOURCE_DIR);

struct Signature {
    std::string name;
    std::vector<std::pair<std::string, std::string>> args; // (name, type)
    std::string result;
    std::string contract; // the comment lines right above, joined
    std::string body;
};

std::string squeeze(const std::string& text)
{
    std::string out;
    for (char c : text) {
        if (c == '\n' || c == '\t') c = ' ';
        if (c != ' ' || (!out.empty() && out.back() != ' ')) out += c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

// The `//` lines directly above `position` (no blank line between), without the slashes.
std::string contractAbove(const std::string& text, std::size_t position)
{
    std::vector<std::string> lines;
    std::size_t end = position;
    while (end > 0) {
        const std::size_t lineEnd = end - 1; // the '\n' before the current line
        const std::size_t lineStart = text.rfind('\n', lineEnd == 0 ? 0 : lineEnd - 1);
        const std::size_t begin = lineStart == std::string::npos ? 0 : lineStart + 1;
        const std::string line = text.substr(begin, lineEnd - begin);
        if (line.rfind("//", 0) != 0) break;
        lines.insert(lines.begin(), line.substr(2));
        if (begin == 0) break;
        end = begin;
    }
    std::string joined;
    for (const std::string& line : lines) joined += line + " ";
    return squeeze(joined);
}

std::vector<std::pair<std::string, std::string>> splitArgs(const std::string& list, bool wgsl)
{
    std::vector<std::pair<std::string, std::string>> args;
    std::stringstream stream(squeeze(list));
    std::string arg;
    while (std::getline(stream, arg, ',')) {
        arg = squeeze(arg);
        if (arg.empty()) continue;
        if (wgsl) {
            const std::size_t colon = arg.find(':');
            args.emplace_back(squeeze(arg.substr(0, colon)), squeeze(arg.substr(colon + 1)));
        } else {
            const std::size_t space = arg.rfind(' ');
            args.emplace_back(arg.substr(space + 1), arg.substr(0, space));
        }
    }
    return args;
}

std::string bodyAt(const std::string& text, std::size_t open)
{
    int depth = 0;
    for (std::size_t i = open; i < text.size(); ++i) {
        if (text[i] == '{') ++depth;
        if (text[i] == '}' && --depth == 0) return text.substr(open, i - open + 1);
    }
    return text.substr(open);
}

std::vector<Signature> glslFunctions(const std::filesystem::path& path)
{
    const std::string text = readFile(path);
    const std::regex pattern(R"(\n(SPECAA_T\w*) (specaa\w+)\(([^)]*)\)\n\{)");
    std::vector<Signature> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator(); ++it) {
        const std::size_t start = static_cast<std::size_t>(it->position(0)) + 1;
        out.push_back({(*it)[2], splitArgs((*it)[3], false), (*it)[1], contractAbove(text, start),
                       bodyAt(text, start + static_cast<std::size_t>(it->length(0)) - 2)});
    }
    return out;
}

std::vector<Signature> wgslFunctions(const std::filesystem::path& path)
{
    const std::string text = readFile(path);
    const std::regex pattern(R"(\nfn (specaa\w+)\(([^)]*)\) -> (\w+) \{)");
    std::vector<Signature> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator(); ++it) {
        const std::size_t start = static_cast<std::size_t>(it->position(0)) + 1;
        out.push_back({(*it)[1], splitArgs((*it)[2], true), (*it)[3], contractAbove(text, start),
                       bodyAt(text, start + static_cast<std::size_t>(it->length(0)) - 2)});
    }
    return out;
}

// The body's type names in WGSL, f32 or f16.
std::string wgslType(const std::string& glsl, bool half)
{
    static const std::map<std::string, std::string> f32{
        {"SPECAA_T", "f32"}, {"SPECAA_T2", "vec2f"}, {"SPECAA_T3", "vec3f"}, {"SPECAA_T4", "vec4f"}, {"SPECAA_T2X2", "mat2x2f"}};
    static const std::map<std::string, std::string> f16{
        {"SPECAA_T", "f16"}, {"SPECAA_T2", "vec2h"}, {"SPECAA_T3", "vec3h"}, {"SPECAA_T4", "vec4h"}, {"SPECAA_T2X2", "mat2x2h"}};
    const auto& table = half ? f16 : f32;
    const auto found = table.find(glsl);
    return found == table.end() ? "?" + glsl : found->second;
}

// The contract text of a GLSL function as its WGSL twin states it: derivative builtins and
// precision names in WGSL's words.
std::string inWgslWords(std::string text)
{
    const std::vector<std::pair<std::string, std::string>> words{{"ddx/ddy", "dpdx/dpdy"}, {"ddx and ddy", "dpdx and dpdy"}};
    for (const auto& [from, to] : words) {
        for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
    }
    return text;
}

// Functions whose WGSL contract states a WGSL fact the GLSL one cannot: each with its reason.
const std::map<std::string, std::string> kContractsThatDiffer{
    {"specaaDifferenceOfProducts", "WGSL has no precise: fma in place of Veltkamp's split, fused or not"},
    {"specaaDifferenceOfProductsF16", "the f16 form calls the f32 one"},
    {"specaaFilterKaplanyan2016DeferredFragment", "fragCoord is @builtin(position).xy; derivatives are dpdxFine"},
};

struct Twins {
    std::filesystem::path glsl;
    std::filesystem::path wgsl;
    bool half;
};

void expectTwins(const Twins& twins)
{
    const std::vector<Signature> glsl = glslFunctions(twins.glsl);
    const std::vector<Signature> wgsl = wgslFunctions(twins.wgsl);
    ASSERT_GT(glsl.size(), 10U) << twins.glsl;
    std::map<std::string, std::size_t> mostArgs;
    std::map<std::string, int> overloads;
    for (const Signature& f : glsl) {
        mostArgs[f.name] = std::max(mostArgs[f.name], f.args.size());
        ++overloads[f.name];
    }
    std::map<std::string, const Signature*> byName;
    for (const Signature& f : wgsl) {
        EXPECT_TRUE(byName.emplace(f.name, &f).second) << f.name << " is defined twice in " << twins.wgsl;
    }
    std::set<std::string> matched;
    for (const Signature& g : glsl) {
        std::string name = g.name;
        if (overloads[g.name] > 1) {
            if (g.name == "specaaAlpha2QuadraticForm")
                name += g.args.size() == mostArgs[g.name] ? "WithDeterminant" : "";
            else if (g.args.size() < mostArgs[g.name])
                name += "Default";
        }
        if (twins.half) name += "F16";
        const auto found = byName.find(name);
        if (found == byName.end()) {
            ADD_FAILURE() << g.name << " (" << g.args.size() << " arguments) has no WGSL twin " << name << " in " << twins.wgsl;
            continue;
        }
        const Signature& w = *found->second;
        matched.insert(name);
        EXPECT_EQ(wgslType(g.result, twins.half), w.result) << name << ": result type";
        ASSERT_EQ(g.args.size(), w.args.size()) << name << ": argument count";
        for (std::size_t i = 0; i < g.args.size(); ++i) {
            // The f16 DifferenceOfProducts keeps GLSL's xValue names; every other argument keeps its name too.
            EXPECT_EQ(g.args[i].first, w.args[i].first) << name << ": argument " << i;
            EXPECT_EQ(wgslType(g.args[i].second, twins.half), w.args[i].second) << name << ": type of " << g.args[i].first;
        }
        if (!kContractsThatDiffer.count(name)) {
            EXPECT_EQ(inWgslWords(g.contract), w.contract) << name << ": the contract above the function differs from " << twins.glsl;
        }
        EXPECT_FALSE(w.contract.empty()) << name << " has no contract comment";
        // A Default form passes the SPECAA_DEFAULT_* constants, as GLSL's short overload does.
        const bool usesSigma = g.body.find("SPECAA_DEFAULT_SIGMA2") != std::string::npos;
        const bool usesKappa = g.body.find("SPECAA_DEFAULT_KAPPA") != std::string::npos;
        EXPECT_EQ(usesSigma, w.body.find("SPECAA_DEFAULT_SIGMA2") != std::string::npos) << name;
        EXPECT_EQ(usesKappa, w.body.find("SPECAA_DEFAULT_KAPPA") != std::string::npos) << name;
    }
    for (const Signature& w : wgsl) {
        EXPECT_TRUE(matched.count(w.name)) << w.name << " in " << twins.wgsl << " has no GLSL/HLSL twin";
    }
}

TEST(WgslParity, CoreFormsHaveTheirTwinsWithTheSameArgumentsAndContracts)
{
    expectTwins({kSource / "include/specaa/shader/specaa_body.h", kSource / "wgsl/specaa.wgsl", false});
}

TEST(WgslParity, F16FormsHaveTheirTwins) { expectTwins({kSource / "include/specaa/shader/specaa_body.h", kSource / "wgsl/specaa_f16.wgsl", true}); }

TEST(WgslParity, FragmentFormsHaveTheirTwinsAndUseFineDerivatives)
{
    expectTwins({kSource / "include/specaa/shader/specaa_fragment_body.h", kSource / "wgsl/specaa_fragment.wgsl", false});
    const std::string text = readFile(kSource / "wgsl/specaa_fragment.wgsl");
    EXPECT_EQ(text.find("dpdx("), std::string::npos) << "coarse-or-fine dpdx: the fragment forms take dpdxFine";
    EXPECT_NE(text.find("uniform control flow"), std::string::npos) << "the uniformity rule is stated";
}

TEST(WgslParity, TheGlslAndHlslHeadersDeclareNoFunctionOfTheirOwn)
{
    // The parity above reads the shared body: the language preludes must add no public function.
    for (const char* header : {"glsl/specaa.glsl", "hlsl/specaa.hlsl", "glsl/specaa_fragment.glsl", "hlsl/specaa_fragment.hlsl"}) {
        EXPECT_TRUE(glslFunctions(kSource / header).empty()) << header;
    }
}

// ---- naga: the adoption examples and the documented stage rule ------------------------------

specaa::ShaderSource pastedAfterTheFiles(const std::string& name, const std::string& text)
{
    specaa::ShaderSource source;
    source.language = specaa::Language::Wgsl;
    source.stage = specaa::Stage::Fragment;
    source.name = name;
    source.text = "#include \"specaa.wgsl\"\n#include \"specaa_fragment.wgsl\"\n" + text;
    source.includeDirs = {kSource / "wgsl"};
    return source;
}

std::string nagaError(const specaa::ShaderSource& source)
{
    try {
        specaa::checkWgslWithNaga(source);
    } catch (const std::exception& error) {
        return error.what();
    }
    return "";
}

TEST(WgslAdoption, DocumentedSnippetsPassNaga)
{
    const std::string text = readFile(kSource / "docs" / "adoption.md");
    const std::regex snippet(R"(<!-- snippet: (wgsl [\w -]+) -->\s*```wgsl\n([\s\S]*?)```)");
    int count = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), snippet); it != std::sregex_iterator(); ++it, ++count) {
        EXPECT_EQ(nagaError(pastedAfterTheFiles((*it)[1], (*it)[2])), "") << (*it)[1];
    }
    EXPECT_GE(count, 2) << "the WGSL snippets of docs/adoption.md";
}

TEST(WgslAdoption, NagaRejectsAFragmentFormInCompute)
{
    // The fragment file's contract: derivatives in the fragment stage only, and naga says so.
    const std::string compute = "@group(0) @binding(0) var<storage, read_write> values: array<f32>;\n"
                                "@compute @workgroup_size(1) fn main() {\n"
                                "    values[0] = specaaFilterIsotropicFragmentDefault(0.1, vec3f(values[1], 0.0, 1.0));\n}\n";
    EXPECT_NE(nagaError(pastedAfterTheFiles("compute.wgsl", compute)).find("forbidden at this stage"), std::string::npos);
    const std::string fragment = "@fragment fn main(@location(0) normalWS: vec3f) -> @location(0) vec4f {\n"
                                 "    return vec4f(specaaFilterIsotropicFragmentDefault(0.1, normalWS));\n}\n";
    EXPECT_EQ(nagaError(pastedAfterTheFiles("fragment.wgsl", fragment)), "");
}

// ---- bad input ------------------------------------------------------------------------------

std::filesystem::path copyOfWgsl(const std::string& name)
{
    const std::filesystem::path root = scratchDirectory(name);
    std::filesystem::copy(kSource / "wgsl", root / "wgsl");
    return root;
}

TEST(WgslBadInput, NagaErrorNamesFileAndLineInOneLine)
{
    const auto root = copyOfWgsl("wgsl-compile-error");
    std::string text = readFile(root / "wgsl" / "specaa.wgsl");
    std::size_t position = 0;
    for (int line = 1; line < 120; ++line) position = text.find('\n', position) + 1;
    text.insert(position, "this is not WGSL;\n");
    std::ofstream(root / "wgsl" / "specaa.wgsl") << text;
    const auto result = runSpecaa("conform --language wgsl --function specaaFilterIsotropic --count 16 --shader-root " + root.string());
    expectOneLineError(result, "shader compile error (naga): ");
    EXPECT_NE(result.err.find("specaa.wgsl:120: "), std::string::npos) << result.err;
}

TEST(WgslBadInput, TypeErrorInTheFragmentFileNamesThatFile)
{
    const auto root = copyOfWgsl("wgsl-fragment-error");
    std::string text = readFile(root / "wgsl" / "specaa_fragment.wgsl");
    const std::string from = "dpdyFine(normalWS), sigma2, kappa);";
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "dpdyFine(normalWS), sigma2, vec2f(kappa));");
    std::ofstream(root / "wgsl" / "specaa_fragment.wgsl") << text;
    const auto result = runSpecaa("conform --language wgsl --precision fp32 --no-preserve --count 0 --shader-root " + root.string());
    expectOneLineError(result, "shader compile error (naga): ");
    EXPECT_NE(result.err.find("specaa_fragment.wgsl:"), std::string::npos) << result.err;
}

TEST(WgslBadInput, MissingFileAndRelaxedPrecision)
{
    expectOneLineError(runSpecaa("conform --language wgsl --shader-root /nonexistent/specaa"),
                       "shader header not found: /nonexistent/specaa/wgsl/specaa.wgsl");
    expectOneLineError(runSpecaa("conform --language wgsl --precision relaxed --count 16"), "WGSL has no relaxed precision");
}

} // namespace
