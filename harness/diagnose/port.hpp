// specaa diagnose, inside: the port itself. Its file is read within a size bound, wrapped in a
// compute shader of the kind's signature and compiled; what a port may not do (resources of its own,
// a large local array) is refused before the device sees it, and its run on the device is timed.
#pragma once

#include "common/error.hpp"
#include "diagnose/diagnose.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace specaa::diagnosis {

// The file's text; one line for a file that is missing, not a file, unreadable or over 1 MiB.
[[nodiscard]] std::string readPortFile(const std::filesystem::path& path);

// The FunctionSpec of the kind's signature (what the wrapper generator needs), and its text for messages.
[[nodiscard]] FunctionSpec portSpec(const DiagnoseOptions& o);
[[nodiscard]] std::string signatureText(const DiagnoseOptions& o);

// What the port may not do (resources of its own, too much local storage): said as such, not
// rewrapped as a signature mismatch.
struct PortRefused : Error {
    using Error::Error;
};

// The wrapped port as SPIR-V. Throws one line for a file that does not compile, lacks the entry or
// has another signature, and PortRefused for what a port may not do.
[[nodiscard]] std::vector<std::uint32_t> compilePort(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::string& portText);

// The port's pipeline and dispatch run under a deadline (--time-limit, 60 s by default): a loop
// without end (or a compile that does not finish) on a CPU driver never returns, and on a GPU ends
// in a lost device. Past it the process says so in one line and exits 2 (a device call cannot be
// abandoned from another thread).
class Deadline {
public:
    Deadline(const DiagnoseOptions& o, std::size_t inputs);
    Deadline(const Deadline&) = delete;
    Deadline& operator=(const Deadline&) = delete;
    ~Deadline();

private:
    void watch();
    std::chrono::seconds seconds_;
    std::string message_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool done_ = false;
    std::thread thread_;
};

} // namespace specaa::diagnosis
