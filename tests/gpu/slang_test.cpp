// Slang as the second HLSL compiler: every public header compiles through it, in fp32, real fp16
// and with SPECAA_HLSL_MIN16FLOAT; `specaa conform --compiler slang` runs in CMake (SlangConform).
// A build without Slang fails these (bootstrap.sh installs it), never skips them.
#include "gpu/compiler.hpp"
#include "common/error.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using specaa::Language;
using specaa::Stage;

const std::filesystem::path kRoot = SPECAA_SOURCE_DIR;

std::vector<std::uint32_t> compileWithSlang(Stage stage, const std::string& text)
{
    specaa::ShaderSource source;
    source.language = Language::Hlsl;
    source.stage = stage;
    source.text = text;
    source.name = "slang-test";
    source.includeDirs = {kRoot / "hlsl"};
    source.compiler = specaa::Compiler::Slang;
    return specaa::compileToSpirv(source);
}

// OpTypeFloat (22) of the given width.
bool declaresFloatOfWidth(const std::vector<std::uint32_t>& spirv, std::uint32_t width)
{
    for (std::size_t at = 5; at < spirv.size() && (spirv[at] >> 16) != 0; at += spirv[at] >> 16) {
        if ((spirv[at] & 0xffffU) == 22 && spirv[at + 2] == width) return true;
    }
    return false;
}

const std::string kCompute = "RWStructuredBuffer<float> v;\n[numthreads(1, 1, 1)] void main() {\n"
                             "float3 n = float3(v[2], v[3], v[4]);\n";

TEST(Slang, CoreAndFragmentHeadersCompile)
{
    EXPECT_FALSE(
        compileWithSlang(Stage::Compute, "#include \"specaa.hlsl\"\n" + kCompute +
                                             "v[0] = specaaFilterIsotropic(v[1], n, n) + specaaGgxMatrixD(float2x2(v[1], 0.0, 0.0, v[1]), n); }\n")
            .empty());
    EXPECT_FALSE(
        compileWithSlang(Stage::Fragment,
                         "#include \"specaa_fragment.hlsl\"\n"
                         "float4 main(float3 normalWS : NORMAL) : SV_Target { return specaaFilterIsotropicFragment(0.25, normalWS).xxxx; }\n")
            .empty());
}

TEST(Slang, Float16OverloadsAreRealHalf)
{
    // Slang's half is 16-bit without a flag, so the overloads are distinct and the probe pair of
    // specaa.hlsl does not collide.
    const auto spirv = compileWithSlang(Stage::Compute, "#define SPECAA_ENABLE_FLOAT16 1\n#include \"specaa.hlsl\"\n" + kCompute +
                                                            "half3 h = half3(n);\nv[0] = float(specaaFilterIsotropic(half(v[1]), h, h)); }\n");
    EXPECT_TRUE(declaresFloatOfWidth(spirv, 16));
}

TEST(Slang, Min16floatOptionCompiles)
{
    // Slang has no min16float: the option falls back to float there (relaxed precision allows it).
    const auto spirv = compileWithSlang(Stage::Compute, "#define SPECAA_HLSL_MIN16FLOAT 1\n#include \"specaa.hlsl\"\n" + kCompute +
                                                            "v[0] = specaaFilterIsotropic(v[1], n, n); }\n");
    EXPECT_FALSE(declaresFloatOfWidth(spirv, 16));
}

TEST(Slang, ErrorsNameTheSlangDiagnostic)
{
    try {
        (void)compileWithSlang(Stage::Compute, "#include \"../include/specaa/shader/specaa_body.h\"\n[numthreads(1, 1, 1)] void main() {}\n");
        FAIL() << "including the body directly compiled under Slang";
    } catch (const specaa::Error& error) {
        EXPECT_NE(std::string(error.what()).find("do not include specaa_body.h directly"), std::string::npos) << error.what();
    }
}

TEST(Slang, ComputeDerivativePathCompiles)
{
    // SPECAA_COMPUTE_DERIVATIVES in HLSL: Slang emits SPV_KHR_compute_shader_derivatives (it wants
    // [DerivativeGroupLinear] for a 1D group, which DXC's shader model 6.6 implies). Compiled only:
    // Debian 12's SPIRV-Tools (2023.1) predates that extension, and lavapipe cannot run it.
    const auto spirv = compileWithSlang(Stage::Compute, "#define SPECAA_COMPUTE_DERIVATIVES 1\n#include \"specaa_compute.hlsl\"\n"
                                                        "RWStructuredBuffer<float> v;\n"
                                                        "[DerivativeGroupLinear] [numthreads(64, 1, 1)] void main(uint index : SV_GroupIndex) {\n"
                                                        "uint2 p = specaaQuadTilePixel(index); float3 n = normalize(float3(v[p.x], v[p.y], 1.0));\n"
                                                        "v[index] = specaaFilterIsotropicCompute(v[0], n, uint(v[1])); }\n");
    int linearGroups = 0, fineX = 0, fineY = 0;
    for (std::size_t at = 5; at < spirv.size() && (spirv[at] >> 16) != 0; at += spirv[at] >> 16) {
        const std::uint32_t opcode = spirv[at] & 0xffffU;
        if (opcode == 17 && spirv[at + 1] == 5350) ++linearGroups; // OpCapability ComputeDerivativeGroupLinearKHR
        fineX += opcode == 210;                                    // OpDPdxFine
        fineY += opcode == 211;                                    // OpDPdyFine
    }
    EXPECT_EQ(linearGroups, 1);
    EXPECT_GT(fineX, 0);
    EXPECT_GT(fineY, 0);
}

