#include "common/command.hpp"

#include "common/error.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <iostream>

namespace specaa {

const CLI::Validator& nonEmpty()
{
    static const CLI::Validator validator([](const std::string& value) { return value.empty() ? std::string("an empty value") : std::string(); },
                                          "NONEMPTY");
    return validator;
}

std::uint64_t parseWholeNumber(const std::string& option, const std::string& text, std::uint64_t maximum)
{
    auto refuse = [&] { return Error(option + ": " + quoteBounded(text) + " is not a whole number from 0 to " + std::to_string(maximum)); };
    std::string digits;
    long long exponent = 0; // value = digits * 10^exponent
    std::size_t i = 0;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) digits += text[i];
    if (i < text.size() && text[i] == '.') {
        for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i, --exponent) digits += text[i];
    }
    if (digits.empty()) throw refuse();
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        ++i;
        if (i < text.size() && text[i] == '+') ++i;
        long long written = 0;
        const auto [end, error] = std::from_chars(text.data() + i, text.data() + text.size(), written);
        if (error != std::errc{} || end == text.data() + i || written > 64) throw refuse();
        exponent += written;
        i = static_cast<std::size_t>(end - text.data());
    }
    if (i != text.size()) throw refuse();
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
    for (; exponent < 0; ++exponent) {
        if (digits.back() != '0') throw refuse(); // a fraction
        digits.pop_back();
        if (digits.empty()) digits = "0";
    }
    if (digits != "0") digits.append(static_cast<std::size_t>(exponent), '0');
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error != std::errc{} || end != digits.data() + digits.size() || value > maximum) throw refuse();
    return value;
}

void checkReportPath(const std::string& option, const std::string& path)
{
    namespace fs = std::filesystem;
    const std::string shown = quoteBounded(path, 120);
    std::error_code error;
    if (fs::is_directory(path, error)) throw Error(option + " " + shown + " is a directory");
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    if (!fs::is_directory(parent, error)) throw Error(option + " " + shown + ": its folder does not exist");
    const bool exists = fs::exists(path, error);
    if (access(exists ? path.c_str() : parent.c_str(), W_OK) != 0) throw Error(option + " " + shown + ": not writable");
}

bool writeReport(const std::function<void()>& write)
{
    try {
        write();
        return true;
    } catch (const std::exception& e) {
        std::cerr << "specaa: error: " << boundedLine(e.what()) << "\n";
        return false;
    }
}

} // namespace specaa
