// SPIRV-Cross (Debian's spirv-cross) turns every compiled conformance wrapper into GLSL ES 3.1, MSL
// and HLSL without error; the fragment forms cross to MSL and HLSL as they are, and to GLSL ES once
// SPECAA_PLAIN_DERIVATIVES picks the derivatives ES has. A missing spirv-cross fails.
#include "gpu/compiler.hpp"
#include "conform/conform.hpp"
#include "catalogue/functions.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using specaa::Language;

const std::filesystem::path kRoot = SPECAA_SOURCE_DIR;
const std::filesystem::path kScratch = std::filesystem::path(SPECAA_TEST_TMP) / ("cross-" + std::to_string(getpid()));

struct Target {
    const char* name;
    const char* arguments;
};
// HLSL shader model 5.0: structured buffers need it (SPIRV-Cross defaults to 3.0).
const Target kTargets[] = {{"glsl-es-310", "--es --version 310"}, {"msl", "--msl"}, {"hlsl", "--hlsl --shader-model 50"}};

void writeSpirv(const std::filesystem::path& path, const std::vector<std::uint32_t>& spirv)
{
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(spirv.data()), static_cast<std::streamsize>(spirv.size() * sizeof(std::uint32_t)));
}

// Runs spirv-cross on `spirv`; returns "" on success, else its exit status and messages.
std::string crossCompile(const std::vector<std::uint32_t>& spirv, const std::string& stem, const Target& target)
{
    std::filesystem::create_directories(kScratch);
    const auto input = kScratch / (stem + ".spv");
    const auto output = kScratch / (stem + "." + target.name + ".txt");
    const auto log = kScratch / (stem + "." + target.name + ".log");
    writeSpirv(input, spirv);
    const std::string command =
        std::string("spirv-cross ") + target.arguments + " --output '" + output.string() + "' '" + input.string() + "' > '" + log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream logFile(log);
    std::string messages((std::istreambuf_iterator<char>(logFile)), std::istreambuf_iterator<char>());
    if (status != 0) return "exit status " + std::to_string(status) + ": " + messages;
    if (!std::filesystem::exists(output) || std::filesystem::file_size(output) == 0) return "no output: " + messages;
    return "";
}

TEST(CrossCompile, EveryWrapperCrossesToGlslEsMslAndHlsl)
{
    // fp32 and relaxed precision (mediump / min16float, which ES keeps as mediump); the fp16
    // wrappers need float16 support that GLSL ES 3.1 and MSL targets may lack, so they stay out.
    specaa::CompileRecipe options{specaa::ShaderTree({}, {Language::Glsl, Language::Hlsl})};
    int crossed = 0;
    for (const specaa::FunctionSpec& spec : specaa::functionRegistry()) {
        for (Language language : {Language::Glsl, Language::Hlsl}) {
            for (specaa::Precision precision : {specaa::Precision::Fp32, specaa::Precision::Relaxed}) {
                const auto spirv = specaa::compileComputeWrapper(spec, language, precision, options, false);
                const std::string stem = spec.name + "." + specaa::languageName(language) + "." + specaa::precisionName(precision);
                for (const Target& target : kTargets) {
                    EXPECT_EQ(crossCompile(spirv, stem, target), "") << stem << " to " << target.name;
                    ++crossed;
                }
            }
        }
    }
    EXPECT_GE(crossed, 28 * 2 * 2 * 3);
}

std::vector<std::uint32_t> fragmentShader(bool plainDerivatives)
{
    specaa::ShaderSource source;
    source.language = Language::Glsl;
    source.stage = specaa::Stage::Fragment;
    source.name = "cross-fragment";
    source.includeDirs = {kRoot / "glsl"};
    source.text = std::string("#version 450\n") + (plainDerivatives ? "#define SPECAA_PLAIN_DERIVATIVES 1\n" : "") +
                  "#extension GL_GOOGLE_include_directive : require\n#include \"specaa_fragment.glsl\"\n"
                  "layout(location = 0) in vec3 normalWS;\nlayout(location = 0) out vec4 colour;\n"
                  "void main() { colour = vec4(specaaFilterIsotropicFragment(0.25, normalWS), "
                  "specaaFilterAnisotropicStableFragment(vec2(0.1, 0.2), normalize(normalWS))[0], 1.0); }\n";
    return specaa::compileToSpirv(source);
}

TEST(CrossCompile, FragmentFormsCrossToGlslEsWithPlainDerivatives)
{
    const auto plain = fragmentShader(true);
    for (const Target& target : kTargets) EXPECT_EQ(crossCompile(plain, "fragment-plain", target), "") << target.name;
    // The reason for the option: with the desktop default (fine derivatives) SPIRV-Cross refuses ES.
    const std::string refused = crossCompile(fragmentShader(false), "fragment-fine", kTargets[0]);
    EXPECT_NE(refused.find("GL_ARB_derivative_control is unavailable in OpenGL ES"), std::string::npos) << refused;
    // MSL and HLSL take the fine derivatives (MSL writes dfdx, Metal's only kind): only ES needs the option.
    EXPECT_EQ(crossCompile(fragmentShader(false), "fragment-fine", kTargets[1]), "");
    EXPECT_EQ(crossCompile(fragmentShader(false), "fragment-fine", kTargets[2]), "");
}

} // namespace
