// Adoption (issue 10): the derivative defaults per target, and errors that say what to do. Each
// misuse test checks the words of the message, not only that compilation fails.
#include "common/process.hpp"
#include "conform/fragment_check.hpp"
#include "gpu/compiler.hpp"
#include "gpu/recipe.hpp"
#include "gpu/spirv.hpp"
#include "common/error.hpp"
#include "specaa/model.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using specaa::Language;
using specaa::ShaderSource;
using specaa::Stage;

const std::filesystem::path kRoot = SPECAA_SOURCE_DIR;

ShaderSource makeSource(Language language, Stage stage, const std::string& text, bool half = false)
{
    ShaderSource source;
    source.language = language;
    source.stage = stage;
    source.text = text;
    source.name = "targets-test";
    source.includeDirs = {kRoot / specaa::languageName(language)};
    source.enable16BitTypes = half;
    return source;
}

std::vector<std::uint32_t> compile(Language language, Stage stage, const std::string& text, bool half = false)
{
    return specaa::compileToSpirv(makeSource(language, stage, text, half));
}

// The message compileToSpirv throws, or "" when the shader compiled.
std::string compileError(Language language, Stage stage, const std::string& text, bool half = false)
{
    try {
        (void)compile(language, stage, text, half);
    } catch (const specaa::Error& error) {
        return error.what();
    }
    return "";
}

// OpCapability DerivativeControl (17, operand 51): present exactly when fine derivatives are used.
bool usesFineDerivatives(const std::vector<std::uint32_t>& spirv)
{
    for (std::size_t at = 5; at < spirv.size(); at += spirv[at] >> 16) {
        if ((spirv[at] & 0xffffU) == 17 && spirv[at + 1] == 51) return true;
    }
    return false;
}

const std::string kGlslFragmentBody = "#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                                      "layout(location = 0) in vec3 normalWS;\nlayout(location = 0) out vec4 colour;\n"
                                      "void main() { colour = vec4(specaaFilterIsotropicFragment(0.25, normalWS)); }\n";
const std::string kHlslFragment =
    "#include \"specaa_fragment.hlsl\"\n"
    "float4 main(float3 normalWS : NORMAL) : SV_Target { return specaaFilterIsotropicFragment(0.25, normalWS).xxxx; }\n";

TEST(Targets, DesktopGlsl450DefaultsToFineDerivatives)
{
    EXPECT_TRUE(usesFineDerivatives(compile(Language::Glsl, Stage::Fragment, "#version 450\n" + kGlslFragmentBody)));
}

TEST(Targets, GlslEs310DefaultsToPlainDerivatives)
{
    // GLSL ES has no dFdxFine: the default must fall back, or this does not compile at all.
    const auto spirv = compile(Language::Glsl, Stage::Fragment, "#version 310 es\nprecision highp float;\n" + kGlslFragmentBody);
    EXPECT_FALSE(usesFineDerivatives(spirv));
}

TEST(Targets, PlainDerivativesOptionDropsFineDerivatives)
{
    // For SPIR-V that SPIRV-Cross will turn into GLSL ES or MSL.
    EXPECT_FALSE(
        usesFineDerivatives(compile(Language::Glsl, Stage::Fragment, "#version 450\n#define SPECAA_PLAIN_DERIVATIVES 1\n" + kGlslFragmentBody)));
    EXPECT_TRUE(usesFineDerivatives(compile(Language::Hlsl, Stage::Fragment, kHlslFragment)));
    EXPECT_FALSE(usesFineDerivatives(compile(Language::Hlsl, Stage::Fragment, "#define SPECAA_PLAIN_DERIVATIVES 1\n" + kHlslFragment)));
}

TEST(Targets, OverriddenDerivativesAreUsed)
{
    const std::string text =
        "#version 450\n#define SPECAA_DDX(value) dFdxCoarse(value)\n#define SPECAA_DDY(value) dFdyCoarse(value)\n" + kGlslFragmentBody;
    EXPECT_TRUE(usesFineDerivatives(compile(Language::Glsl, Stage::Fragment, text))); // Coarse is DerivativeControl too
    const std::string plain = "#version 450\n#define SPECAA_DDX(value) dFdx(value)\n#define SPECAA_DDY(value) dFdy(value)\n" + kGlslFragmentBody;
    EXPECT_FALSE(usesFineDerivatives(compile(Language::Glsl, Stage::Fragment, plain)));
}

