#include "trade/spirv_count.hpp"

#include "gpu/spirv.hpp"

namespace specaa::trade {

namespace {

bool within(spv::Op opcode, spv::Op first, spv::Op last) { return opcode >= first && opcode <= last; }

} // namespace

InstructionCounts countOptimizedInstructions(const std::vector<std::uint32_t>& module)
{
    InstructionCounts counts;
    const std::vector<std::uint32_t> optimized = spirv::optimizeForPerformance(module);
    spirv::forEachInstruction(optimized, [&](const spirv::Instruction& instruction) {
        const spv::Op opcode = instruction.opcode;
        ++counts.total;
        if (opcode == spv::OpExtInst || within(opcode, spv::OpConvertFToU, spv::OpBitcast) || within(opcode, spv::OpSNegate, spv::OpSMulExtended) ||
            within(opcode, spv::OpLogicalEqual, spv::OpFUnordGreaterThanEqual)) {
            ++counts.arithmetic;
        }
        if (within(opcode, spv::OpDPdx, spv::OpFwidthCoarse)) ++counts.derivatives;
        if (opcode == spv::OpGroupNonUniformQuadBroadcast || opcode == spv::OpGroupNonUniformQuadSwap) ++counts.quad;
    });
    counts.classes = classifyInstructions(optimized);
    return counts;
}

} // namespace specaa::trade
