// The input file of `specaa eval`: a JSON array of inputs, each an array of the function's
// arguments in order (vectors as arrays of numbers; "NaN", "Inf", "-Inf" as strings).
#pragma once

#include "catalogue/functions.hpp"

#include <cstddef>
#include <filesystem>
#include <vector>

namespace specaa {

struct EvalInputs {
    std::size_t count = 0;
    std::vector<float> values; // count * inputStride(), each a value of the target format
    std::vector<bool> changed; // per input: some value used differs from the one written (rounded)
};

// Reads `path` as it streams (a SAX parse, no document in memory): memory is the values alone.
// Every number is converted to `format` once, to nearest: a finite number beyond the format's
// range is refused (never turned into Inf), one the format cannot hold exactly is used rounded and
// its input marked in `changed`, and -0 stays -0. Structure errors, more than `maxInputs` inputs
// (found as soon as the next one starts), an empty array, over-long tokens and nesting deeper than
// the arguments need are refused with one line naming the input and argument; the error quotes at
// most a few dozen characters of the file.
[[nodiscard]] EvalInputs readEvalInputs(const std::filesystem::path& path, const FunctionSpec& spec, const FloatFormat& format,
                                        const char* formatName, std::size_t maxInputs);

} // namespace specaa