TEST(Targets, OpenGlProfilesWithoutSpirvCompile)
{
    // GLSL ES 300 (WebGL 2), ES 310 and 320, desktop 330 and 410 (macOS OpenGL 4.1) as an OpenGL
    // driver parses them: the core and the fragment forms, each with the plain-derivative default.
    for (const std::string version : {"300 es", "310 es", "320 es", "330", "410"}) {
        const bool es = version.find("es") != std::string::npos;
        const std::string text = "#version " + version + "\n" + (es ? "precision highp float;\n" : "") +
                                 "#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                                 "in vec3 normalWS;\nout vec4 colour;\n"
                                 "void main() { colour = vec4(specaaFilterIsotropicFragment(0.25, normalWS), "
                                 "specaaFilterAnisotropicFragment(vec2(0.1, 0.2), normalize(normalWS))[0][0], "
                                 "specaaFilterIsotropic(0.25, vec3(0.1), vec3(0.2)), 1.0); }\n";
        EXPECT_NO_THROW(specaa::checkGlslForOpenGl(makeSource(Language::Glsl, Stage::Fragment, text))) << version;
        // The checker is the driver's strictness, not a rubber stamp: fine derivatives are refused
        // where the profile has none (the old default).
        const std::string fine = "#define SPECAA_DDX(value) dFdxFine(value)\n#define SPECAA_DDY(value) dFdyFine(value)\n";
        const std::string forcedFine = text.substr(0, text.find('\n') + 1) + fine + text.substr(text.find('\n') + 1);
        EXPECT_THROW(specaa::checkGlslForOpenGl(makeSource(Language::Glsl, Stage::Fragment, forcedFine)), specaa::Error) << version;
    }
}

TEST(Targets, GlslFloat16WithoutTheShadersExtensionCompiles)
{
    // The header enables GL_EXT_shader_explicit_arithmetic_types_float16 itself (it used to fail
    // with a bare "syntax error, unexpected IDENTIFIER" in the body).
    EXPECT_FALSE(compile(Language::Glsl, Stage::Compute,
                         "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
                         "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.glsl\"\n"
                         "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\n"
                         "void main() { v[0] = float(specaaFilterIsotropic(float16_t(v[1]), f16vec3(v[2]), f16vec3(v[3]))); }\n")
                     .empty());
}

TEST(Targets, HlslFloat16WithoutHalfTypesSaysWhatToDo)
{
    const std::string message = compileError(Language::Hlsl, Stage::Compute,
                                             "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.hlsl\"\n[numthreads(1, 1, 1)] void main() {}\n");
    EXPECT_NE(message.find("SPECAA_ENABLE_FLOAT16_needs_16bit_types_compile_with_enable_16bit_types"), std::string::npos) << message;
    EXPECT_NE(message.find("specaa.hlsl"), std::string::npos) << message; // the first error, not one of the collisions after it
    // With real 16-bit types the probe pair is two distinct overloads.
    EXPECT_EQ(compileError(Language::Hlsl, Stage::Compute,
                           "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.hlsl\"\n[numthreads(1, 1, 1)] void main() {}\n", true),
              "");
}

TEST(Targets, IncludingTheBodyDirectlySaysWhatToInclude)
{
    const std::string glsl = compileError(Language::Glsl, Stage::Compute,
                                          "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
                                          "#include \"../include/specaa/shader/specaa_body.h\"\n"
                                          "layout(local_size_x = 1) in;\nvoid main() {}\n");
    EXPECT_NE(glsl.find("do not include specaa_body.h directly: include specaa.glsl"), std::string::npos) << glsl;
    const std::string hlsl =
        compileError(Language::Hlsl, Stage::Compute, "#include \"../include/specaa/shader/specaa_body.h\"\n[numthreads(1, 1, 1)] void main() {}\n");
    EXPECT_NE(hlsl.find("do not include specaa_body.h directly: include specaa.glsl / specaa.hlsl"), std::string::npos) << hlsl;
    const std::string fragment = compileError(
        Language::Hlsl, Stage::Fragment, "#include \"../include/specaa/shader/specaa_fragment_body.h\"\nfloat4 main() : SV_Target { return 0; }\n");
    EXPECT_NE(fragment.find("do not include specaa_fragment_body.h directly"), std::string::npos) << fragment;
}

