// Static cost of a SPIR-V module after SPIRV-Tools' performance passes (spirv::optimizeForPerformance,
// what `spirv-opt -O` runs), counted per float width: how much of a function runs in fp16, how much
// in fp32, and how many conversions sit between them.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace specaa {

struct FloatOperationCounts {
    // Float arithmetic, GLSL.std.450 calls, comparisons and selects, by the width they compute in
    // (a comparison by its operands' width). A vector operation counts once.
    int fp16 = 0;
    int fp32 = 0;
    int conversions = 0; // OpFConvert of a computed value, either way
    // OpFConvert of a constant: a driver folds it, but the SPIRV-Tools of Debian 12 (2023.1) does
    // not, so it is counted apart.
    int constantConversions = 0;
    int relaxed = 0;                       // of the fp32 ones, those decorated RelaxedPrecision
    std::map<std::string, int> fp32ByName; // "Sqrt": 2, "FMul": 1, ...: which operations ran in fp32
    std::map<std::string, int> fp16ByName;
};

// Counts the float operations of an (already optimised) module. Integer arithmetic, loads, stores
// and composite moves are not counted: in a wrapper they are the harness's, not the function's.
[[nodiscard]] FloatOperationCounts countFloatOperations(const std::vector<std::uint32_t>& spirv);

} // namespace specaa
