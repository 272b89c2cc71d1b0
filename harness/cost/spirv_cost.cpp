#include "cost/spirv_cost.hpp"

#include "gpu/spirv.hpp"

#include <glslang/SPIRV/GLSL.std.450.h>

#include <cstring>
#include <unordered_map>
#include <unordered_set>

namespace specaa {

namespace {

std::string coreName(spv::Op opcode)
{
    static const std::unordered_map<spv::Op, const char*> names{{spv::OpFNegate, "FNegate"},
                                                                {spv::OpFAdd, "FAdd"},
                                                                {spv::OpFSub, "FSub"},
                                                                {spv::OpFMul, "FMul"},
                                                                {spv::OpFDiv, "FDiv"},
                                                                {spv::OpFRem, "FRem"},
                                                                {spv::OpFMod, "FMod"},
                                                                {spv::OpVectorTimesScalar, "VectorTimesScalar"},
                                                                {spv::OpMatrixTimesScalar, "MatrixTimesScalar"},
                                                                {spv::OpVectorTimesMatrix, "VectorTimesMatrix"},
                                                                {spv::OpMatrixTimesVector, "MatrixTimesVector"},
                                                                {spv::OpMatrixTimesMatrix, "MatrixTimesMatrix"},
                                                                {spv::OpOuterProduct, "OuterProduct"},
                                                                {spv::OpDot, "Dot"},
                                                                {spv::OpSelect, "Select"},
                                                                {spv::OpFOrdEqual, "FOrdEqual"},
                                                                {spv::OpFUnordEqual, "FUnordEqual"},
                                                                {spv::OpFOrdNotEqual, "FOrdNotEqual"},
                                                                {spv::OpFUnordNotEqual, "FUnordNotEqual"},
                                                                {spv::OpFOrdLessThan, "FOrdLessThan"},
                                                                {spv::OpFUnordLessThan, "FUnordLessThan"},
                                                                {spv::OpFOrdGreaterThan, "FOrdGreaterThan"},
                                                                {spv::OpFUnordGreaterThan, "FUnordGreaterThan"},
                                                                {spv::OpFOrdLessThanEqual, "FOrdLessThanEqual"},
                                                                {spv::OpFUnordLessThanEqual, "FUnordLessThanEqual"},
                                                                {spv::OpFOrdGreaterThanEqual, "FOrdGreaterThanEqual"},
                                                                {spv::OpFUnordGreaterThanEqual, "FUnordGreaterThanEqual"}};
    auto found = names.find(opcode);
    return found != names.end() ? found->second : "Op" + std::to_string(opcode);
}

std::string glslStd450Name(std::uint32_t instruction)
{
    static const std::unordered_map<std::uint32_t, const char*> names{{GLSLstd450FAbs, "FAbs"},
                                                                      {GLSLstd450FSign, "FSign"},
                                                                      {GLSLstd450Floor, "Floor"},
                                                                      {GLSLstd450Ceil, "Ceil"},
                                                                      {GLSLstd450Fract, "Fract"},
                                                                      {GLSLstd450Pow, "Pow"},
                                                                      {GLSLstd450Exp, "Exp"},
                                                                      {GLSLstd450Log, "Log"},
                                                                      {GLSLstd450Sqrt, "Sqrt"},
                                                                      {GLSLstd450InverseSqrt, "InverseSqrt"},
                                                                      {GLSLstd450FMin, "FMin"},
                                                                      {GLSLstd450FMax, "FMax"},
                                                                      {GLSLstd450FClamp, "FClamp"},
                                                                      {GLSLstd450FMix, "FMix"},
                                                                      {GLSLstd450Step, "Step"},
                                                                      {GLSLstd450SmoothStep, "SmoothStep"},
                                                                      {GLSLstd450Fma, "Fma"},
                                                                      {GLSLstd450Length, "Length"},
                                                                      {GLSLstd450Distance, "Distance"},
                                                                      {GLSLstd450Cross, "Cross"},
                                                                      {GLSLstd450Normalize, "Normalize"},
                                                                      {GLSLstd450NMin, "NMin"},
                                                                      {GLSLstd450NMax, "NMax"},
                                                                      {GLSLstd450NClamp, "NClamp"}};
    auto found = names.find(instruction);
    return found != names.end() ? found->second : "GLSL.std.450 #" + std::to_string(instruction);
}

bool within(spv::Op opcode, spv::Op first, spv::Op last) { return opcode >= first && opcode <= last; }

struct CountState {
    std::unordered_map<std::uint32_t, std::uint32_t> floatWidthOfType; // scalar, vector or matrix type -> float width
    std::unordered_map<std::uint32_t, std::uint32_t> typeOfValue;
    std::unordered_set<std::uint32_t> constants;
    std::unordered_set<std::uint32_t> relaxedIds; // decorations come before the code that uses them
    std::unordered_set<std::uint32_t> glslStd450Sets;
    FloatOperationCounts counts;

    std::uint32_t widthOfType(std::uint32_t type) const
    {
        auto width = floatWidthOfType.find(type);
        return width == floatWidthOfType.end() ? 0 : width->second;
    }
    std::uint32_t widthOfValue(std::uint32_t id) const
    {
        auto type = typeOfValue.find(id);
        return type == typeOfValue.end() ? 0 : widthOfType(type->second);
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
    void visit(const spirv::Instruction& instruction)
    {
        const spv::Op opcode = instruction.opcode;
        const std::uint32_t* words = instruction.words;
        const std::uint32_t typeId = instruction.resultTypeId(), resultId = instruction.resultId();
        if (opcode == spv::OpExtInstImport && std::strcmp(reinterpret_cast<const char*>(words + 2), "GLSL.std.450") == 0) {
            glslStd450Sets.insert(words[1]);
        }
        if (opcode == spv::OpTypeFloat) floatWidthOfType[words[1]] = words[2];
        if (opcode == spv::OpTypeVector || opcode == spv::OpTypeMatrix) {
            if (const std::uint32_t width = widthOfType(words[2])) floatWidthOfType[words[1]] = width;
        }
        if (resultId != 0 && typeId != 0) typeOfValue[resultId] = typeId;
        if (opcode == spv::OpConstant || opcode == spv::OpConstantComposite) constants.insert(resultId);
        if (opcode == spv::OpDecorate && words[2] == spv::DecorationRelaxedPrecision) relaxedIds.insert(words[1]);
        if (typeId == 0) return;
        if (opcode == spv::OpFConvert) {
            ++(constants.count(words[3]) ? counts.constantConversions : counts.conversions);
        } else if (opcode == spv::OpExtInst && glslStd450Sets.count(words[3])) {
            add(widthOfType(typeId), glslStd450Name(words[4]), resultId);
        } else if (within(opcode, spv::OpSNegate, spv::OpSMulExtended) || opcode == spv::OpSelect) {
            add(widthOfType(typeId), coreName(opcode), resultId);
        } else if (within(opcode, spv::OpLogicalEqual, spv::OpFUnordGreaterThanEqual)) {
            add(widthOfValue(words[3]), coreName(opcode), resultId); // a comparison counts in its first operand's width
        }
    }
};

} // namespace

FloatOperationCounts countFloatOperations(const std::vector<std::uint32_t>& module)
{
    CountState state;
    spirv::forEachInstruction(module, [&](const spirv::Instruction& instruction) { state.visit(instruction); });
    return state.counts;
}

} // namespace specaa