TEST(Targets, GlslFragmentFormsInComputeNameTheMissingDerivatives)
{
    // GLSL has no macro naming the stage; glslang's message names the derivative and the extension
    // a compute shader would need, which the fragment header's banner explains.
    const std::string message = compileError(Language::Glsl, Stage::Compute,
                                             "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                                             "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\n"
                                             "void main() { v[0] = specaaFilterIsotropicFragment(v[1], vec3(v[2])); }\n");
    EXPECT_NE(message.find("dFdxFine"), std::string::npos) << message;
    EXPECT_NE(message.find("compute_shader_derivatives"), std::string::npos) << message;
    EXPECT_NE(message.find("specaa_fragment_body.h"), std::string::npos) << message;
}

const std::string kFloat16Fragment = "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
                                     "#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n"
                                     "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.glsl\"\n"
                                     "layout(location = 0) in vec3 normalWS;\nlayout(location = 0) out vec4 colour;\n";

TEST(Targets, Float16DerivativesAreInvalidAndTheFp32RouteWorks)
{
    // Vulkan's derivative instructions take 32-bit floats only: dFdxFine(f16vec3) gives SPIR-V
    // that the validator rejects. docs/filters.md shows the route that works: differentiate in
    // fp32, then convert.
    const std::string wrong = kFloat16Fragment + "void main() { f16vec3 n = f16vec3(normalWS);\n"
                                                 "colour = vec4(float(specaaFilterIsotropic(float16_t(0.25), dFdxFine(n), dFdyFine(n)))); }\n";
    const std::string message = compileError(Language::Glsl, Stage::Fragment, wrong);
    EXPECT_NE(message.find("SPIR-V generation failed"), std::string::npos) << message;
    EXPECT_NE(message.find("width must be 32 bits"), std::string::npos) << message;
    const std::string right = kFloat16Fragment + "void main() { f16vec3 n = f16vec3(normalWS);\n"
                                                 "f16vec3 deltaU = f16vec3(dFdxFine(vec3(n))), deltaV = f16vec3(dFdyFine(vec3(n)));\n"
                                                 "colour = vec4(float(specaaFilterIsotropic(float16_t(0.25), deltaU, deltaV))); }\n";
    EXPECT_EQ(compileError(Language::Glsl, Stage::Fragment, right), "");
}

TEST(Targets, DocumentedFloat16DerivativeRouteCompiles)
{
    std::ifstream file(kRoot / "docs" / "adoption.md");
    std::stringstream markdown;
    markdown << file.rdbuf();
    const std::string text = markdown.str();
    std::smatch match;
    ASSERT_TRUE(std::regex_search(text, match, std::regex(R"(<!-- snippet: glsl fp16-derivatives -->\s*```glsl\n([\s\S]*?)```)")));
    const std::string shader = kFloat16Fragment + "void main() {\n" + match[1].str() + "colour = vec4(float(alpha2)); }\n";
    EXPECT_EQ(compileError(Language::Glsl, Stage::Fragment, shader), "") << shader;
}

TEST(Targets, DocumentedClosestHitShaderCompiles)
{
    std::ifstream file(kRoot / "docs" / "adoption.md");
    std::stringstream markdown;
    markdown << file.rdbuf();
    const std::string text = markdown.str();
    std::smatch match;
    ASSERT_TRUE(std::regex_search(text, match, std::regex(R"(<!-- snippet: glsl closest-hit -->\s*```glsl\n([\s\S]*?)```)")));
    EXPECT_FALSE(compile(Language::Glsl, Stage::ClosestHit, match[1].str()).empty());
    // The same in HLSL: the helpers have the same names there.
    EXPECT_EQ(compileError(Language::Hlsl, Stage::Compute,
                           "#include \"specaa.hlsl\"\nRWStructuredBuffer<float> v;\n[numthreads(1, 1, 1)] void main() {\n"
                           "float3 d = normalize(float3(v[0], v[1], -1.0)), n = float3(0.0, 0.0, 1.0);\n"
                           "float3 u = specaaRayConeSurfaceDelta(float3(1.0, 0.0, 0.0), d, n, v[2], v[3]);\n"
                           "float3 w = specaaRayDifferentialSurfaceDelta(float3(0.0, v[4], 0.0), d, n);\n"
                           "v[5] = specaaFilterIsotropic(0.25, specaaRayNormalDelta(u, n, v[6]), specaaRayNormalDelta(w, n, v[6])); }\n"),
              "");
}

