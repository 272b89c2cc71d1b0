// Inputs for the conformance run: named extreme cases (CONFORMANCE.md's table) and seeded random
// inputs, all as float32 values (the target format) in the wrapper's flat layout.
#pragma once

#include "catalogue/functions.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace specaa {

struct ExtremeCase {
    std::string label;         // e.g. "dndx.x=1e+19"
    std::vector<float> values; // inputStride() floats
};

[[nodiscard]] std::vector<ExtremeCase> extremeCases(const FunctionSpec& spec);

// Fills count * inputStride() floats with random inputs number first .. first + count - 1 of the
// stream for (spec, seed); the same numbers give the same inputs on every machine.
void randomInputs(const FunctionSpec& spec, std::uint64_t seed, std::uint64_t first, std::size_t count, float* out);

// True when every value is finite: only then does the gate apply (non-finite operands are
// undefined without SignedZeroInfNanPreserve).
[[nodiscard]] bool allFinite(const float* values, int count);

} // namespace specaa
