// One error type for everything a user can get wrong: a one-line message, a non-zero exit.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace specaa {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A user-supplied value as an error message may quote it: on one line and at most `limit`
// characters (longer text is cut and marked), so that no input can make an error unbounded.
[[nodiscard]] inline std::string quoteBounded(std::string_view text, std::size_t limit = 40)
{
    std::string quoted = "'";
    for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        quoted += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    quoted += text.size() > limit ? "'... (" + std::to_string(text.size()) + " characters)" : "'";
    return quoted;
}

// A path as a message may name it: one line, at most `limit` characters with the tail kept (the
// file's name is what tells it apart).
[[nodiscard]] inline std::string pathForMessage(const std::string& path, std::size_t limit = 80)
{
    std::string text = path.size() > limit ? "..." + path.substr(path.size() - (limit - 3)) : path;
    for (char& c : text) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    return text;
}

// A message from a tool (a compiler's diagnostic, a library's exception) cut to one bounded line.
[[nodiscard]] inline std::string boundedLine(std::string_view text, std::size_t limit = 300)
{
    std::string line;
    for (std::size_t i = 0; i < text.size() && line.size() < limit; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        line += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    if (text.size() > limit) line += "...";
    return line;
}

} // namespace specaa