specaa::ShaderSource slangSource(Stage stage, const std::string& text)
{
    specaa::ShaderSource source;
    source.language = Language::Hlsl;
    source.stage = stage;
    source.text = text;
    source.name = "slang-test";
    source.includeDirs = {kRoot / "hlsl"};
    source.compiler = specaa::Compiler::Slang;
    return source;
}

int countOpcode(const std::vector<std::uint32_t>& spirv, std::uint32_t opcode)
{
    int count = 0;
    for (std::size_t at = 5; at < spirv.size() && (spirv[at] >> 16) != 0; at += spirv[at] >> 16) count += (spirv[at] & 0xffffU) == opcode;
    return count;
}

int countText(const std::string& text, const std::string& word)
{
    int count = 0;
    for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + word.size())) ++count;
    return count;
}

// Every fragment form that differentiates a 2D and a 3D value, in one pixel shader.
const std::string kFragmentForms = "#include \"specaa_fragment.hlsl\"\n"
                                   "float4 main(float3 normalWS : NORMAL) : SV_Target {\n"
                                   "float2 a = specaaFilterAxisAlignedFragment(float2(0.1, 0.2), normalize(normalWS));\n"
                                   "return float4(specaaFilterIsotropicFragment(0.25, normalWS), a, "
                                   "specaaFilterAnisotropicStableFragment(float2(0.1, 0.2), normalize(normalWS))[0][1]); }\n";

TEST(Slang, OneSourceBuildsSpirvMetalAndWgslWithoutADefine)
{
    // Slang refuses ddx_fine for Metal and WGSL ("uses features that are not available in
    // 'fragment' stage for 'metal' compilation target"); the header picks per target: fine
    // derivatives in SPIR-V, Metal's only kind (dfdx), WGSL's dpdxFine.
    const auto spirv = specaa::compileToSpirv(slangSource(Stage::Fragment, kFragmentForms));
    EXPECT_GT(countOpcode(spirv, 210), 0);                           // OpDPdxFine
    EXPECT_GT(countOpcode(spirv, 211), 0);                           // OpDPdyFine
    EXPECT_EQ(countOpcode(spirv, 207) + countOpcode(spirv, 208), 0); // OpDPdx, OpDPdy

    const std::string metal = specaa::compileHlslWithSlangToText(slangSource(Stage::Fragment, kFragmentForms), specaa::SlangTextTarget::Metal);
    EXPECT_GT(countText(metal, "dfdx("), 0) << metal;
    EXPECT_GT(countText(metal, "dfdy("), 0) << metal;
    EXPECT_NE(metal.find("fragment"), std::string::npos) << metal; // a Metal fragment function

    const std::string wgsl = specaa::compileHlslWithSlangToText(slangSource(Stage::Fragment, kFragmentForms), specaa::SlangTextTarget::Wgsl);
    EXPECT_GT(countText(wgsl, "dpdxFine("), 0) << wgsl;
    EXPECT_GT(countText(wgsl, "dpdyFine("), 0) << wgsl;
    EXPECT_EQ(countText(wgsl, "dpdx(") + countText(wgsl, "dpdy("), 0) << wgsl;
    // The WGSL parses and validates in naga (wgpu-native's, the WGSL compiler of specaa conform).
    specaa::ShaderSource generated;
    generated.language = specaa::Language::Wgsl;
    generated.stage = Stage::Fragment;
    generated.name = "slang-fragment.wgsl";
    generated.text = wgsl;
    EXPECT_NO_THROW(specaa::checkWgslWithNaga(generated)) << wgsl;
}

TEST(Slang, PlainDerivativesOptionStillWinsOnEveryTarget)
{
    // For SPIR-V that SPIRV-Cross will turn into GLSL ES, the define still takes ddx everywhere.
    const std::string text = "#define SPECAA_PLAIN_DERIVATIVES 1\n" + kFragmentForms;
    const auto spirv = specaa::compileToSpirv(slangSource(Stage::Fragment, text));
    EXPECT_EQ(countOpcode(spirv, 210) + countOpcode(spirv, 211), 0);
    EXPECT_GT(countOpcode(spirv, 207), 0);
    const std::string wgsl = specaa::compileHlslWithSlangToText(slangSource(Stage::Fragment, text), specaa::SlangTextTarget::Wgsl);
    EXPECT_EQ(countText(wgsl, "Fine("), 0) << wgsl;
    EXPECT_GT(countText(wgsl, "dpdx("), 0) << wgsl;
}

} // namespace
