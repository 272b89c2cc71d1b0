#include "gpu/instruction_classes.hpp"

#include "common/error.hpp"
#include "gpu/spirv.hpp"

#include <glslang/SPIRV/GLSL.std.450.h>

#include <algorithm>
#include <unordered_map>

namespace specaa {

namespace {

bool within(spv::Op opcode, spv::Op first, spv::Op last) { return opcode >= first && opcode <= last; }

// A type's lanes and float width (0: not a float type).
struct TypeShape {
    int lanes = 1;
    int floatWidth = 0;
    int rows = 1; // a matrix's column size (a column count is `lanes / rows`)
};

} // namespace

InstructionClasses& InstructionClasses::operator-=(const InstructionClasses& other)
{
    fp32 -= other.fp32;
    fp16 -= other.fp16;
    special -= other.special;
    alu -= other.alu;
    conversions -= other.conversions;
    shuffles -= other.shuffles;
    return *this;
}

InstructionClasses classifyInstructions(const std::vector<std::uint32_t>& optimized, bool floatResultsOnly)
{
    InstructionClasses classes;
    std::unordered_map<std::uint32_t, TypeShape> types;
    std::unordered_map<std::uint32_t, std::uint32_t> typeOf; // result id -> its type id
    std::uint32_t glslExtension = 0;
    spirv::forEachInstruction(optimized, [&](const spirv::Instruction& instruction) {
        const spv::Op opcode = instruction.opcode;
        const std::uint32_t* w = instruction.words;
        if (opcode == spv::OpExtInstImport && std::string(reinterpret_cast<const char*>(w + 2)) == "GLSL.std.450") glslExtension = w[1];
        if (opcode == spv::OpTypeFloat) types[w[1]] = {1, int(w[2]), 1};
        if (opcode == spv::OpTypeInt || opcode == spv::OpTypeBool) types[w[1]] = {1, 0, 1};
        if (opcode == spv::OpTypeVector) {
            const TypeShape component = types[w[2]];
            types[w[1]] = {component.lanes * int(w[3]), component.floatWidth, 1};
        }
        if (opcode == spv::OpTypeMatrix) {
            const TypeShape column = types[w[2]];
            types[w[1]] = {column.lanes * int(w[3]), column.floatWidth, column.lanes};
        }
        if (instruction.resultId() != 0 && instruction.resultTypeId() != 0) typeOf[instruction.resultId()] = instruction.resultTypeId();
    });
    auto shapeOfId = [&](std::uint32_t id) {
        const auto type = typeOf.find(id);
        return type == typeOf.end() ? TypeShape{} : types[type->second];
    };
    spirv::forEachInstruction(optimized, [&](const spirv::Instruction& instruction) {
        const spv::Op opcode = instruction.opcode;
        const std::uint32_t* w = instruction.words;
        // The classes, by lanes of the result (or, for a dot product, of an operand).
        InstructionClasses& c = classes;
        const TypeShape result = instruction.resultTypeId() ? types[instruction.resultTypeId()] : TypeShape{};
        if (floatResultsOnly && result.floatWidth == 0) return;
        const double lanes = result.lanes;
        // FP16 runs packed in pairs (HFMA2): a vecN op takes ceil(N / 2) pair slots, a scalar one a
        // whole slot; fp16 counts pair-slot lanes, 2 per slot.
        auto fma = [&](double n, int width) {
            if (width != 16) {
                c.fp32 += n;
                return;
            }
            const int whole = static_cast<int>(n);
            c.fp16 += whole >= 2 ? whole + whole % 2 : 2;
        };
        switch (opcode) {
        case spv::OpFAdd:
        case spv::OpFSub:
        case spv::OpFMul:
        case spv::OpVectorTimesScalar:
        case spv::OpMatrixTimesScalar:
            fma(lanes, result.floatWidth);
            break;
        case spv::OpFNegate:
            break;        // a source modifier
        case spv::OpFDiv: // a reciprocal and a multiply per lane
            c.special += lanes;
            fma(lanes, result.floatWidth);
            break;
        case spv::OpDot: {
            const TypeShape operand = shapeOfId(w[3]);
            fma(operand.lanes, operand.floatWidth);
            break;
        }
        case spv::OpMatrixTimesVector:
        case spv::OpVectorTimesMatrix: {
            const TypeShape matrix = shapeOfId(opcode == spv::OpMatrixTimesVector ? w[3] : w[4]);
            fma(matrix.lanes, matrix.floatWidth);
            break;
        }
        case spv::OpMatrixTimesMatrix: {
            const TypeShape left = shapeOfId(w[3]);
            fma(lanes * (left.lanes / std::max(1, left.rows)), result.floatWidth);
            break;
        }
        case spv::OpFConvert:
        case spv::OpConvertFToU:
        case spv::OpConvertFToS:
        case spv::OpConvertSToF:
        case spv::OpConvertUToF:
            c.conversions += lanes;
            break;
        case spv::OpBitcast:
        case spv::OpCompositeConstruct:
        case spv::OpCompositeExtract:
        case spv::OpCompositeInsert:
        case spv::OpVectorShuffle:
            break; // register moves
        case spv::OpSelect:
            c.alu += lanes;
            break;
        case spv::OpGroupNonUniformQuadBroadcast:
        case spv::OpGroupNonUniformQuadSwap:
            c.shuffles += lanes;
            break;
        default:
            if (within(opcode, spv::OpDPdx, spv::OpFwidthCoarse)) {
                c.shuffles += lanes;
                fma(lanes, result.floatWidth); // the difference of the exchanged values
            } else if (within(opcode, spv::OpSNegate, spv::OpSMulExtended) || within(opcode, spv::OpLogicalEqual, spv::OpFUnordGreaterThanEqual) ||
                       within(opcode, spv::OpShiftRightLogical, spv::OpNot)) {
                c.alu += lanes;
            }
            break;
        }
        if (opcode == spv::OpExtInst && w[3] == glslExtension) {
            const int width = result.floatWidth;
            switch (static_cast<GLSLstd450>(w[4])) {
            case GLSLstd450Fma:
                fma(lanes, width);
                break;
            case GLSLstd450FMix:
                fma(2 * lanes, width);
                break;
            case GLSLstd450InverseSqrt:
            case GLSLstd450Sqrt:
            case GLSLstd450Exp2:
            case GLSLstd450Log2:
            case GLSLstd450Sin:
            case GLSLstd450Cos:
                c.special += lanes;
                break;
            case GLSLstd450Exp:
            case GLSLstd450Log:
                c.special += lanes;
                fma(lanes, width);
                break;
            case GLSLstd450Pow:
                c.special += 2 * lanes;
                fma(lanes, width);
                break;
            case GLSLstd450Length: {
                const TypeShape operand = shapeOfId(w[5]);
                fma(operand.lanes, operand.floatWidth);
                c.special += 1;
                break;
            }
            case GLSLstd450Normalize:
                fma(2 * lanes, width);
                c.special += 1;
                break;
            case GLSLstd450Cross:
                fma(6, width);
                break;
            case GLSLstd450FMin:
            case GLSLstd450FMax:
            case GLSLstd450UMin:
            case GLSLstd450UMax:
            case GLSLstd450SMin:
            case GLSLstd450SMax:
            case GLSLstd450FAbs:
            case GLSLstd450FSign:
                c.alu += lanes;
                break;
            case GLSLstd450FClamp:
            case GLSLstd450UClamp:
            case GLSLstd450SClamp:
                c.alu += 2 * lanes;
                break;
            case GLSLstd450Floor:
            case GLSLstd450Ceil:
            case GLSLstd450Round:
            case GLSLstd450RoundEven:
            case GLSLstd450Trunc:
                c.conversions += lanes;
                break;
            case GLSLstd450Fract:
                c.conversions += lanes;
                fma(lanes, width);
                break;
            default:
                fma(lanes, width);
                break; // anything else: one lane operation, the least it can be
            }
        }
    });
    return classes;
}

namespace {

// CUDA C++ Programming Guide (12.x), "Arithmetic Instructions", table "Throughput of Native
// Arithmetic Instructions", compute capability 9.0 column: 32-bit floating-point add, multiply,
// multiply-add 128; 16-bit 256; 32-bit reciprocal, reciprocal square root, base-2 logarithm and
// exponential, sine, cosine 16; 32-bit integer add, compare, minimum, maximum 64; type conversions
// 16; warp shuffle 32. SM counts: H100 SXM5 132, H100 PCIe 114, H200 132 (NVIDIA's product pages).
const std::vector<ClassRates>& classRateTable()
{
    static const std::vector<ClassRates> table{
        {"h100-sxm", 132, 128, 256, 16, 64, 16, 32},
        {"h100-pcie", 114, 128, 256, 16, 64, 16, 32},
        {"h200", 132, 128, 256, 16, 64, 16, 32},
    };
    return table;
}

} // namespace

const ClassRates& classRatesByName(const std::string& name)
{
    for (const ClassRates& rates : classRateTable()) {
        if (rates.name == name) return rates;
    }
    throw Error("--gpu " + name.substr(0, 40) + ": not in the class-rate table (" + classRateNames() + ")");
}

std::string classRateNames()
{
    std::string names;
    for (const ClassRates& rates : classRateTable()) names += (names.empty() ? "" : ", ") + rates.name;
    return names;
}

double classClocksPerPixel(const InstructionClasses& classes, const ClassRates& rates, std::string* limiting)
{
    const std::pair<const char*, double> units[] = {
        {"FP32/FP16 (FMA)", std::max(0.0, classes.fp32) / rates.fp32 + std::max(0.0, classes.fp16) / rates.fp16},
        {"special-function", std::max(0.0, classes.special) / rates.special},
        {"integer/ALU", std::max(0.0, classes.alu) / rates.alu},
        {"conversion", std::max(0.0, classes.conversions) / rates.conversions},
        {"shuffle", std::max(0.0, classes.shuffles) / rates.shuffles},
    };
    const auto slowest = std::max_element(std::begin(units), std::end(units), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (limiting != nullptr) *limiting = slowest->first;
    return slowest->second;
}

} // namespace specaa
