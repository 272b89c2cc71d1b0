#include "gpu/compiler.hpp"

#include "common/error.hpp"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

namespace specaa {

const char* languageName(Language language) { return language == Language::Glsl ? "glsl" : (language == Language::Hlsl ? "hlsl" : "wgsl"); }
const char* compilerName(Compiler compiler) { return compiler == Compiler::Glslang ? "glslang" : "slang"; }

namespace {

void initializeGlslangOnce()
{
    static std::once_flag once;
    std::call_once(once, [] {
        glslang::InitializeProcess();
        std::atexit([] { glslang::FinalizeProcess(); });
    });
}

EShLanguage toGlslang(Stage stage)
{
    switch (stage) {
    case Stage::Compute:
        return EShLangCompute;
    case Stage::Vertex:
        return EShLangVertex;
    case Stage::Fragment:
        return EShLangFragment;
    case Stage::ClosestHit:
        return EShLangClosestHit;
    }
    return EShLangCompute;
}

// Resolves #include "x" next to the including file first, then in the configured directories;
// each result carries the resolved path so diagnostics name the real file. Bounded: a header that
// includes itself (or a cycle, or a file included over and over) stops at kMaxIncludeDepth nested or
// kMaxIncludes in all, and no file over kMaxHeaderBytes is read, so every compile ends in bounded
// time and memory.
class DirectoryIncluder : public glslang::TShader::Includer {
public:
    static constexpr std::size_t kMaxIncludeDepth = 32;
    static constexpr std::size_t kMaxIncludeLookups = 512; // glslang may look a name up twice (local, then system)
    static constexpr std::uintmax_t kMaxHeaderBytes = std::uintmax_t{4} << 20;

    explicit DirectoryIncluder(std::vector<std::filesystem::path> dirs) : dirs_(std::move(dirs)) {}

