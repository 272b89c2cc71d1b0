// How every command of the specaa CLI is registered: a module adds its CLI11 subcommand with the
// options it reads, and returns what runs once they are parsed. main.cpp holds one table of these.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace CLI {
class App;
class Validator;
} // namespace CLI

namespace specaa {

inline constexpr int kExitPassed = 0;
inline constexpr int kExitFailed = 1; // a conformance failure or a validation message
inline constexpr int kExitError = 2;  // usage or set-up error: one line on stderr

struct Command {
    CLI::App* subcommand = nullptr; // parsed when the user named it
    std::function<int()> run;       // the exit status; may throw specaa::Error (main prints one line)
};

// Rejects an empty option value ("--json ''").
[[nodiscard]] const CLI::Validator& nonEmpty();

// A whole number written as digits ("1048576") or in exponent form ("1e6", "2.5e3"), exactly;
// nothing is wrapped, truncated or rounded: a sign, a fraction or a value above `maximum` is refused.
[[nodiscard]] std::uint64_t parseWholeNumber(const std::string& option, const std::string& text, std::uint64_t maximum);

// Report files are checked before any device work, so that a bad path never costs a whole run (and
// never hides its verdict); the file itself is written at the end.
void checkReportPath(const std::string& option, const std::string& path);

// Writes one report; a failure is one line on stderr and false, and does not stop the other report.
[[nodiscard]] bool writeReport(const std::function<void()>& write);

} // namespace specaa
