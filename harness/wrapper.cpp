#include "wrapper.hpp"

#include <sstream>

namespace specaa {

std::string shaderTypeName(Language language, Precision precision, int width, bool matrix)
{
    const bool glsl = language == Language::Glsl;
    const bool half = precision == Precision::Fp16;
    if (matrix) return glsl ? (half ? "f16mat2" : "mat2") : (half ? "half2x2" : "float2x2");
    if (width == 1) return glsl ? (half ? "float16_t" : "float") : (half ? "half" : "float");
    return (glsl ? (half ? "f16vec" : "vec") : (half ? "half" : "float")) + std::to_string(width);
}

std::string computeWrapperSource(const FunctionSpec& spec, Language language, Precision precision)
{
    const bool glsl = language == Language::Glsl;
    const bool half = precision == Precision::Fp16;
    const int stride = spec.inputStride();
    std::ostringstream s;
    if (glsl) {
        s << "#version 450\n"
             "#extension GL_GOOGLE_include_directive : require\n";
        if (half) s << "#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n#define SPECAA_ENABLE_FLOAT16 1\n";
        s << "#include \"specaa.glsl\"\n"
             "layout(local_size_x = "
          << kWorkgroupSize
          << ") in;\n"
             "layout(std430, set = 0, binding = 0) readonly buffer SpecaaInputs { float specaaInputs[]; };\n"
             "layout(std430, set = 0, binding = 1) writeonly buffer SpecaaOutputs { float specaaOutputs[]; };\n"
             "void main()\n{\n"
             "    uint invocation = gl_GlobalInvocationID.x;\n";
    } else {
        if (half) s << "#define SPECAA_ENABLE_FLOAT16 1\n";
        s << "#include \"specaa.hlsl\"\n"
             "[[vk::binding(0, 0)]] StructuredBuffer<float> specaaInputs;\n"
             "[[vk::binding(1, 0)]] RWStructuredBuffer<float> specaaOutputs;\n"
             "[numthreads("
          << kWorkgroupSize
          << ", 1, 1)]\n"
             "void main(uint3 dispatchThreadId : SV_DispatchThreadID)\n{\n"
             "    uint invocation = dispatchThreadId.x;\n";
    }
    s << "    uint inputBase = invocation * " << stride << "u;\n";
    const std::string scalar = shaderTypeName(language, precision, 1);
    int offset = 0;
    std::ostringstream call;
    call << spec.name << "(";
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        const ArgSpec& arg = spec.args[i];
        const std::string type = shaderTypeName(language, precision, arg.width);
        s << "    " << type << " " << arg.name << " = " << type << "(";
        // The host rounds fp16 inputs to binary16 first, so these conversions are exact.
        for (int c = 0; c < arg.width; ++c) {
            s << (c ? ", " : "") << (half ? scalar : "") << (half ? "(" : "") << "specaaInputs[inputBase + " << offset + c << "u]"
              << (half ? ")" : "");
        }
        s << ");\n";
        offset += arg.width;
        call << (i ? ", " : "") << arg.name;
    }
    call << ")";
    s << "    " << shaderTypeName(language, precision, spec.resultWidth, spec.resultIsMatrix) << " result = " << call.str() << ";\n";
    s << "    uint outputBase = invocation * " << spec.resultWidth << "u;\n";
    if (spec.resultIsMatrix) {
        // Row-major entries in both languages: GLSL indexes [column][row], HLSL [row][column].
        const char* order = glsl ? "result[0][0] result[1][0] result[0][1] result[1][1]"
                                 : "result[0][0] result[0][1] result[1][0] result[1][1]";
        std::istringstream entries(order);
        std::string entry;
        for (int i = 0; entries >> entry; ++i) s << "    specaaOutputs[outputBase + " << i << "u] = float(" << entry << ");\n";
    } else if (spec.resultWidth == 1) {
        s << "    specaaOutputs[outputBase] = float(result);\n";
    } else {
        const char* components = "xyz";
        for (int i = 0; i < spec.resultWidth; ++i) {
            s << "    specaaOutputs[outputBase + " << i << "u] = float(result." << components[i] << ");\n";
        }
    }
    s << "}\n";
    return s.str();
}

} // namespace specaa
