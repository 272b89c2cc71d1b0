// The shader tree and the compile recipe: resolved once from a command's options, then taken by
// every pass that builds shaders (the compute wrappers, the fragment forms, cost, trade, view), so
// that --shader-root, --compiler and --precise mean the same in each.
#pragma once

#include "gpu/compiler.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace specaa {

// The folder holding the shipped headers (glsl/, hlsl/), checked when it is made.
class ShaderTree {
public:
    // `root` empty: the source tree this binary was built from. Throws specaa::Error (one line)
    // when the main header of one of `languages` is missing.
    ShaderTree(const std::filesystem::path& root, const std::vector<Language>& languages);

    [[nodiscard]] const std::filesystem::path& root() const { return root_; }
    [[nodiscard]] std::filesystem::path headerDirectory(Language language) const;

private:
    std::filesystem::path root_;
};

// How every shader of one command is compiled.
struct CompileRecipe {
    ShaderTree tree;
    Compiler hlslCompiler = Compiler::Glslang;
    // Decorate the float arithmetic NoContraction: no rearrangement beyond what the interval
    // models (Vulkan otherwise allows associativity and distributivity rewrites).
    bool precise = false;

    // Compiles `source` with the tree's headers of its language searched after its own include
    // folders, HLSL through hlslCompiler, and NoContraction when precise.
    [[nodiscard]] std::vector<std::uint32_t> compile(ShaderSource source) const;
};

} // namespace specaa
