// Each public header compiles on its own, in its language, with and without fp16; GLSL and HLSL
// declare the same public functions; the harness's registry covers what the headers declare.
#include "gpu/compiler.hpp"
#include "conform/conform.hpp"
#include "gpu/float_controls.hpp"
#include "common/error.hpp"
#include "conform/fragment_check.hpp"
#include "conform/quad_check.hpp"
#include "catalogue/functions.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace {

using specaa::Language;
using specaa::ShaderSource;
using specaa::Stage;

const std::filesystem::path kRoot = SPECAA_SOURCE_DIR;

std::vector<std::uint32_t> compile(Language language, Stage stage, const std::string& text, bool half = false)
{
    ShaderSource source;
    source.language = language;
    source.stage = stage;
    source.text = text;
    source.name = "header-test";
    source.includeDirs = {kRoot / specaa::languageName(language)};
    source.enable16BitTypes = half;
    return specaa::compileToSpirv(source);
}

TEST(Headers, GlslCoreCompilesAloneInCompute)
{
    EXPECT_FALSE(compile(Language::Glsl, Stage::Compute,
                         "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa.glsl\"\n"
                         "layout(local_size_x = 1) in;\nvoid main() {}\n")
                     .empty());
}

TEST(Headers, GlslCoreCompilesWithFloat16Overloads)
{
    EXPECT_FALSE(compile(Language::Glsl, Stage::Compute,
                         "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
                         "#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n"
                         "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.glsl\"\n"
                         "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\n"
                         "void main() { v[0] = float(specaaFilterIsotropic(float16_t(v[1]), f16vec3(v[2]), f16vec3(v[3]))); }\n")
                     .empty());
}