std::string adoptionSnippet(const std::string& marker, const std::string& language)
{
    std::ifstream file(kRoot / "docs" / "adoption.md");
    std::stringstream markdown;
    markdown << file.rdbuf();
    const std::string text = markdown.str();
    std::smatch match;
    const std::regex snippet("<!-- snippet: " + marker + " -->\\s*```" + language + "\\n([\\s\\S]*?)```");
    EXPECT_TRUE(std::regex_search(text, match, snippet)) << marker;
    return match.size() > 1 ? match[1].str() : std::string();
}

TEST(Targets, DocumentedComputeShadersCompile)
{
    // The G-buffer pass of docs/adoption.md, GLSL through glslang, HLSL through glslang and Slang.
    EXPECT_EQ(compileError(Language::Glsl, Stage::Compute, adoptionSnippet("glsl compute", "glsl")), "");
    const std::string hlsl = adoptionSnippet("hlsl compute", "hlsl");
    EXPECT_EQ(compileError(Language::Hlsl, Stage::Compute, hlsl), "");
    ShaderSource slang = makeSource(Language::Hlsl, Stage::Compute, hlsl);
    slang.compiler = specaa::Compiler::Slang;
    EXPECT_FALSE(specaa::compileToSpirv(slang).empty());
}

// Counts instructions of `opcode` whose first operand is `operand` (any operand when ~0U).
int countOf(const std::vector<std::uint32_t>& spirv, std::uint32_t opcode, std::uint32_t operand = ~0U)
{
    int count = 0;
    for (std::size_t at = 5; at < spirv.size(); at += spirv[at] >> 16) {
        if ((spirv[at] & 0xffffU) == opcode && (operand == ~0U || spirv[at + 1] == operand)) ++count;
    }
    return count;
}

const std::string kComputeDerivativeMain = "layout(std430, binding = 0) buffer B { float v[]; };\n"
                                           "void main() { uvec2 p = specaaQuadTilePixel(gl_LocalInvocationIndex);\n"
                                           "vec3 n = normalize(vec3(v[p.x], v[p.y], 1.0));\n"
                                           "v[gl_LocalInvocationIndex] = specaaFilterIsotropicCompute(v[0], n, uint(v[1])); }\n";

TEST(Targets, ComputeDerivativePathCompilesAndValidates)
{
    // SPECAA_COMPUTE_DERIVATIVES with GL_NV_compute_shader_derivatives: fine derivatives in a
    // compute shader whose derivative groups are linear quads; glslang validates the SPIR-V.
    // Compiled only: lavapipe has no VK_NV/KHR_compute_shader_derivatives to run it on.
    const std::string prefix = "#version 450\n#extension GL_GOOGLE_include_directive : require\n";
    const auto derivatives = compile(Language::Glsl, Stage::Compute,
                                     prefix +
                                         "#extension GL_NV_compute_shader_derivatives : require\n"
                                         "#define SPECAA_COMPUTE_DERIVATIVES 1\n#include \"specaa_compute.glsl\"\n"
                                         "layout(local_size_x = 64) in;\nlayout(derivative_group_linearNV) in;\n" +
                                         kComputeDerivativeMain);
    EXPECT_EQ(countOf(derivatives, 17, 5350), 1); // OpCapability ComputeDerivativeGroupLinearNV
    EXPECT_GT(countOf(derivatives, 210), 0);      // OpDPdxFine
    EXPECT_GT(countOf(derivatives, 211), 0);      // OpDPdyFine
    // The default path differences with quad swaps only.
    const auto swaps = compile(Language::Glsl, Stage::Compute,
                               prefix + "#include \"specaa_compute.glsl\"\nlayout(local_size_x = 64) in;\n" + kComputeDerivativeMain);
    EXPECT_EQ(countOf(swaps, 210) + countOf(swaps, 211), 0);
    EXPECT_GT(countOf(swaps, 366), 0); // OpGroupNonUniformQuadSwap
    // The option without the extension: glslang names the extension the derivative needs.
    const std::string message = compileError(Language::Glsl, Stage::Compute,
                                             prefix +
                                                 "#define SPECAA_COMPUTE_DERIVATIVES 1\n#include \"specaa_compute.glsl\"\n"
                                                 "layout(local_size_x = 64) in;\n" +
                                                 kComputeDerivativeMain);
    EXPECT_NE(message.find("compute_shader_derivatives"), std::string::npos) << message;
}

} // namespace

