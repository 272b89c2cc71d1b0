#include "float_controls.hpp"

#include "error.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <string>

namespace specaa {

namespace {

constexpr std::uint32_t kOpExtension = 10;
constexpr std::uint32_t kOpEntryPoint = 15;
constexpr std::uint32_t kOpExecutionMode = 16;
constexpr std::uint32_t kOpCapability = 17;
constexpr std::uint32_t kCapabilitySignedZeroInfNanPreserve = 4466;
constexpr std::uint32_t kExecutionModeSignedZeroInfNanPreserve = 4461;
constexpr std::size_t kHeaderWords = 5;

std::uint32_t instruction(std::uint32_t wordCount, std::uint32_t opcode) { return (wordCount << 16) | opcode; }

std::vector<std::uint32_t> literalString(const std::string& text)
{
    std::vector<std::uint32_t> words((text.size() + 4) / 4, 0); // nul-terminated, padded to words
    std::memcpy(words.data(), text.data(), text.size());
    return words;
}

// Calls visit(at, opcode, wordCount) for every instruction after the header; refuses what is not a
// well-formed module.
template <class Visit> void forEachInstruction(const std::vector<std::uint32_t>& spirv, Visit visit)
{
    if (spirv.size() < kHeaderWords || spirv[0] != 0x07230203) throw Error("internal: not a SPIR-V module");
    for (std::size_t at = kHeaderWords; at < spirv.size();) {
        const std::uint32_t wordCount = spirv[at] >> 16;
        if (wordCount == 0 || at + wordCount > spirv.size()) throw Error("internal: malformed SPIR-V module");
        visit(at, spirv[at] & 0xffffU, wordCount);
        at += wordCount;
    }
}

} // namespace

std::vector<std::uint32_t> withSignedZeroInfNanPreserve(const std::vector<std::uint32_t>& spirv, const std::vector<std::uint32_t>& widths)
{
    std::size_t afterCapabilities = kHeaderWords; // capabilities come first, then extensions
    std::size_t afterExtensions = 0;
    std::size_t afterEntryPoints = 0;
    std::vector<std::uint32_t> entryPoints;
    forEachInstruction(spirv, [&](std::size_t at, std::uint32_t opcode, std::uint32_t wordCount) {
        if (opcode == kOpCapability) afterCapabilities = at + wordCount;
        if (opcode == kOpExtension) afterExtensions = at + wordCount;
        if (opcode == kOpEntryPoint) {
            entryPoints.push_back(spirv[at + 2]);
            afterEntryPoints = at + wordCount;
        }
    });
    if (entryPoints.empty()) throw Error("internal: SPIR-V module without an entry point");

    std::vector<std::uint32_t> modes;
    for (std::uint32_t entry : entryPoints) {
        for (std::uint32_t width : widths) {
            modes.insert(modes.end(), {instruction(4, kOpExecutionMode), entry, kExecutionModeSignedZeroInfNanPreserve, width});
        }
    }
    if (afterExtensions == 0) afterExtensions = afterCapabilities;
    const std::vector<std::uint32_t> capability{instruction(2, kOpCapability), kCapabilitySignedZeroInfNanPreserve};
    const auto name = literalString("SPV_KHR_float_controls");
    std::vector<std::uint32_t> extension{instruction(static_cast<std::uint32_t>(1 + name.size()), kOpExtension)};
    extension.insert(extension.end(), name.begin(), name.end());

    auto copy = [&](std::vector<std::uint32_t>& to, std::size_t from, std::size_t until) {
        to.insert(to.end(), spirv.begin() + static_cast<std::ptrdiff_t>(from), spirv.begin() + static_cast<std::ptrdiff_t>(until));
    };
    std::vector<std::uint32_t> result;
    copy(result, 0, afterCapabilities);
    result.insert(result.end(), capability.begin(), capability.end());
    copy(result, afterCapabilities, afterExtensions);
    result.insert(result.end(), extension.begin(), extension.end());
    copy(result, afterExtensions, afterEntryPoints);
    result.insert(result.end(), modes.begin(), modes.end());
    result.insert(result.end(), spirv.begin() + static_cast<std::ptrdiff_t>(afterEntryPoints), spirv.end());
    return result;
}

std::vector<std::uint32_t> withNoContraction(const std::vector<std::uint32_t>& spirv)
{
    constexpr std::uint32_t kOpDecorate = 71;
    constexpr std::uint32_t kOpMemberDecorate = 72;
    constexpr std::uint32_t kDecorationNoContraction = 42;
    // OpFNegate, OpFAdd, OpFSub, OpFMul, OpFDiv, OpFRem, OpFMod, OpVectorTimesScalar,
    // OpMatrixTimesScalar, OpVectorTimesMatrix, OpMatrixTimesVector, OpMatrixTimesMatrix, OpDot.
    auto isArithmetic = [](std::uint32_t opcode) {
        constexpr std::uint32_t kOpcodes[] = {127, 129, 131, 133, 136, 140, 141, 142, 143, 144, 145, 146, 148};
        return std::find(std::begin(kOpcodes), std::end(kOpcodes), opcode) != std::end(kOpcodes);
    };
    std::size_t afterAnnotations = 0;
    std::size_t firstType = 0;
    std::vector<std::uint32_t> decorations;
    forEachInstruction(spirv, [&](std::size_t at, std::uint32_t opcode, std::uint32_t wordCount) {
        if (opcode == kOpDecorate || opcode == kOpMemberDecorate) afterAnnotations = at + wordCount;
        if (firstType == 0 && opcode >= 19 && opcode <= 39) firstType = at; // OpTypeVoid .. OpTypeForwardPointer
        if (isArithmetic(opcode) && wordCount >= 3) {
            decorations.insert(decorations.end(), {instruction(3, kOpDecorate), spirv[at + 2], kDecorationNoContraction});
        }
    });
    const std::size_t insertAt = afterAnnotations ? afterAnnotations : firstType;
    if (insertAt == 0) throw Error("internal: SPIR-V module without types");
    std::vector<std::uint32_t> result(spirv.begin(), spirv.begin() + static_cast<std::ptrdiff_t>(insertAt));
    result.insert(result.end(), decorations.begin(), decorations.end());
    result.insert(result.end(), spirv.begin() + static_cast<std::ptrdiff_t>(insertAt), spirv.end());
    return result;
}

} // namespace specaa