    IncludeResult* includeLocal(const char* headerName, const char* includerName, size_t inclusionDepth) override
    {
        const std::string includer = includerName ? includerName : "";
        if (inclusionDepth > kMaxIncludeDepth) {
            return failure("#include nested more than " + std::to_string(kMaxIncludeDepth) + " deep (an include cycle?) in " +
                           quoteBounded(includer, 120));
        }
        if (++lookupCount_ > kMaxIncludeLookups) {
            return failure("more than " + std::to_string(kMaxIncludeLookups / 2) + " #includes in one shader (a header included over and over?)");
        }
        std::vector<std::filesystem::path> candidates;
        const std::filesystem::path includerPath(includer);
        if (includerPath.has_parent_path()) candidates.push_back(includerPath.parent_path() / headerName);
        for (const auto& dir : dirs_) candidates.push_back(dir / headerName);
        for (const auto& candidate : candidates) {
            std::error_code error;
            if (!std::filesystem::is_regular_file(candidate, error)) continue;
            const std::uintmax_t size = std::filesystem::file_size(candidate, error);
            if (error) continue;
            if (size > kMaxHeaderBytes) {
                return failure(quoteBounded(candidate.string(), 120) + " is larger than " + std::to_string(kMaxHeaderBytes >> 20) + " MiB");
            }
            std::ifstream file(candidate, std::ios::binary);
            if (!file) continue;
            std::ostringstream text;
            text << file.rdbuf();
            auto* storage = new std::string(text.str());
            return new IncludeResult(candidate.lexically_normal().string(), storage->data(), storage->size(), storage);
        }
        return nullptr; // glslang reports "Cannot find or open include file" with file:line
    }
    IncludeResult* includeSystem(const char* headerName, const char* includerName, size_t depth) override
    {
        return includeLocal(headerName, includerName, depth);
    }
    void releaseInclude(IncludeResult* result) override
    {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

private:
    // A failed inclusion: an empty header name, the reason as the text (glslang's protocol).
    static IncludeResult* failure(const std::string& reason)
    {
        auto* storage = new std::string(reason);
        return new IncludeResult(std::string(), storage->data(), storage->size(), storage);
    }

    std::vector<std::filesystem::path> dirs_;
    std::size_t lookupCount_ = 0;
};

// glslang logs "ERROR: file:line: message"; keep the first error as the one-line summary.
std::string firstDiagnostic(const std::string& log, int& errorCount)
{
    std::istringstream lines(log);
    std::string line;
    std::string first;
    errorCount = 0;
    while (std::getline(lines, line)) {
        const std::string prefix = "ERROR: ";
        if (line.rfind(prefix, 0) != 0) continue;
        std::string message = line.substr(prefix.size());
        if (message.find("compilation terminated") != std::string::npos) continue;
        if (message.rfind("Linking", 0) == 0 && !first.empty()) continue;
        ++errorCount;
        if (first.empty()) first = message;
    }
    if (first.empty()) {
        std::string flat = log;
        for (char& c : flat) {
            if (c == '\n') c = ' ';
        }
        first = flat.empty() ? "unknown glslang error" : flat;
    }
    return boundedLine(first);
}

// The first diagnostic of a failed parse ("file:line: message"), and how many more there were.
[[noreturn]] void throwCompileError(glslang::TShader& shader)
{
    int errorCount = 0;
    const std::string first = firstDiagnostic(shader.getInfoLog(), errorCount);
    throw Error("shader compile error: " + first + (errorCount > 1 ? " (and " + std::to_string(errorCount - 1) + " more)" : ""));
}

} // namespace

std::vector<std::uint32_t> compileToSpirv(const ShaderSource& source)
{
    if (source.language == Language::Hlsl && source.compiler == Compiler::Slang) return compileHlslWithSlang(source);
    if (source.language == Language::Wgsl) return compileWgslWithNaga(source);
    initializeGlslangOnce();
    const EShLanguage stage = toGlslang(source.stage);
    glslang::TShader shader(stage);
    const char* text = source.text.c_str();
    const char* name = source.name.c_str();
    shader.setStringsWithLengthsAndNames(&text, nullptr, &name, 1);
    const bool hlsl = source.language == Language::Hlsl;
    shader.setEnvInput(hlsl ? glslang::EShSourceHlsl : glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
    // Ray tracing stages need SPIR-V 1.4 (Vulkan 1.2); everything else stays at Vulkan 1.1.
    const bool rayTracing = source.stage == Stage::ClosestHit;
    shader.setEnvClient(glslang::EShClientVulkan, rayTracing ? glslang::EShTargetVulkan_1_2 : glslang::EShTargetVulkan_1_1);
    shader.setEnvTarget(glslang::EShTargetSpv, rayTracing ? glslang::EShTargetSpv_1_4 : glslang::EShTargetSpv_1_3);
    shader.setEntryPoint("main");
    int messages = EShMsgSpvRules | EShMsgVulkanRules;
    if (hlsl) messages |= EShMsgReadHlsl | EShMsgHlslOffsets;
    if (hlsl && source.enable16BitTypes) messages |= EShMsgHlslEnable16BitTypes;

    DirectoryIncluder includer(source.includeDirs);
    if (!shader.parse(GetDefaultResources(), 450, false, static_cast<EShMessages>(messages), includer)) throwCompileError(shader);
    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(static_cast<EShMessages>(messages))) {
        int errorCount = 0;
        throw Error("shader link error in " + source.name + ": " + firstDiagnostic(program.getInfoLog(), errorCount));
    }
    std::vector<std::uint32_t> spirv;
    spv::SpvBuildLogger logger;
    glslang::SpvOptions options;
    options.validate = true;
    glslang::GlslangToSpv(*program.getIntermediate(stage), spirv, &logger, &options);
    // With options.validate, SPIRV-Tools' verdict lands in the logger; glslang still returns words.
    std::string messagesText = logger.getAllMessages();
    for (char& c : messagesText) {
        if (c == '\n') c = ' ';
    }
    if (spirv.empty() || messagesText.find("error") != std::string::npos) {
        throw Error("SPIR-V generation failed for " + source.name + ": " + boundedLine(messagesText));
    }
    return spirv;
}

void checkGlslForOpenGl(const ShaderSource& source)
{
    if (source.language != Language::Glsl) throw Error("checkGlslForOpenGl: GLSL only (" + source.name + ")");
    initializeGlslangOnce();
    const EShLanguage stage = toGlslang(source.stage);
    glslang::TShader shader(stage);
    const char* text = source.text.c_str();
    const char* name = source.name.c_str();
    shader.setStringsWithLengthsAndNames(&text, nullptr, &name, 1);
    // No client: plain OpenGL GLSL, so the #version line (ES or desktop) decides the rules.
    shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientNone, 0);
    shader.setEntryPoint("main");
    DirectoryIncluder includer(source.includeDirs);
    if (!shader.parse(GetDefaultResources(), 100, false, EShMsgDefault, includer)) throwCompileError(shader);
}

} // namespace specaa
