#include "catalogue/eval_input.hpp"

#include "common/error.hpp"
#include "common/files.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>

namespace specaa {

namespace {

// Longest number and string tokens accepted: far beyond any float's decimal form, and small
// enough that nothing in the file can make the parser buffer grow without bound.
constexpr std::size_t kMaxNumberChars = 256;
constexpr std::size_t kMaxStringChars = 64;

struct TokenTooLong {
    const char* what;
    std::size_t limit;
};

// Watches the bytes the parser reads, outside string literals, for the one fact its integer
// events lose: the sign of the token "-0". Also bounds the length of every token.
class TokenWatcher {
public:
    void feed(char c)
    {
        if (inString_) {
            if (++stringLength_ > kMaxStringChars) throw TokenTooLong{"string", kMaxStringChars};
            if (escaped_)
                escaped_ = false;
            else if (c == '\\')
                escaped_ = true;
            else if (c == '"')
                inString_ = false;
            return;
        }
        if (inNumber_) {
            if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-') {
                if (++numberLength_ > kMaxNumberChars) throw TokenTooLong{"number", kMaxNumberChars};
                return;
            }
            inNumber_ = false;
        }
        if (c == '"') {
            inString_ = true;
            stringLength_ = 0;
        } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
            inNumber_ = true;
            numberLength_ = 1;
            lastNumberNegative_ = c == '-';
        }
    }
    // The number token just parsed began with a minus sign.
    [[nodiscard]] bool lastNumberNegative() const { return lastNumberNegative_; }

private:
    bool inString_ = false, escaped_ = false, inNumber_ = false, lastNumberNegative_ = false;
    std::size_t stringLength_ = 0, numberLength_ = 0;
};

// An input iterator over a stream that shows every byte to a TokenWatcher as the parser reads it.
class WatchedIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = char;

    WatchedIterator() = default;
    WatchedIterator(std::istreambuf_iterator<char> position, TokenWatcher* watcher) : position_(position), watcher_(watcher) {}
    char operator*() const { return *position_; }
    WatchedIterator& operator++()
    {
        watcher_->feed(*position_);
        ++position_;
        return *this;
    }
    bool operator==(const WatchedIterator& other) const { return position_ == other.position_; }
    bool operator!=(const WatchedIterator& other) const { return !(*this == other); }

private:
    std::istreambuf_iterator<char> position_;
    TokenWatcher* watcher_ = nullptr;
};

// SAX events -> flat argument values. Depth 1 is the list of inputs, 2 one input's arguments,
// 3 one vector argument's components; nothing deeper is read.
class InputHandler {
public:
    InputHandler(const FunctionSpec& spec, const FloatFormat& format, const char* formatName, std::size_t maxInputs, const TokenWatcher& watcher,
                 EvalInputs& out)
        : spec_(spec), format_(format), formatName_(formatName), maxInputs_(maxInputs), watcher_(watcher), out_(out)
    {}

    [[nodiscard]] const std::string& error() const { return error_; }
    [[nodiscard]] std::string where() const
    {
        if (depth_ < 2) return "";
        std::string text = "input " + std::to_string(out_.count - 1);
        if (argument_ < spec_.args.size()) text += ", argument " + spec_.args[argument_].name;
        if (depth_ == 3) {
            // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
            text += '[';
            text += std::to_string(component_);
            text += ']';
        }
        return text;
    }

    bool null() { return fail("expected a number, got null"); }
    bool boolean(bool) { return fail("expected a number, got true or false"); }
    bool binary(nlohmann::json::binary_t&) { return fail("expected a number"); }
    bool start_object(std::size_t) { return fail("expected " + std::string(depth_ == 0 ? "an array of inputs" : "a number") + ", got an object"); }
    bool key(std::string&) { return false; }
    bool end_object() { return false; }
    bool number_integer(std::int64_t value)
    {
        // "-0" arrives as the integer 0: the watcher saw its sign.
        const double written = (value == 0 && watcher_.lastNumberNegative()) ? -0.0 : static_cast<double>(value);
        return number(written, false);
    }
    bool number_unsigned(std::uint64_t value) { return number(static_cast<double>(value), false); }
    bool number_float(double value, const std::string& text)
    {
        // A nonzero number too small for a double reads as 0: still a value the file did not say.
        const bool underflowed = value == 0.0 && text.find_first_of("123456789") < text.find_first_of("eE");
        return number(value, underflowed);
    }
    bool string(std::string& text)
    {
        if (text == "NaN" || text == "nan") return number(std::numeric_limits<double>::quiet_NaN(), false);
        if (text == "Inf" || text == "inf" || text == "+Inf") return number(std::numeric_limits<double>::infinity(), false);
        if (text == "-Inf" || text == "-inf") return number(-std::numeric_limits<double>::infinity(), false);
        return fail("expected a number (or \"NaN\", \"Inf\", \"-Inf\"), got the string " + quoteBounded(text));
    }
    bool start_array(std::size_t)
    {
        switch (depth_) {
        case 0:
            break;
        case 1:
            if (out_.count == maxInputs_) {
                return fail("more than " + std::to_string(maxInputs_) + " inputs, the most one evaluation takes (specaa conform runs more)");
            }
            ++out_.count;
            out_.changed.push_back(false);
            argument_ = 0;
            break;
        case 2:
            if (argument_ >= spec_.args.size()) return fail(tooManyArguments());
            if (spec_.args[argument_].width == 1) return fail("expected a number, got an array");
            component_ = 0;
            break;
        default:
            if (argument_ < spec_.args.size() && spec_.args[argument_].domain == Domain::Alpha2Matrix) {
                return fail("nested deeper than a matrix argument: a symmetric 2x2 matrix is 3 numbers [xx, xy, yy], not rows");
            }
            return fail("nested deeper than a vector argument");
        }
        ++depth_;
        return true;
    }
    bool end_array()
    {
        switch (depth_) {
        case 3: {
            const int width = spec_.args[argument_].width;
            if (component_ != width) {
                --depth_; // the message is about the whole vector, not one component
                const bool matrix = spec_.args[argument_].domain == Domain::Alpha2Matrix;
                return fail("expected an array of " + std::to_string(width) + " numbers" +
                            (matrix ? " (a symmetric 2x2 matrix as [xx, xy, yy])" : "") + ", got " + std::to_string(component_));
            }
            ++argument_;
            break;
        }
        case 2:
            if (argument_ != spec_.args.size()) {
                return fail("expected " + std::to_string(spec_.args.size()) + " arguments for " + spec_.name + ", got " + std::to_string(argument_));
            }
            break;
        default:
            break;
        }
        --depth_;
        return true;
    }
    bool parse_error(std::size_t position, const std::string& lastToken, const nlohmann::detail::exception& exception)
    {
        constexpr int kNumberOverflow = 406; // nlohmann::json's id for a number beyond double
        if (exception.id == kNumberOverflow) return fail(beyondRange(lastToken));
        return fail("invalid JSON near byte " + std::to_string(position) + ": " + boundedLine(exception.what(), 160));
    }

private:
    bool fail(std::string message)
    {
        const std::string place = where();
        error_ = place.empty() ? std::move(message) : place + ": " + message;
        return false;
    }
    [[nodiscard]] std::string tooManyArguments() const
    {
        return "more than the " + std::to_string(spec_.args.size()) + " arguments of " + spec_.name;
    }
    [[nodiscard]] std::string beyondRange(const std::string& written) const
    {
        char largest[32];
        std::snprintf(largest, sizeof largest, "%g", format_.maxFinite());
        return quoteBounded(written) + " is beyond the " + formatName_ + " range (largest finite " + largest + "); write \"Inf\" for infinity";
    }

