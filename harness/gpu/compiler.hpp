// Compiles the shipped headers (GLSL or HLSL) to SPIR-V at run time with the glslang library.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa {

enum class Language { Glsl, Hlsl, Wgsl };                   // Wgsl: through naga (wgpu-native), harness/gpu/wgsl_compiler.cpp
enum class Stage { Compute, Vertex, Fragment, ClosestHit }; // ClosestHit: GL_EXT_ray_tracing, Vulkan 1.2 / SPIR-V 1.4

[[nodiscard]] const char* languageName(Language language);

// Which compiler turns HLSL into SPIR-V: glslang's HLSL front end, or Slang (from the slangpy
// wheel that ./bootstrap.sh installs into build/slang-venv). GLSL always goes through glslang.
enum class Compiler { Glslang, Slang };
[[nodiscard]] const char* compilerName(Compiler compiler);

struct ShaderSource {
    Language language = Language::Glsl;
    Stage stage = Stage::Compute;
    std::string text;
    std::string name;                               // shown in diagnostics, e.g. "wrapper:specaaFilterIsotropic"
    std::vector<std::filesystem::path> includeDirs; // searched for #include "..."
    bool enable16BitTypes = false;                  // HLSL: real half (glslang's -enable-16bit-types)
    Compiler compiler = Compiler::Glslang;          // HLSL only
};

// Returns SPIR-V words; throws specaa::Error whose message starts with the first diagnostic
// ("file:line: message") when compilation fails.
[[nodiscard]] std::vector<std::uint32_t> compileToSpirv(const ShaderSource& source);

// GLSL only: parses and type-checks `source` as an OpenGL (or OpenGL ES / WebGL 2) driver would,
// at the #version the text names, without generating SPIR-V; that is how GLSL ES 300 and desktop
// GLSL 330/410, which have no SPIR-V target, are checked. Throws specaa::Error like compileToSpirv.
void checkGlslForOpenGl(const ShaderSource& source);

// HLSL through Slang (harness/slang_compiler.cpp); throws specaa::Error with Slang's first
// diagnostic, or, in a build without Slang, one saying how to get it.
[[nodiscard]] std::vector<std::uint32_t> compileHlslWithSlang(const ShaderSource& source);

// WGSL through naga as wgpu runs it: the SPIR-V module wgpu-native's Vulkan backend hands the driver
// (harness/gpu/wgsl_compiler.cpp). Compute and fragment stages; `#include "name"` lines of the
// source are replaced by the file (the paste). Throws specaa::Error with naga's first message as
// "file:line: message", or, in a build without the wgpu wheel, one saying how to get it.
[[nodiscard]] std::vector<std::uint32_t> compileWgslWithNaga(const ShaderSource& source);
// Parses and validates a WGSL module with naga (wgpu's shader-module creation), any entry points,
// no pipeline: how the adoption examples are checked. Throws specaa::Error like compileWgslWithNaga.
void checkWgslWithNaga(const ShaderSource& source);
// Whether the WGSL compiler's adapter has shader-f16 (the f16 forms need it).
[[nodiscard]] bool wgslHasShaderF16();
// HLSL through Slang to one of its source targets (Metal Shading Language, WGSL): the generated
// text; throws specaa::Error like compileHlslWithSlang. Used to check that one source builds every
// target the headers name.
enum class SlangTextTarget { Metal, Wgsl };
[[nodiscard]] std::string compileHlslWithSlangToText(const ShaderSource& source, SlangTextTarget target);

} // namespace specaa