namespace {

std::string readText(const std::filesystem::path& path)
{
    std::ifstream file(path, std::ios::binary);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
}

const std::string kWebMain = "in vec3 normalWS;\nout vec4 colour;\n"
                             "void main() { colour = vec4(specaaFilterIsotropicFragment(0.25, normalWS), "
                             "specaaFilterAnisotropicStableFragment(vec2(0.1, 0.2), normalize(normalWS))[0], 1.0); }\n";

// The names of the specaa functions a shader file defines (a declaration at the start of a line).
std::set<std::string> definedNames(const std::string& text)
{
    const std::regex declaration(R"(\n[A-Za-z0-9_]+ (specaa[A-Za-z0-9]*)\()");
    std::set<std::string> names;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), declaration); it != std::sregex_iterator(); ++it) names.insert((*it)[1]);
    return names;
}

// Each function definition of a web-size file, from its signature line to its closing brace.
std::vector<std::string> definitions(const std::string& text)
{
    std::vector<std::string> out;
    const std::regex start(R"(\n[A-Za-z0-9_]+ specaa[A-Za-z0-9]*\([^\n]*\{\n)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), start); it != std::sregex_iterator(); ++it) {
        const std::size_t begin = static_cast<std::size_t>(it->position()) + 1;
        const std::size_t end = text.find("\n}\n", begin);
        if (end != std::string::npos) out.push_back(text.substr(begin, end + 2 - begin));
    }
    return out;
}

// The functions docs/adoption.md says the paste leaves out: the backquoted names of its
// "The paste leaves out" paragraph.
std::set<std::string> documentedLeftOut()
{
    const std::string docs = readText(kRoot / "docs" / "adoption.md");
    const std::size_t begin = docs.find("The paste leaves out");
    if (begin == std::string::npos) return {};
    const std::string paragraph = docs.substr(begin, docs.find("\n\n", begin) - begin);
    std::set<std::string> names;
    const std::regex name("`(specaa[A-Za-z0-9]*)`");
    for (auto it = std::sregex_iterator(paragraph.begin(), paragraph.end(), name); it != std::sregex_iterator(); ++it) names.insert((*it)[1]);
    return names;
}

TEST(Targets, WebPasteHoldsTheDocumentedFunctions)
{
    // What the paste leaves out is documented, and the conformance run's fragment pass skips
    // exactly its missing fragment forms (tests/CMakeLists.txt: SPECAA_WEB_PASTE_SKIPPED_FORMS).
    const std::set<std::string> leftOut = documentedLeftOut();
    ASSERT_GT(leftOut.size(), 10U);
    std::set<std::string> leftOutForms, skipped;
    for (const std::string& name : leftOut) {
        if (name.size() > 8 && name.compare(name.size() - 8, 8, "Fragment") == 0) leftOutForms.insert(name);
    }
    std::istringstream list(SPECAA_WEB_PASTE_SKIPPED_FORMS);
    for (std::string name; std::getline(list, name, ',');) skipped.insert(name);
    EXPECT_EQ(skipped, leftOutForms);
    for (const std::string language : {"glsl", "hlsl"}) {
        const std::string paste = readText(kRoot / "single" / "web" / language / ("specaa_fragment." + language));
        const std::string core = readText(kRoot / "single" / "web" / language / ("specaa." + language));
        ASSERT_FALSE(paste.empty() || core.empty()) << language;
        for (const std::string& name : leftOut) EXPECT_EQ(definedNames(paste).count(name), 0U) << language << ": " << name;
        // The conformance run checks the core functions through web/*/specaa.*: the paste's are
        // the same text, definition for definition (it only leaves some out).
        // The core part ends where the fragment part's derivative macros begin.
        const std::size_t fragmentPart = paste.find("#if defined(SPECAA_DDX) != defined(SPECAA_DDY)");
        ASSERT_NE(fragmentPart, std::string::npos) << language;
        const std::vector<std::string> coreDefinitions = definitions(core);
        const std::vector<std::string> pasteCore = definitions(paste.substr(0, fragmentPart));
        for (const std::string& definition : pasteCore) {
            EXPECT_TRUE(std::find(coreDefinitions.begin(), coreDefinitions.end(), definition) != coreDefinitions.end())
                << language << ": " << definition.substr(0, definition.find('\n'));
        }
        EXPECT_GT(pasteCore.size(), 20U) << language;
    }
}

