// HasResultAndType comes with the grammar's utility code, needed here only.
#define SPV_ENABLE_UTILITY_CODE 1
#include "gpu/spirv.hpp"

#include <spirv-tools/optimizer.hpp>

#include <cstring>

namespace specaa::spirv {

namespace {

// Generator ids from the Khronos registry (spir-v.xml, <ids type="vendor">).
constexpr std::uint32_t kGeneratorGlslang = 8;
constexpr std::uint32_t kGeneratorSlang = 40;

} // namespace

std::uint32_t Instruction::resultTypeId() const
{
    bool hasResult = false, hasResultType = false;
    spv::HasResultAndType(opcode, &hasResult, &hasResultType);
    return hasResultType && wordCount > 1 ? words[1] : 0;
}

std::uint32_t Instruction::resultId() const
{
    bool hasResult = false, hasResultType = false;
    spv::HasResultAndType(opcode, &hasResult, &hasResultType);
    const std::uint32_t word = hasResultType ? 2 : 1;
    return hasResult && wordCount > word ? words[word] : 0;
}

std::vector<std::uint32_t> literalString(const std::string& text)
{
    std::vector<std::uint32_t> words((text.size() + 4) / 4, 0);
    std::memcpy(words.data(), text.data(), text.size());
    return words;
}

std::string generatorName(const std::vector<std::uint32_t>& module)
{
    if (module.size() < kHeaderWords) throw Error("internal: not a SPIR-V module");
    const std::uint32_t generator = module[2] >> 16; // the low half is the tool's own version
    if (generator == kGeneratorGlslang) return "glslang";
    if (generator == kGeneratorSlang) return "slang";
    return "generator " + std::to_string(generator);
}

DerivativeCounts countDerivatives(const std::vector<std::uint32_t>& module)
{
    DerivativeCounts counts;
    forEachInstruction(module, [&](const Instruction& instruction) {
        switch (instruction.opcode) {
        case spv::OpDPdxFine:
        case spv::OpDPdyFine:
        case spv::OpFwidthFine:
            ++counts.fine;
            break;
        case spv::OpDPdxCoarse:
        case spv::OpDPdyCoarse:
        case spv::OpFwidthCoarse:
            ++counts.coarse;
            break;
        case spv::OpDPdx:
        case spv::OpDPdy:
        case spv::OpFwidth:
            ++counts.plain;
            break;
        default:
            break;
        }
    });
    return counts;
}

int noContractionCount(const std::vector<std::uint32_t>& module)
{
    int count = 0;
    forEachInstruction(module, [&](const Instruction& instruction) {
        if (instruction.opcode == spv::OpDecorate && instruction.wordCount >= 3 && instruction.words[2] == spv::DecorationNoContraction) {
            ++count;
        }
    });
    return count;
}

std::vector<std::uint32_t> optimizeForPerformance(const std::vector<std::uint32_t>& module)
{
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_2);
    optimizer.RegisterPerformancePasses();
    std::vector<std::uint32_t> optimized;
    if (!optimizer.Run(module.data(), module.size(), &optimized)) throw Error("internal: spirv-opt -O refused a module");
    return optimized;
}

} // namespace specaa::spirv
