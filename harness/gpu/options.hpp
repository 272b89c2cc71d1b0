// The door: the options every command that builds shaders takes, and the one place they become a
// checked shader tree and a compile recipe.
#pragma once

#include "gpu/recipe.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace specaa {

struct ShaderOptions {
    std::filesystem::path shaderRoot; // empty: this source tree
    Compiler hlslCompiler = Compiler::Glslang;
    bool precise = false;

    // Checks that the tree holds the headers of `languages`; throws specaa::Error (one line).
    [[nodiscard]] CompileRecipe resolve(const std::vector<Language>& languages) const;
};

// --shader-root, with --source-root, its old spelling, kept for one release. `holds` says what the
// folder must hold, for --help.
void addShaderRootOption(CLI::App& command, std::filesystem::path& root, const std::string& holds);
// --shader-root, --compiler and --precise.
void addShaderOptions(CLI::App& command, ShaderOptions& options);

} // namespace specaa