TEST(Targets, WebPasteCompilesAsGlslEs300AfterThePrecisionLine)
{
    // The web-size copy pasted as its first lines say: after `#version 300 es` and the precision
    // line, in highp and in mediump (WebGL 2 as a driver parses it; no include directive).
    const std::string paste = readText(kRoot / "single" / "web" / "glsl" / "specaa_fragment.glsl");
    ASSERT_FALSE(paste.empty());
    for (const std::string precision : {"highp", "mediump"}) {
        const std::string text = "#version 300 es\nprecision " + precision + " float;\n" + paste + kWebMain;
        EXPECT_NO_THROW(specaa::checkGlslForOpenGl(makeSource(Language::Glsl, Stage::Fragment, text))) << precision;
    }
    // Pasted before the precision line, ES stops at the paste's first float: the error its first
    // lines quote.
    const std::string early = "#version 300 es\n" + paste + "precision highp float;\n" + kWebMain;
    try {
        specaa::checkGlslForOpenGl(makeSource(Language::Glsl, Stage::Fragment, early));
        ADD_FAILURE() << "the paste before the precision line compiled";
    } catch (const specaa::Error& error) {
        EXPECT_NE(std::string(error.what()).find("type requires declaration of default precision qualifier"), std::string::npos) << error.what();
    }
    const std::string firstLines = paste.substr(0, paste.find("#if"));
    EXPECT_NE(firstLines.find("PASTE after `#version 300 es` and `precision highp float;`"), std::string::npos) << firstLines;
    EXPECT_NE(firstLines.find("type requires"), std::string::npos) << firstLines;
}

TEST(Targets, WebPasteHoldsTheFp32FormsOnly)
{
    for (const std::string language : {"glsl", "hlsl"}) {
        for (const std::string header : {"specaa", "specaa_fragment", "specaa_compute"}) {
            const auto name = header + "." + language;
            const std::string web = readText(kRoot / "single" / "web" / language / name);
            const std::string full = readText(kRoot / "single" / language / name);
            ASSERT_FALSE(web.empty()) << name;
            // The banner names the options it refuses; the code below it has no fp16 type and none
            // of HLSL's per-precision building blocks (it calls the intrinsics).
            std::string code;
            std::istringstream lines(web.substr(web.find("#endif")));
            for (std::string line; std::getline(lines, line);) code += line.substr(0, line.find("//")) + "\n";
            std::smatch found;
            EXPECT_FALSE(std::regex_search(code, found, std::regex(R"(\b(float16_t|f16vec[234]|f16mat2|half[234]?(x2)?|min16float[234]?)\b)")))
                << name << ": " << found.str();
            EXPECT_FALSE(std::regex_search(code, found, std::regex(R"(\bspecaaImpl(Min|Max|Abs|Saturate|Dot|Normalize)\b)")))
                << name << ": " << found.str();
            // Every function of the full copy is in the web-size copy, building blocks aside, but for
            // what the paste leaves out: exactly the functions docs/adoption.md lists.
            std::set<std::string> fullNames = definedNames(full), webNames = definedNames(web);
            for (const char* impl :
                 {"specaaImplMin", "specaaImplMax", "specaaImplAbs", "specaaImplSaturate", "specaaImplDot", "specaaImplNormalize"}) {
                fullNames.erase(impl);
            }
            if (header == "specaa_fragment") {
                for (const std::string& leftOut : documentedLeftOut()) EXPECT_EQ(fullNames.erase(leftOut), 1U) << name << ": " << leftOut;
            }
            EXPECT_GT(webNames.size(), 30U) << name;
            EXPECT_EQ(webNames, fullNames) << name;
            EXPECT_LT(web.size() * 2, full.size()) << name; // one precision of two, and fewer comments
        }
    }
}

