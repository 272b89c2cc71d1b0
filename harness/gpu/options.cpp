#include "gpu/options.hpp"

#include <CLI/CLI.hpp>

#include <map>

namespace specaa {

CompileRecipe ShaderOptions::resolve(const std::vector<Language>& languages) const
{
    return CompileRecipe{ShaderTree(shaderRoot, languages), hlslCompiler, precise};
}

void addShaderRootOption(CLI::App& command, std::filesystem::path& root, const std::string& holds)
{
    command
        .add_option("--shader-root,--source-root", root,
                    "folder holding " + holds + " (default: this source tree); --source-root is its old name, kept for one release")
        ->check(CLI::Validator([](const std::string& value) { return value.empty() ? std::string("an empty value") : std::string(); }, "NONEMPTY"));
}

void addShaderOptions(CLI::App& command, ShaderOptions& options)
{
    addShaderRootOption(command, options.shaderRoot, "glsl/ and hlsl/");
    command.add_option("--compiler", options.hlslCompiler, "HLSL compiler: glslang (default) or slang")
        ->transform(CLI::CheckedTransformer(std::map<std::string, Compiler>{{"glslang", Compiler::Glslang}, {"slang", Compiler::Slang}}));
    command.add_flag("--precise", options.precise,
                     "decorate the shaders' arithmetic NoContraction, so the compiler may not rearrange it (see docs/conformance.md)");
}

} // namespace specaa
