#include "common/module.hpp"

#include "common/error.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <string>

namespace specaa {

const void* loadModuleTable(const char* fileName, const char* builtPath, const char* entry)
{
    std::error_code error;
    const std::filesystem::path beside = std::filesystem::read_symlink("/proc/self/exe", error).parent_path() / fileName;
    std::string reasons;
    for (const std::filesystem::path& candidate : {beside, std::filesystem::path(builtPath)}) {
        // RTLD_LOCAL: the module's libraries stay out of the global symbol scope.
        void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* reason = ::dlerror();
            reasons += (reasons.empty() ? "" : "; ") + std::string(reason ? reason : candidate.string() + ": not loaded");
            continue;
        }
        using Entry = const void* (*)();
        const auto function = reinterpret_cast<Entry>(::dlsym(handle, entry));
        if (!function) throw Error(candidate.string() + " has no " + entry + ": a module of another build");
        return function();
    }
    throw Error("cannot load the module " + std::string(fileName) + " (" + boundedLine(reasons, 400) + ")");
}

} // namespace specaa
