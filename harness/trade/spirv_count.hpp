// specaa trade: static cost of a shader, counted in its SPIR-V after `spirv-opt -O`.
#pragma once

#include "gpu/instruction_classes.hpp"

#include <cstdint>
#include <vector>

namespace specaa::trade {

using specaa::classClocksPerPixel;
using specaa::classRateNames;
using specaa::ClassRates;
using specaa::classRatesByName;
using specaa::InstructionClasses;

struct InstructionCounts {
    int arithmetic = 0;         // float/int arithmetic, GLSL.std.450 calls, comparisons and selects, conversions and bitcasts
    int derivatives = 0;        // OpDPdx ... OpFwidthCoarse
    int quad = 0;               // OpGroupNonUniformQuadBroadcast, OpGroupNonUniformQuadSwap (the compute pass's differences)
    int total = 0;              // every instruction of the optimised module
    InstructionClasses classes; // by unit (gpu/instruction_classes.hpp)
};

// Runs SPIRV-Tools' performance passes (what `spirv-opt -O` runs) on a module and counts its
// instructions. Throws specaa::Error when the optimiser refuses the module.
[[nodiscard]] InstructionCounts countOptimizedInstructions(const std::vector<std::uint32_t>& spirv);

} // namespace specaa::trade
