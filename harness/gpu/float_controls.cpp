#include "gpu/float_controls.hpp"

#include "common/error.hpp"
#include "gpu/spirv.hpp"

#include <algorithm>
#include <iterator>
#include <string>

namespace specaa {

using spirv::firstWord;
using spirv::forEachInstruction;
using spirv::Instruction;

std::vector<std::uint32_t> withSignedZeroInfNanPreserve(const std::vector<std::uint32_t>& module, const std::vector<std::uint32_t>& widths)
{
    std::size_t afterCapabilities = spirv::kHeaderWords; // capabilities come first, then extensions
    std::size_t afterExtensions = 0;
    std::size_t afterEntryPoints = 0;
    std::vector<std::uint32_t> entryPoints;
    forEachInstruction(module, [&](const Instruction& instruction) {
        const std::size_t after = instruction.at + instruction.wordCount;
        if (instruction.opcode == spv::OpCapability) afterCapabilities = after;
        if (instruction.opcode == spv::OpExtension) afterExtensions = after;
        if (instruction.opcode == spv::OpEntryPoint) {
            entryPoints.push_back(instruction.words[2]);
            afterEntryPoints = after;
        }
    });
    if (entryPoints.empty()) throw Error("internal: SPIR-V module without an entry point");

    std::vector<std::uint32_t> modes;
    for (std::uint32_t entry : entryPoints) {
        for (std::uint32_t width : widths) {
            modes.insert(modes.end(), {firstWord(4, spv::OpExecutionMode), entry, spv::ExecutionModeSignedZeroInfNanPreserve, width});
        }
    }
    if (afterExtensions == 0) afterExtensions = afterCapabilities;
    const std::vector<std::uint32_t> capability{firstWord(2, spv::OpCapability), spv::CapabilitySignedZeroInfNanPreserve};
    const auto name = spirv::literalString("SPV_KHR_float_controls");
    std::vector<std::uint32_t> extension{firstWord(static_cast<std::uint32_t>(1 + name.size()), spv::OpExtension)};
    extension.insert(extension.end(), name.begin(), name.end());

    auto copy = [&](std::vector<std::uint32_t>& to, std::size_t from, std::size_t until) {
        to.insert(to.end(), module.begin() + static_cast<std::ptrdiff_t>(from), module.begin() + static_cast<std::ptrdiff_t>(until));
    };
    std::vector<std::uint32_t> result;
    copy(result, 0, afterCapabilities);
    result.insert(result.end(), capability.begin(), capability.end());
    copy(result, afterCapabilities, afterExtensions);
    result.insert(result.end(), extension.begin(), extension.end());
    copy(result, afterExtensions, afterEntryPoints);
    result.insert(result.end(), modes.begin(), modes.end());
    result.insert(result.end(), module.begin() + static_cast<std::ptrdiff_t>(afterEntryPoints), module.end());
    return result;
}

std::vector<std::uint32_t> withNoContraction(const std::vector<std::uint32_t>& module)
{
    // The float arithmetic a compiler could fuse or rearrange.
    auto isArithmetic = [](spv::Op opcode) {
        constexpr spv::Op kOpcodes[] = {spv::OpFNegate,
                                        spv::OpFAdd,
                                        spv::OpFSub,
                                        spv::OpFMul,
                                        spv::OpFDiv,
                                        spv::OpFRem,
                                        spv::OpFMod,
                                        spv::OpVectorTimesScalar,
                                        spv::OpMatrixTimesScalar,
                                        spv::OpVectorTimesMatrix,
                                        spv::OpMatrixTimesVector,
                                        spv::OpMatrixTimesMatrix,
                                        spv::OpDot};
        return std::find(std::begin(kOpcodes), std::end(kOpcodes), opcode) != std::end(kOpcodes);
    };
    std::size_t afterAnnotations = 0;
    std::size_t firstType = 0;
    std::vector<std::uint32_t> decorations;
    forEachInstruction(module, [&](const Instruction& instruction) {
        const spv::Op opcode = instruction.opcode;
        if (opcode == spv::OpDecorate || opcode == spv::OpMemberDecorate) afterAnnotations = instruction.at + instruction.wordCount;
        if (firstType == 0 && opcode >= spv::OpTypeVoid && opcode <= spv::OpTypeForwardPointer) firstType = instruction.at;
        if (isArithmetic(opcode) && instruction.wordCount >= 3) {
            decorations.insert(decorations.end(), {firstWord(3, spv::OpDecorate), instruction.words[2], spv::DecorationNoContraction});
        }
    });
    const std::size_t insertAt = afterAnnotations ? afterAnnotations : firstType;
    if (insertAt == 0) throw Error("internal: SPIR-V module without types");
    std::vector<std::uint32_t> result(module.begin(), module.begin() + static_cast<std::ptrdiff_t>(insertAt));
    result.insert(result.end(), decorations.begin(), decorations.end());
    result.insert(result.end(), module.begin() + static_cast<std::ptrdiff_t>(insertAt), module.end());
    return result;
}

} // namespace specaa