TEST(Targets, WebPasteSizeIsTheOneTheDocsState)
{
    // docs/adoption.md states the pastes' sizes in bytes; they must be the committed files'.
    const std::string docs = readText(kRoot / "docs" / "adoption.md");
    for (const std::string language : {"glsl", "hlsl"}) {
        std::smatch match;
        ASSERT_TRUE(std::regex_search(docs, match, std::regex("`single/web/" + language + "/specaa_fragment\\." + language + "` \\(([0-9,]+) bytes")))
            << language;
        std::string digits = match[1].str();
        digits.erase(std::remove(digits.begin(), digits.end(), ','), digits.end());
        EXPECT_EQ(std::stoul(digits), std::filesystem::file_size(kRoot / "single" / "web" / language / ("specaa_fragment." + language))) << language;
    }
}

TEST(Targets, WebPasteFitsTwentyKilobytes)
{
    // The WebGL paste's budget: at most 20 KB (20,480 bytes), contracts included.
    EXPECT_LE(std::filesystem::file_size(kRoot / "single" / "web" / "glsl" / "specaa_fragment.glsl"), 20480U);
}

TEST(Targets, DocumentedForwardRendererShadersCompile)
{
    // docs/adoption.md's forward renderer (N lights, image-based lighting, alpha test) and clear
    // coat: GLSL through glslang, HLSL through glslang, and through Slang to SPIR-V, Metal and WGSL.
    for (const std::string example : {"forward", "clear-coat"}) {
        const std::string glsl = adoptionSnippet("glsl " + example, "glsl");
        const std::string hlsl = adoptionSnippet("hlsl " + example, "hlsl");
        EXPECT_EQ(compileError(Language::Glsl, Stage::Fragment, glsl), "") << example;
        EXPECT_EQ(compileError(Language::Hlsl, Stage::Fragment, hlsl), "") << example;
        ShaderSource slang = makeSource(Language::Hlsl, Stage::Fragment, hlsl);
        slang.compiler = specaa::Compiler::Slang;
        EXPECT_FALSE(specaa::compileToSpirv(slang).empty()) << example;
        EXPECT_FALSE(specaa::compileHlslWithSlangToText(slang, specaa::SlangTextTarget::Metal).empty()) << example;
        const std::string wgsl = specaa::compileHlslWithSlangToText(slang, specaa::SlangTextTarget::Wgsl);
        EXPECT_FALSE(wgsl.empty()) << example;
        // naga (wgpu-native's, the WGSL compiler of specaa conform) validates it.
        ShaderSource generated = makeSource(Language::Wgsl, Stage::Fragment, wgsl);
        EXPECT_NO_THROW(specaa::checkWgslWithNaga(generated)) << example << ":\n" << wgsl;
        // The rule the text gives: every filter and every implicit-derivative fetch comes before
        // the data-dependent exit.
        for (const std::string* text : {&glsl, &hlsl}) {
            const std::size_t exit = text->find("discard;");
            if (exit == std::string::npos) continue;
            for (const std::string call : {"Fragment(", "texture(", ".Sample("}) {
                const std::size_t last = text->rfind(call);
                if (last != std::string::npos) {
                    EXPECT_LT(last, exit) << example << ": " << call;
                }
            }
        }
    }
    // The forward example has one, and it is where the rule matters.
    EXPECT_NE(adoptionSnippet("glsl forward", "glsl").find("discard;"), std::string::npos);
}

