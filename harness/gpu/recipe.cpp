#include "gpu/recipe.hpp"

#include "common/error.hpp"
#include "gpu/float_controls.hpp"

namespace specaa {

ShaderTree::ShaderTree(const std::filesystem::path& root, const std::vector<Language>& languages)
    : root_(root.empty() ? std::filesystem::path(SPECAA_SOURCE_DIR) : root)
{
    for (Language language : languages) {
        const std::filesystem::path header = headerDirectory(language) / (std::string("specaa.") + languageName(language));
        std::error_code error;
        if (!std::filesystem::is_regular_file(header, error)) throw Error("shader header not found: " + header.string());
    }
}

std::filesystem::path ShaderTree::headerDirectory(Language language) const { return root_ / languageName(language); }

std::vector<std::uint32_t> CompileRecipe::compile(ShaderSource source) const
{
    source.includeDirs.push_back(tree.headerDirectory(source.language));
    source.compiler = hlslCompiler;
    std::vector<std::uint32_t> spirv = compileToSpirv(source);
    return precise ? withNoContraction(spirv) : spirv;
}

} // namespace specaa
