// HLSL to SPIR-V through Slang's library (libslang-compiler from the slangpy wheel), the second
// HLSL compiler next to glslang. Built only where CMake found the wheel (SPECAA_HAVE_SLANG).
#include "gpu/compiler.hpp"

#include "common/error.hpp"

#ifdef SPECAA_HAVE_SLANG
#include "gpu/spirv.hpp"

#include <slang.h>

#include <cstring>
#include <mutex>
#endif

namespace specaa {

#ifndef SPECAA_HAVE_SLANG

std::vector<std::uint32_t> compileHlslWithSlang(const ShaderSource& source)
{
    throw Error("this build has no Slang (" + source.name +
                "): run ./bootstrap.sh, which installs the slangpy wheel into build/slang-venv, then configure again");
}

std::string compileHlslWithSlangToText(const ShaderSource& source, SlangTextTarget)
{
    (void)compileHlslWithSlang(source);
    return "";
}

#else

namespace {

// Slang objects are reference counted; release each one when it goes out of scope.
template <class T> struct SlangRef {
    T* object = nullptr;
    ~SlangRef()
    {
        if (object) object->release();
    }
    T** write() { return &object; }
    T* operator->() const { return object; }
};

std::string blobText(slang::IBlob* blob)
{
    if (!blob) return "";
    return std::string(static_cast<const char*>(blob->getBufferPointer()), blob->getBufferSize());
}

// The first "error" line of Slang's diagnostics, with the location line before it when there is one.
std::string firstError(const std::string& diagnostics)
{
    const std::size_t at = diagnostics.find("error");
    if (at == std::string::npos) return diagnostics.empty() ? "unknown Slang error" : boundedLine(diagnostics);
    std::string rest = diagnostics.substr(at);
    for (char& c : rest) {
        if (c == '\n') c = ' ';
    }
    return boundedLine(rest);
}

slang::IGlobalSession* globalSession()
{
    static std::once_flag once;
    static slang::IGlobalSession* session = nullptr; // lives as long as the process
    std::call_once(once, [] {
        if (SLANG_FAILED(slang::createGlobalSession(&session))) session = nullptr;
    });
    if (!session) throw Error("Slang: createGlobalSession failed");
    return session;
}

// Debian 12's SPIRV-Tools (2023.1) and its validation layers reject OpSource with Slang's source
// language (11). It is debug information only: rewrite it to Unknown (0).
void clearSourceLanguage(std::vector<std::uint32_t>& module)
{
    std::vector<std::size_t> sources;
    spirv::forEachInstruction(module, [&](const spirv::Instruction& instruction) {
        if (instruction.opcode == spv::OpSource && instruction.wordCount >= 3) sources.push_back(instruction.at + 1);
    });
    for (std::size_t at : sources) module[at] = spv::SourceLanguageUnknown;
}

SlangStage toSlang(Stage stage)
{
    switch (stage) {
    case Stage::Compute:
        return SLANG_STAGE_COMPUTE;
    case Stage::Vertex:
        return SLANG_STAGE_VERTEX;
    case Stage::Fragment:
        return SLANG_STAGE_FRAGMENT;
    case Stage::ClosestHit:
        return SLANG_STAGE_CLOSEST_HIT;
    }
    return SLANG_STAGE_COMPUTE;
}

// The entry point's code for one target: SPIR-V words or generated source text.
std::string compileWithSlang(const ShaderSource& source, SlangCompileTarget format)
{
    // One global session, used from one thread at a time (Slang's sessions are not thread safe).
    static std::mutex mutex;
    const std::lock_guard lock(mutex);
    slang::IGlobalSession* global = globalSession();
    slang::TargetDesc target;
    target.format = format;
    if (format == SLANG_SPIRV) target.profile = global->findProfile("spirv_1_3");
    std::vector<std::string> paths;
    for (const auto& dir : source.includeDirs) paths.push_back(dir.string());
    std::vector<const char*> pathPointers;
    for (const auto& path : paths) pathPointers.push_back(path.c_str());
    slang::SessionDesc desc;
    desc.targets = &target;
    desc.targetCount = 1;
    desc.searchPaths = pathPointers.data();
    desc.searchPathCount = static_cast<SlangInt>(pathPointers.size());
    SlangRef<slang::ISession> session;
    if (SLANG_FAILED(global->createSession(desc, session.write()))) throw Error("Slang: createSession failed for " + source.name);

    SlangRef<slang::IBlob> diagnostics;
    // The .hlsl path makes Slang read the text as HLSL.
    const bool named = source.name.size() >= 5 && source.name.compare(source.name.size() - 5, 5, ".hlsl") == 0;
    const std::string path = named ? source.name : source.name + ".hlsl";
    slang::IModule* module = session->loadModuleFromSourceString("specaa_shader", path.c_str(), source.text.c_str(), diagnostics.write());
    if (!module) throw Error("shader compile error (Slang): " + firstError(blobText(diagnostics.object)));
    SlangRef<slang::IEntryPoint> entryPoint;
    SlangRef<slang::IBlob> entryDiagnostics;
    if (SLANG_FAILED(module->findAndCheckEntryPoint("main", toSlang(source.stage), entryPoint.write(), entryDiagnostics.write()))) {
        throw Error("shader compile error (Slang): " + firstError(blobText(entryDiagnostics.object)));
    }
    slang::IComponentType* parts[] = {module, entryPoint.object};
    SlangRef<slang::IComponentType> composite;
    SlangRef<slang::IBlob> compositeDiagnostics;
    if (SLANG_FAILED(session->createCompositeComponentType(parts, 2, composite.write(), compositeDiagnostics.write()))) {
        throw Error("shader link error (Slang): " + firstError(blobText(compositeDiagnostics.object)));
    }
    SlangRef<slang::IComponentType> linked;
    SlangRef<slang::IBlob> linkDiagnostics;
    if (SLANG_FAILED(composite->link(linked.write(), linkDiagnostics.write()))) {
        throw Error("shader link error (Slang): " + firstError(blobText(linkDiagnostics.object)));
    }
    SlangRef<slang::IBlob> code;
    SlangRef<slang::IBlob> codeDiagnostics;
    if (SLANG_FAILED(linked->getEntryPointCode(0, 0, code.write(), codeDiagnostics.write())) || !code.object) {
        throw Error(std::string(format == SLANG_SPIRV ? "SPIR-V" : "code") + " generation failed (Slang) for " + source.name + ": " +
                    firstError(blobText(codeDiagnostics.object)));
    }
    return std::string(static_cast<const char*>(code->getBufferPointer()), code->getBufferSize());
}

} // namespace

std::vector<std::uint32_t> compileHlslWithSlang(const ShaderSource& source)
{
    const std::string code = compileWithSlang(source, SLANG_SPIRV);
    std::vector<std::uint32_t> spirv(code.size() / sizeof(std::uint32_t));
    std::memcpy(spirv.data(), code.data(), spirv.size() * sizeof(std::uint32_t));
    clearSourceLanguage(spirv);
    return spirv;
}

std::string compileHlslWithSlangToText(const ShaderSource& source, SlangTextTarget target)
{
    return compileWithSlang(source, target == SlangTextTarget::Metal ? SLANG_METAL : SLANG_WGSL);
}

#endif

} // namespace specaa
