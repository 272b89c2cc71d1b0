// Shared modules of the harness's own, loaded on first use: the code that brings a large library
// into the process (OpenImageIO and its ~260 shared libraries cost about 0.45 s of dynamic linking
// at every start, measured on Debian 12) is kept out of the runs that never call it.
#pragma once

namespace specaa {

// The table a module's `entry` function returns (a pointer to a static struct of function
// pointers), from `fileName` beside the running executable, else at `builtPath` (where the build
// put it). Loaded once per process and never unloaded. Throws specaa::Error, one line naming both
// places and the loader's reason, if neither loads or the entry is missing.
[[nodiscard]] const void* loadModuleTable(const char* fileName, const char* builtPath, const char* entry);

} // namespace specaa