TEST(Headers, GlslFragmentCompilesAlone)
{
    EXPECT_FALSE(compile(Language::Glsl, Stage::Fragment,
                         "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                         "void main() {}\n")
                     .empty());
}

TEST(Headers, HlslCoreCompilesAloneInCompute)
{
    EXPECT_FALSE(compile(Language::Hlsl, Stage::Compute, "#include \"specaa.hlsl\"\n[numthreads(1, 1, 1)] void main() {}\n").empty());
}

TEST(Headers, HlslCoreCompilesWithHalfOverloads)
{
    EXPECT_FALSE(compile(Language::Hlsl, Stage::Compute,
                         "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.hlsl\"\nRWStructuredBuffer<float> v;\n"
                         "[numthreads(1, 1, 1)] void main() { v[0] = float(specaaFilterIsotropic(half(v[1]), half3(v[2], v[2], v[2]), "
                         "half3(v[3], v[3], v[3]))) + specaaFilterIsotropic(v[1], float3(v[2], v[2], v[2]), float3(v[3], v[3], v[3])); }\n",
                         true)
                     .empty());
}

TEST(Headers, HlslCoreCompilesOverMin16float)
{
    EXPECT_FALSE(compile(Language::Hlsl, Stage::Compute,
                         "#define SPECAA_HLSL_MIN16FLOAT 1\n#include \"specaa.hlsl\"\nRWStructuredBuffer<float> v;\n"
                         "[numthreads(1, 1, 1)] void main() { min16float3 n = min16float3(v[2], v[2], v[2]);\n"
                         "v[0] = specaaFilterIsotropic((min16float)v[1], n, n); }\n")
                     .empty());
}

TEST(Headers, HlslFragmentCompilesAlone)
{
    EXPECT_FALSE(
        compile(Language::Hlsl, Stage::Fragment, "#include \"specaa_fragment.hlsl\"\nfloat4 main(float4 p : SV_Position) : SV_Target { return p; }\n")
            .empty());
}

TEST(Headers, FragmentFormsRefuseToCompileInCompute)
{
    // Derivatives do not exist in compute here: the fragment header must not be mistaken for core.
    EXPECT_THROW((void)compile(Language::Glsl, Stage::Compute,
                               "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                               "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\n"
                               "void main() { v[0] = specaaFilterIsotropicFragment(v[1], vec3(v[2])); }\n"),
                 specaa::Error);
}

// Counts instructions with `opcode` whose word `operandIndex` equals `operand`.
int countInstructions(const std::vector<std::uint32_t>& spirv, std::uint32_t opcode, std::size_t operandIndex, std::uint32_t operand)
{
    int count = 0;
    for (std::size_t at = 5; at < spirv.size(); at += spirv[at] >> 16) {
        if ((spirv[at] & 0xffffU) == opcode && (spirv[at] >> 16) > operandIndex && spirv[at + operandIndex] == operand) ++count;
    }
    return count;
}

TEST(Headers, WrapperPatchesAddFloatControlsAndNoContraction)
{
    const specaa::FunctionSpec* spec = specaa::findFunction("specaaFilterIsotropic");
    ASSERT_NE(spec, nullptr);
    specaa::CompileRecipe options{specaa::ShaderTree({}, {Language::Glsl, Language::Hlsl})};
    const auto plain = specaa::compileComputeWrapper(*spec, Language::Glsl, specaa::Precision::Fp16, options, false);
    const auto preserve = specaa::compileComputeWrapper(*spec, Language::Glsl, specaa::Precision::Fp16, options, true);
    options.precise = true;
    const auto precise = specaa::compileComputeWrapper(*spec, Language::Hlsl, specaa::Precision::Fp32, options, false);
    EXPECT_EQ(countInstructions(plain, 17, 1, 4466), 0); // OpCapability SignedZeroInfNanPreserve
    EXPECT_EQ(countInstructions(preserve, 17, 1, 4466), 1);
    EXPECT_EQ(countInstructions(preserve, 16, 2, 4461), 2); // OpExecutionMode ... SignedZeroInfNanPreserve, widths 32 and 16
    EXPECT_EQ(countInstructions(plain, 71, 2, 42), 0);      // OpDecorate ... NoContraction
    // One OpDot (in the dot helper, which both products call), their sum, the product by sigma2
    // and the addition of alpha2 (min and clamp are GLSL.std.450 calls, which NoContraction does
    // not apply to).
    EXPECT_EQ(countInstructions(precise, 71, 2, 42), 4);
}

// The functions each language's fragment entry declares, read from its single-file copy (the
// entry with every include inlined, as cmake/single_file.py writes it): what a user of that
// language gets, the shared body included.
std::set<std::string> publicFunctions(Language language, const std::string& header = "specaa_fragment")
{
    static const std::filesystem::path single = [] {
        // One folder per process: ctest runs each test in a process of its own, in parallel, and a
        // shared folder was being rewritten by one while another read it (seen as 0 functions).
        const std::filesystem::path out = std::filesystem::path(SPECAA_TEST_TMP) / ("headers-single-" + std::to_string(getpid()));
        const std::string command = "python3 " + (kRoot / "cmake" / "single_file.py").string() + " " + kRoot.string() + " " + out.string();
        EXPECT_EQ(std::system(command.c_str()), 0) << command;
        return out;
    }();
    const std::string name = std::string(specaa::languageName(language));
    std::ifstream file(single / name / (header + "." + name));
    EXPECT_TRUE(file) << "no single-file copy for " << name;
    std::set<std::string> names;
    const std::regex definition(R"(^\s*[A-Za-z0-9_]+\s+(specaa[A-Za-z0-9_]*)\s*\()");
    std::string line;
    while (std::getline(file, line)) {
        std::smatch match;
        // specaaImpl*: HLSL's building blocks behind SPECAA_MIN and the like, not API.
        if (std::regex_search(line, match, definition) && match[1].str().rfind("specaaImpl", 0) != 0) names.insert(match[1]);
    }
    return names;
}

TEST(Headers, GlslAndHlslDeclareTheSameFunctions)
{
    const auto glsl = publicFunctions(Language::Glsl);
    const auto hlsl = publicFunctions(Language::Hlsl);
    EXPECT_GE(glsl.size(), 20U);
    EXPECT_EQ(glsl, hlsl);
}

TEST(Headers, EveryCoreFunctionIsInTheConformanceRegistry)
{
    std::set<std::string> registered;
    for (const auto& spec : specaa::functionRegistry()) registered.insert(spec.name);
    for (const std::string& name : publicFunctions(Language::Glsl)) {
        if (name.find("Fragment") != std::string::npos) continue; // the fragment pass covers these
        if (name == "specaaAddClampedKernel") continue;           // shared tail, covered through every isotropic filter
        if (name == "specaaAlpha2QuadraticForm") continue;        // shared by Lambda, G1, G2 and the specular term, covered there
        if (name == "specaaAlpha2Determinant") continue;          // likewise, and by D
        if (name == "specaaDifferenceOfProducts") continue;       // the matrix GGX's exact part, covered through it
        EXPECT_TRUE(registered.count(name)) << name << " is public but not checked by specaa conform";
    }
}

TEST(Headers, EveryFragmentFormIsInTheFragmentPass)
{
    std::size_t fragmentForms = 0;
    for (const std::string& name : publicFunctions(Language::Glsl)) fragmentForms += name.find("Fragment") != std::string::npos;
    EXPECT_EQ(fragmentForms, specaa::fragmentCaseCount());
}

// The compute header's own functions: what it declares beyond the core forms (which the fragment
// header declares too, with the fragment forms).
std::set<std::string> computeOnlyFunctions(Language language)
{
    std::set<std::string> names = publicFunctions(language, "specaa_compute");
    for (const std::string& name : publicFunctions(language)) names.erase(name);
    return names;
}

TEST(Headers, GlslAndHlslDeclareTheSameComputeForms)
{
    const auto glsl = computeOnlyFunctions(Language::Glsl);
    EXPECT_GE(glsl.size(), 11U); // a twin of every fragment form, and the helpers
    EXPECT_EQ(glsl, computeOnlyFunctions(Language::Hlsl));
    for (const std::string& name : glsl) EXPECT_EQ(name.find("Fragment"), std::string::npos) << name;
}

TEST(Headers, EveryComputeFormIsInTheQuadPass)
{
    // Each function of specaa_compute beyond the core is one case of the quad pass, helpers included.
    EXPECT_EQ(computeOnlyFunctions(Language::Glsl).size(), specaa::quadCaseCount());
    std::size_t twins = 0;
    for (const std::string& name : computeOnlyFunctions(Language::Glsl)) twins += name.find("Compute") != std::string::npos;
    std::size_t fragmentForms = 0;
    for (const std::string& name : publicFunctions(Language::Glsl)) fragmentForms += name.find("Fragment") != std::string::npos;
    EXPECT_EQ(twins, fragmentForms); // every fragment form has its compute twin
}

TEST(Headers, GlslComputeCompilesAlone)
{
    EXPECT_FALSE(compile(Language::Glsl, Stage::Compute,
                         "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa_compute.glsl\"\n"
                         "layout(local_size_x = 64) in;\nvoid main() {}\n")
                     .empty());
}

TEST(Headers, HlslComputeCompilesAlone)
{
    EXPECT_FALSE(compile(Language::Hlsl, Stage::Compute, "#include \"specaa_compute.hlsl\"\n[numthreads(64, 1, 1)] void main() {}\n").empty());
}

TEST(Headers, ComputeFormsReachTheirQuadOperationsUnconditionally)
{
    // A quad operation under a branch would read a lane that skipped it (undefined): every compute
    // form and helper compiles to straight-line code, selects only, in both languages.
    const std::string glslCalls =
        "uvec2 p = specaaQuadTilePixel(gl_LocalInvocationIndex); vec3 n = normalize(vec3(v[p.x], v[p.y], 1.0)); uint s = uint(v[2]);\n"
        "mat2 m = mat2(v[3]);\n"
        "v[gl_LocalInvocationIndex] = specaaFilterAnisotropicCompute(vec2(v[4]), n, s)[0][1] + specaaFilterAxisAlignedCompute(vec2(v[4]), n, s).x"
        " + specaaFilterAnisotropicStableCompute(vec2(v[4]), n, s)[1][0] + specaaFilterAxisAlignedStableCompute(vec2(v[4]), n, s).y"
        " + specaaFilterKaplanyan2016Compute(vec2(v[4]), n, s).x + specaaFilterIsotropicCompute(v[4], n, s)"
        " + specaaFilterIsotropicMaxEigenvalueCompute(v[4], n, s) + specaaFilterIsotropicSumEigenvaluesCompute(v[4], n, s)"
        " + specaaFilterKaplanyan2016DeferredCompute(v[4], n, n, n, n, s) + specaaFilterIsotropicNormalMappedCompute(v[4], n, v[5], s)"
        " + specaaFilterAnisotropicNormalMappedCompute(vec2(v[4]), n, m, s)[0][0] + specaaQuadDeltaX(n, s).x + specaaQuadDeltaY(n.xy, s).y;\n";
    const std::string hlslCalls =
        "uint2 p = specaaQuadTilePixel(index); float3 n = normalize(float3(v[p.x], v[p.y], 1.0)); uint s = uint(v[2]);\n"
        "float2x2 m = float2x2(v[3], 0.0, 0.0, v[3]); float2 a = float2(v[4], v[4]);\n"
        "v[index] = specaaFilterAnisotropicCompute(a, n, s)[0][1] + specaaFilterAxisAlignedCompute(a, n, s).x"
        " + specaaFilterAnisotropicStableCompute(a, n, s)[1][0] + specaaFilterAxisAlignedStableCompute(a, n, s).y"
        " + specaaFilterKaplanyan2016Compute(a, n, s).x + specaaFilterIsotropicCompute(v[4], n, s)"
        " + specaaFilterIsotropicMaxEigenvalueCompute(v[4], n, s) + specaaFilterIsotropicSumEigenvaluesCompute(v[4], n, s)"
        " + specaaFilterKaplanyan2016DeferredCompute(v[4], n, n, n, n, s) + specaaFilterIsotropicNormalMappedCompute(v[4], n, v[5], s)"
        " + specaaFilterAnisotropicNormalMappedCompute(a, n, m, s)[0][0] + specaaQuadDeltaX(n, s).x + specaaQuadDeltaY(n.xy, s).y;\n";
    const auto glsl = compile(Language::Glsl, Stage::Compute,
                              "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"specaa_compute.glsl\"\n"
                              "layout(local_size_x = 64) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\nvoid main() {\n" +
                                  glslCalls + "}\n");
    const auto hlsl = compile(Language::Hlsl, Stage::Compute,
                              "#include \"specaa_compute.hlsl\"\nRWStructuredBuffer<float> v;\n"
                              "[numthreads(64, 1, 1)] void main(uint index : SV_GroupIndex) {\n" +
                                  hlslCalls + "}\n");
    for (const auto* spirv : {&glsl, &hlsl}) {
        int branches = 0, quadSwaps = 0;
        for (std::size_t at = 5; at < spirv->size(); at += (*spirv)[at] >> 16) {
            const std::uint32_t opcode = (*spirv)[at] & 0xffffU;
            if (opcode == 250 || opcode == 251) ++branches; // OpBranchConditional, OpSwitch
            if (opcode == 366) ++quadSwaps;                 // OpGroupNonUniformQuadSwap
        }
        EXPECT_EQ(branches, 0);
        // The differences are the quad's, not folded away: glslang keeps functions, so each of the
        // four difference helpers (x, y; vec2, vec3) holds its own swaps, three of the surface ID,
        // one of the value and one of the other row's (column's) difference.
        EXPECT_EQ(quadSwaps, 4 * 5);
    }
}

TEST(Headers, NoFunctionBranchesOnData)
{
    // Every registered function, in both languages and every precision: selects (OpSelect) only,
    // never a conditional branch (OpBranchConditional, opcode 250) or a switch (251), so that no
    // input can diverge a wave or hang a shader.
    specaa::CompileRecipe options{specaa::ShaderTree({}, {Language::Glsl, Language::Hlsl})};
    int wrappers = 0;
    for (const specaa::FunctionSpec& spec : specaa::functionRegistry()) {
        for (Language language : {Language::Glsl, Language::Hlsl}) {
            for (specaa::Precision precision : {specaa::Precision::Fp32, specaa::Precision::Fp16, specaa::Precision::Relaxed}) {
                const auto spirv = specaa::compileComputeWrapper(spec, language, precision, options, false);
                int branches = 0;
                for (std::size_t at = 5; at < spirv.size(); at += spirv[at] >> 16) {
                    const std::uint32_t opcode = spirv[at] & 0xffffU;
                    if (opcode == 250 || opcode == 251) ++branches;
                }
                EXPECT_EQ(branches, 0) << spec.name << " " << specaa::languageName(language) << " " << specaa::precisionName(precision);
                ++wrappers;
            }
        }
    }
    EXPECT_GE(wrappers, 28 * 6);
}

TEST(Headers, DocumentationSnippetsCompile)
{
    // Every code block of docs/filters.md marked "<!-- snippet: LANGUAGE fragment -->" is a whole
    // fragment shader: it compiles against the shipped headers, so the docs cannot rot.
    std::ifstream file(kRoot / "docs" / "filters.md");
    std::stringstream text;
    text << file.rdbuf();
    const std::string markdown = text.str();
    const std::regex snippet(R"(<!-- snippet: (glsl|hlsl) fragment -->\s*```(glsl|hlsl)\n([\s\S]*?)```)");
    int compiled = 0;
    for (auto it = std::sregex_iterator(markdown.begin(), markdown.end(), snippet); it != std::sregex_iterator(); ++it) {
        const Language language = (*it)[1] == "glsl" ? Language::Glsl : Language::Hlsl;
        EXPECT_EQ((*it)[1], (*it)[2]);
        EXPECT_FALSE(compile(language, Stage::Fragment, (*it)[3]).empty()) << (*it)[3];
        ++compiled;
    }
    EXPECT_EQ(compiled, 4); // the matrix GGX and the eigen split, in GLSL and HLSL
}

} // namespace
