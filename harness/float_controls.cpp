#include "float_controls.hpp"

#include "error.hpp"

#include <cstring>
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

} // namespace

std::vector<std::uint32_t> withSignedZeroInfNanPreserve(const std::vector<std::uint32_t>& spirv, const std::vector<std::uint32_t>& widths)
{
    if (spirv.size() < kHeaderWords || spirv[0] != 0x07230203) throw Error("internal: not a SPIR-V module");
    std::size_t afterCapabilities = kHeaderWords;
    std::size_t afterEntryPoints = 0;
    std::vector<std::uint32_t> entryPoints;
    for (std::size_t at = kHeaderWords; at < spirv.size();) {
        const std::uint32_t wordCount = spirv[at] >> 16;
        const std::uint32_t opcode = spirv[at] & 0xffffU;
        if (wordCount == 0 || at + wordCount > spirv.size()) throw Error("internal: malformed SPIR-V module");
        if (opcode == kOpCapability || opcode == kOpExtension) afterCapabilities = at + wordCount;
        if (opcode == kOpEntryPoint) {
            entryPoints.push_back(spirv[at + 2]);
            afterEntryPoints = at + wordCount;
        }
        at += wordCount;
    }
    if (entryPoints.empty()) throw Error("internal: SPIR-V module without an entry point");

    std::vector<std::uint32_t> modes;
    for (std::uint32_t entry : entryPoints) {
        for (std::uint32_t width : widths) {
            modes.insert(modes.end(), {instruction(4, kOpExecutionMode), entry, kExecutionModeSignedZeroInfNanPreserve, width});
        }
    }
    std::vector<std::uint32_t> header{instruction(2, kOpCapability), kCapabilitySignedZeroInfNanPreserve};
    const auto name = literalString("SPV_KHR_float_controls");
    header.push_back(instruction(static_cast<std::uint32_t>(1 + name.size()), kOpExtension));
    header.insert(header.end(), name.begin(), name.end());

    std::vector<std::uint32_t> result(spirv.begin(), spirv.begin() + static_cast<std::ptrdiff_t>(afterCapabilities));
    result.insert(result.end(), header.begin(), header.end());
    result.insert(result.end(), spirv.begin() + static_cast<std::ptrdiff_t>(afterCapabilities),
                  spirv.begin() + static_cast<std::ptrdiff_t>(afterEntryPoints));
    result.insert(result.end(), modes.begin(), modes.end());
    result.insert(result.end(), spirv.begin() + static_cast<std::ptrdiff_t>(afterEntryPoints), spirv.end());
    return result;
}

} // namespace specaa
