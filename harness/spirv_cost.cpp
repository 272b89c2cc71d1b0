#include "spirv_cost.hpp"

#include "error.hpp"

#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>

#include <memory>
#include <unordered_map>
#include <unordered_set>

namespace specaa {

namespace {

// Opcode numbers from the SPIR-V 1.6 unified grammar.
constexpr std::uint32_t kOpConstant = 43, kOpConstantComposite = 44, kOpExtInst = 12, kOpTypeFloat = 22, kOpTypeVector = 23, kOpTypeMatrix = 24;
constexpr std::uint32_t kOpDecorate = 71, kDecorationRelaxedPrecision = 0;
constexpr std::uint32_t kOpFConvert = 115, kOpSelect = 169;
constexpr std::uint32_t kFirstArithmetic = 126, kLastArithmetic = 152; // OpSNegate .. OpSMulExtended
constexpr std::uint32_t kFirstComparison = 164, kLastComparison = 191; // OpLogicalEqual .. OpFUnordGreaterThanEqual

std::string coreName(std::uint32_t opcode)
{
    static const std::unordered_map<std::uint32_t, const char*> names{
        {127, "FNegate"}, {129, "FAdd"}, {131, "FSub"}, {133, "FMul"}, {136, "FDiv"}, {140, "FRem"}, {141, "FMod"},
        {142, "VectorTimesScalar"}, {143, "MatrixTimesScalar"}, {144, "VectorTimesMatrix"}, {145, "MatrixTimesVector"},
        {146, "MatrixTimesMatrix"}, {147, "OuterProduct"}, {148, "Dot"}, {169, "Select"}, {180, "FOrdEqual"},
        {181, "FUnordEqual"}, {182, "FOrdNotEqual"}, {183, "FUnordNotEqual"}, {184, "FOrdLessThan"}, {185, "FUnordLessThan"},
        {186, "FOrdGreaterThan"}, {187, "FUnordGreaterThan"}, {188, "FOrdLessThanEqual"}, {189, "FUnordLessThanEqual"},
        {190, "FOrdGreaterThanEqual"}, {191, "FUnordGreaterThanEqual"}};
    auto found = names.find(opcode);
    return found != names.end() ? found->second : "Op" + std::to_string(opcode);
}

std::string glslStd450Name(std::uint32_t instruction)
{
    static const std::unordered_map<std::uint32_t, const char*> names{
        {4, "FAbs"}, {6, "FSign"}, {8, "Floor"}, {9, "Ceil"}, {10, "Fract"}, {26, "Pow"}, {27, "Exp"}, {28, "Log"},
        {31, "Sqrt"}, {32, "InverseSqrt"}, {37, "FMin"}, {40, "FMax"}, {43, "FClamp"}, {46, "FMix"}, {48, "Step"},
        {49, "SmoothStep"}, {50, "Fma"}, {66, "Length"}, {67, "Distance"}, {68, "Cross"}, {69, "Normalize"},
        {79, "NMin"}, {80, "NMax"}, {81, "NClamp"}};
    auto found = names.find(instruction);
    return found != names.end() ? found->second : "GLSL.std.450 #" + std::to_string(instruction);
}

struct ParseState {
    std::unordered_map<std::uint32_t, std::uint32_t> floatWidthOfType; // scalar, vector or matrix type -> float width
    std::unordered_map<std::uint32_t, std::uint32_t> typeOfValue;
    std::unordered_set<std::uint32_t> constants;
    std::unordered_set<std::uint32_t> relaxedIds; // decorations come before the code that uses them
    FloatOperationCounts counts;

    std::uint32_t widthOfValue(std::uint32_t id) const
    {
        auto type = typeOfValue.find(id);
        if (type == typeOfValue.end()) return 0;
        auto width = floatWidthOfType.find(type->second);
        return width == floatWidthOfType.end() ? 0 : width->second;
    }
    void add(std::uint32_t width, const std::string& name, std::uint32_t resultId)
    {
        if (width == 16) {
            ++counts.fp16;
            ++counts.fp16ByName[name];
        } else if (width == 32) {
            ++counts.fp32;
            ++counts.fp32ByName[name];
            if (relaxedIds.count(resultId)) ++counts.relaxed;
        }
    }
};

spv_result_t onInstruction(void* userData, const spv_parsed_instruction_t* instruction)
{
    ParseState& state = *static_cast<ParseState*>(userData);
    const std::uint32_t opcode = instruction->opcode;
    const std::uint32_t* words = instruction->words;
    if (opcode == kOpTypeFloat) state.floatWidthOfType[words[1]] = words[2];
    if (opcode == kOpTypeVector || opcode == kOpTypeMatrix) {
        auto component = state.floatWidthOfType.find(words[2]);
        if (component != state.floatWidthOfType.end()) state.floatWidthOfType[words[1]] = component->second;
    }
    if (instruction->result_id != 0 && instruction->type_id != 0) state.typeOfValue[instruction->result_id] = instruction->type_id;
    if (opcode == kOpConstant || opcode == kOpConstantComposite) state.constants.insert(instruction->result_id);
    if (opcode == kOpDecorate && words[2] == kDecorationRelaxedPrecision) state.relaxedIds.insert(words[1]);
    if (instruction->type_id == 0) return SPV_SUCCESS;
    const auto resultWidth = [&] {
        auto width = state.floatWidthOfType.find(instruction->type_id);
        return width == state.floatWidthOfType.end() ? 0U : width->second;
    };
    if (opcode == kOpFConvert) {
        ++(state.constants.count(words[3]) ? state.counts.constantConversions : state.counts.conversions);
    } else if (opcode == kOpExtInst && instruction->ext_inst_type == SPV_EXT_INST_TYPE_GLSL_STD_450) {
        state.add(resultWidth(), glslStd450Name(words[4]), instruction->result_id);
    } else if ((opcode >= kFirstArithmetic && opcode <= kLastArithmetic) || opcode == kOpSelect) {
        state.add(resultWidth(), coreName(opcode), instruction->result_id);
    } else if (opcode >= kFirstComparison && opcode <= kLastComparison) {
        state.add(state.widthOfValue(words[3]), coreName(opcode), instruction->result_id); // words: opcode, type, result, operand 1
    }
    return SPV_SUCCESS;
}

} // namespace

std::vector<std::uint32_t> optimizeForPerformance(const std::vector<std::uint32_t>& spirv)
{
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_2);
    optimizer.RegisterPerformancePasses();
    std::vector<std::uint32_t> optimized;
    if (!optimizer.Run(spirv.data(), spirv.size(), &optimized)) throw Error("internal: spirv-opt -O refused a module");
    return optimized;
}

FloatOperationCounts countFloatOperations(const std::vector<std::uint32_t>& spirv)
{
    std::unique_ptr<spv_context_t, decltype(&spvContextDestroy)> context(spvContextCreate(SPV_ENV_VULKAN_1_2), spvContextDestroy);
    ParseState state;
    spv_diagnostic diagnostic = nullptr;
    const spv_result_t result =
        spvBinaryParse(context.get(), &state, spirv.data(), spirv.size(), nullptr, onInstruction, &diagnostic);
    std::string message = diagnostic && diagnostic->error ? diagnostic->error : "";
    spvDiagnosticDestroy(diagnostic);
    if (result != SPV_SUCCESS) throw Error("internal: SPIR-V that SPIRV-Tools cannot parse: " + message);
    return state.counts;
}

} // namespace specaa