    bool number(double written, bool underflowed)
    {
        if (depth_ == 0) return fail("expected an array of inputs, got a number");
        if (depth_ == 1) return fail("expected an array of the arguments of " + spec_.name + ", got a number");
        if (depth_ == 2) {
            if (argument_ >= spec_.args.size()) return fail(tooManyArguments());
            const int width = spec_.args[argument_].width;
            if (width != 1) return fail("expected an array of " + std::to_string(width) + " numbers, got a number");
        } else if (component_ >= spec_.args[argument_].width) {
            const bool matrix = spec_.args[argument_].domain == Domain::Alpha2Matrix;
            return fail("more than " + std::to_string(spec_.args[argument_].width) + " numbers" +
                        (matrix ? " (a symmetric 2x2 matrix is [xx, xy, yy])" : ""));
        }
        // Rounded in double, to nearest: no float conversion of an out-of-range value (undefined in C++).
        const double rounded = format_.roundNearest(written);
        if (std::isinf(rounded) && std::isfinite(written)) {
            char text[32];
            std::snprintf(text, sizeof text, "%.9g", written);
            return fail(beyondRange(text));
        }
        const auto used = static_cast<float>(rounded); // exact: a value of the format, which float holds
        if (underflowed || (!std::isnan(written) && static_cast<double>(used) != written)) out_.changed.back() = true;
        out_.values.push_back(used);
        if (depth_ == 2)
            ++argument_;
        else
            ++component_;
        return true;
    }

    const FunctionSpec& spec_;
    const FloatFormat& format_;
    const char* formatName_;
    std::size_t maxInputs_;
    const TokenWatcher& watcher_;
    EvalInputs& out_;
    int depth_ = 0;
    std::size_t argument_ = 0;
    int component_ = 0;
    std::string error_;
};

} // namespace

EvalInputs readEvalInputs(const std::filesystem::path& path, const FunctionSpec& spec, const FloatFormat& format, const char* formatName,
                          std::size_t maxInputs)
{
    const std::string shownPath = quoteBounded(path.string(), 120);
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) throw Error("--input " + shownPath + " is a directory, not a JSON file");
    // A FIFO or device would block or never end: only a regular file is read (its size is bounded
    // by the input count's limit as it is parsed).
    requireRegularFile("--input", path, std::numeric_limits<std::uintmax_t>::max());
    std::ifstream file(path, std::ios::binary);
    if (!file) throw Error("--input: cannot open " + path.string().substr(0, 200));

    EvalInputs inputs;
    TokenWatcher watcher;
    InputHandler handler(spec, format, formatName, maxInputs, watcher, inputs);
    bool parsed = false;
    try {
        parsed = nlohmann::json::sax_parse(WatchedIterator(std::istreambuf_iterator<char>(file), &watcher),
                                           WatchedIterator(std::istreambuf_iterator<char>(), &watcher), &handler);
    } catch (const TokenTooLong& tooLong) {
        const std::string place = handler.where();
        throw Error("--input " + shownPath + ": " + (place.empty() ? "" : place + ": ") + "a " + tooLong.what + " token longer than " +
                    std::to_string(tooLong.limit) + " characters");
    }
    if (!parsed) throw Error("--input " + shownPath + ": " + handler.error());
    if (file.bad()) throw Error("--input " + shownPath + ": read error");
    if (inputs.count == 0) throw Error("--input " + shownPath + ": no inputs (an empty array checks nothing)");
    return inputs;
}

} // namespace specaa