TEST(Targets, ConventionsPageNamesRealHelpersAndItsNumbersHold)
{
    const std::string page = readText(kRoot / "docs" / "conventions.md");
    const std::string header = readText(kRoot / "single" / "glsl" / "specaa_fragment.glsl");
    ASSERT_FALSE(page.empty());
    // Every helper the page tells you to call exists.
    const std::regex helper(R"(\bspecaa[A-Z][A-Za-z0-9]*(?![A-Za-z0-9*]))"); // not a family such as specaaGgxMatrix*
    int helpers = 0;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), helper); it != std::sregex_iterator(); ++it, ++helpers) {
        EXPECT_NE(header.find(" " + it->str() + "("), std::string::npos) << it->str();
    }
    EXPECT_GE(helpers, 8);
    // The alpha-domain table: each row recomputed, the right-hand column through the model's tail of
    // the isotropic filter (kappa = 0.18, so no clamp below it). Printed to at least 3 significant
    // digits, r' to 3 decimals: a relative 5e-3 plus 5e-4 absolute covers the rounding and no more.
    const std::regex row(R"(\n\| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \|)");
    int rows = 0;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), row); it != std::sregex_iterator(); ++it, ++rows) {
        std::vector<double> v;
        for (int i = 1; i <= 8; ++i) v.push_back(std::stod((*it)[i].str()));
        const double r = v[0], k = v[2];
        const double onAlpha = std::pow(std::min(1.0, r * r + k), 2.0);
        const double onAlpha2 = specaa::model::addClampedKernel(specaa::model::alpha2FromPerceptualRoughness(r), k, 0.18);
        const double computed[] = {r, std::pow(r, 4.0), k, onAlpha, onAlpha2, onAlpha / onAlpha2, std::pow(onAlpha, 0.25), std::pow(onAlpha2, 0.25)};
        for (int i = 0; i < 8; ++i) EXPECT_NEAR(v[i], computed[i], 5e-3 * computed[i] + 5e-4) << (*it)[0].str() << " column " << i + 1;
        // The crossover the text states: the alpha-domain kernel filters less exactly below alpha = (1 - k) / 2.
        EXPECT_EQ(onAlpha < onAlpha2, r * r < (1.0 - k) / 2.0) << (*it)[0].str();
    }
    EXPECT_EQ(rows, 15);
}

} // namespace

namespace {

// Issue: replacing dFdyFine by dFdyCoarse in the fragment forms passed conform on lavapipe, which
// computes both alike, and the DerivativeControl capability covers both. The fragment pass's shader
// (every fragment form) must hold fine derivative instructions only, in each language that
// promises fine derivatives: GLSL 450, HLSL and WGSL. A GLSL ES profile has plain ones only.
specaa::spirv::DerivativeCounts fragmentPassDerivatives(const std::filesystem::path& root, Language language)
{
    const specaa::CompileRecipe recipe{specaa::ShaderTree(root, {language}), specaa::Compiler::Glslang, false};
    ShaderSource source{language, Stage::Fragment, specaa::fragmentPassSource(language), "fragment-pass", {}};
    return specaa::spirv::countDerivatives(recipe.compile(source));
}

TEST(Targets, FragmentFormsCompileToFineDerivativesOnly)
{
    for (Language language : {Language::Glsl, Language::Hlsl, Language::Wgsl}) {
        const auto counts = fragmentPassDerivatives(kRoot, language);
        EXPECT_GT(counts.fine, 0) << specaa::languageName(language);
        EXPECT_EQ(counts.coarse, 0) << specaa::languageName(language);
        EXPECT_EQ(counts.plain, 0) << specaa::languageName(language);
    }
    const auto es =
        specaa::spirv::countDerivatives(compile(Language::Glsl, Stage::Fragment, "#version 310 es\nprecision highp float;\n" + kGlslFragmentBody));
    EXPECT_GT(es.plain, 0);
    EXPECT_EQ(es.fine + es.coarse, 0);
    // The planted bug: one coarse call in the GLSL forms is counted.
    const auto copy = specaa::test::copyOfHeaders("targets-coarse-derivative");
    const auto header = copy / "glsl" / "specaa_fragment.glsl";
    std::string text = specaa::test::readFile(header);
    const std::string fine = "#define SPECAA_DDY(value) dFdyFine(value)";
    const std::size_t at = text.find(fine);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, fine.size(), "#define SPECAA_DDY(value) dFdyCoarse(value)");
    std::ofstream(header) << text;
    EXPECT_GT(fragmentPassDerivatives(copy, Language::Glsl).coarse, 0);
}

} // namespace
