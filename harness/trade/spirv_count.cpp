#include "trade/spirv_count.hpp"

#include "error.hpp"
#include "spirv_cost.hpp"

namespace specaa::trade {

namespace {

// Opcode numbers from the SPIR-V 1.6 unified grammar.
constexpr std::uint32_t kOpExtInst = 12;
constexpr std::uint32_t kFirstConversion = 109, kLastConversion = 124;      // OpConvertFToU .. OpSatConvertUToS
constexpr std::uint32_t kFirstArithmetic = 126, kLastArithmetic = 152;      // OpSNegate .. OpSMulExtended
constexpr std::uint32_t kFirstComparison = 164, kLastComparison = 191;      // OpLogicalEqual .. OpFUnordGreaterThanEqual
constexpr std::uint32_t kFirstDerivative = 207, kLastDerivative = 215;      // OpDPdx .. OpFwidthCoarse

bool within(std::uint32_t opcode, std::uint32_t lo, std::uint32_t hi) { return opcode >= lo && opcode <= hi; }

} // namespace

InstructionCounts countOptimizedInstructions(const std::vector<std::uint32_t>& spirv)
{
    const std::vector<std::uint32_t> optimized = optimizeForPerformance(spirv);
    InstructionCounts counts;
    for (std::size_t at = 5; at < optimized.size();) {
        const std::uint32_t wordCount = optimized[at] >> 16, opcode = optimized[at] & 0xffffU;
        if (wordCount == 0) throw Error("internal: malformed optimised SPIR-V");
        ++counts.total;
        if (opcode == kOpExtInst || within(opcode, kFirstConversion, kLastConversion) ||
            within(opcode, kFirstArithmetic, kLastArithmetic) || within(opcode, kFirstComparison, kLastComparison)) {
            ++counts.arithmetic;
        }
        if (within(opcode, kFirstDerivative, kLastDerivative)) ++counts.derivatives;
        at += wordCount;
    }
    return counts;
}

} // namespace specaa::trade
