#include "wrapper.hpp"

#include <sstream>

namespace specaa {

std::string shaderTypeName(Language language, int width, bool matrix)
{
    const bool glsl = language == Language::Glsl;
    if (matrix) return glsl ? "mat2" : "float2x2";
    if (width == 1) return "float";
    return (glsl ? "vec" : "float") + std::to_string(width);
}

std::string computeWrapperSource(const FunctionSpec& spec, Language language)
{
    const bool glsl = language == Language::Glsl;
    const int stride = spec.inputStride();
    std::ostringstream s;
    if (glsl) {
        s << "#version 450\n"
             "#extension GL_GOOGLE_include_directive : require\n"
             "#include \"specaa.glsl\"\n"
             "layout(local_size_x = "
          << kWorkgroupSize
          << ") in;\n"
             "layout(std430, set = 0, binding = 0) readonly buffer SpecaaInputs { float specaaInputs[]; };\n"
             "layout(std430, set = 0, binding = 1) writeonly buffer SpecaaOutputs { float specaaOutputs[]; };\n"
             "void main()\n{\n"
             "    uint invocation = gl_GlobalInvocationID.x;\n";
    } else {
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
    int offset = 0;
    std::ostringstream call;
    call << spec.name << "(";
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        const ArgSpec& arg = spec.args[i];
        s << "    " << shaderTypeName(language, arg.width) << " " << arg.name << " = " << shaderTypeName(language, arg.width)
          << "(";
        for (int c = 0; c < arg.width; ++c) s << (c ? ", " : "") << "specaaInputs[inputBase + " << offset + c << "u]";
        s << ");\n";
        offset += arg.width;
        call << (i ? ", " : "") << arg.name;
    }
    call << ")";
    s << "    " << shaderTypeName(language, spec.resultWidth, spec.resultIsMatrix) << " result = " << call.str() << ";\n";
    s << "    uint outputBase = invocation * " << spec.resultWidth << "u;\n";
    if (spec.resultIsMatrix) {
        // Row-major entries in both languages: GLSL indexes [column][row], HLSL [row][column].
        const char* order = glsl ? "result[0][0] result[1][0] result[0][1] result[1][1]"
                                 : "result[0][0] result[0][1] result[1][0] result[1][1]";
        std::istringstream entries(order);
        std::string entry;
        for (int i = 0; entries >> entry; ++i) s << "    specaaOutputs[outputBase + " << i << "u] = " << entry << ";\n";
    } else if (spec.resultWidth == 1) {
        s << "    specaaOutputs[outputBase] = result;\n";
    } else {
        const char* components = "xyz";
        for (int i = 0; i < spec.resultWidth; ++i) {
            s << "    specaaOutputs[outputBase + " << i << "u] = result." << components[i] << ";\n";
        }
    }
    s << "}\n";
    return s.str();
}

} // namespace specaa
