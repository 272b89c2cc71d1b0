#include "catalogue/wrapper.hpp"

#include "common/error.hpp"
#include "gpu/float_controls.hpp"

#include <sstream>
#include <vector>

namespace specaa {

std::string shaderTypeName(Language language, Precision precision, int width, bool matrix)
{
    if (language == Language::Wgsl) {
        // WGSL has f32 and f16 (under `enable f16;`) and no relaxed precision.
        const bool half = precision == Precision::Fp16;
        if (matrix) return half ? "mat2x2h" : "mat2x2f";
        if (width == 1) return half ? "f16" : "f32";
        return "vec" + std::to_string(width) + (half ? "h" : "f");
    }
    const bool glsl = language == Language::Glsl;
    // GLSL relaxed precision is plain float under `precision mediump float;`.
    const std::string scalar = glsl ? (precision == Precision::Fp16 ? "float16_t" : "float")
                                    : (precision == Precision::Fp16 ? "half" : (precision == Precision::Relaxed ? "min16float" : "float"));
    const std::string vector = glsl ? (precision == Precision::Fp16 ? "f16vec" : "vec") : scalar;
    if (matrix) return glsl ? (precision == Precision::Fp16 ? "f16mat2" : "mat2") : (precision == Precision::Relaxed ? "float2x2" : scalar + "2x2");
    if (width == 1) return scalar;
    return vector + std::to_string(width);
}

// The WGSL wrapper: the files pasted (WGSL has no include; the WGSL compiler replaces each
// `#include` line by the file), storage arrays at the same bindings, one invocation per input.
std::string wgslWrapperSource(const FunctionSpec& spec, Precision precision, WrapperStorage storage)
{
    if (precision == Precision::Relaxed) throw Error("WGSL has no relaxed precision (" + spec.name + "): use fp32 or fp16");
    const bool half = precision == Precision::Fp16;
    const bool native = storage == WrapperStorage::Native;
    const std::string scalar = shaderTypeName(Language::Wgsl, precision, 1);
    const std::string storageType = native ? scalar : "f32";
    const bool convert = half && !native;
    std::ostringstream s;
    if (half) s << "enable f16;\n";
    s << "#include \"specaa.wgsl\"\n";
    if (half) s << "#include \"specaa_f16.wgsl\"\n";
    s << "@group(0) @binding(0) var<storage, read> specaaInputs: array<" << storageType << ">;\n"
      << "@group(0) @binding(1) var<storage, read_write> specaaOutputs: array<" << storageType << ">;\n"
      << "@compute @workgroup_size(" << kWorkgroupSize << ")\n"
      << "fn main(@builtin(global_invocation_id) globalId: vec3u) {\n"
      << "    let invocation = globalId.x;\n"
      << "    let inputBase = invocation * " << spec.inputStride() << "u;\n";
    int offset = 0;
    std::ostringstream call;
    call << spec.name << (half ? "F16" : "") << "(";
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        const ArgSpec& arg = spec.args[i];
        const bool matrix = arg.domain == Domain::Alpha2Matrix;
        const std::string type = shaderTypeName(Language::Wgsl, precision, arg.width, matrix);
        // A matrix comes as (xx, xy, yy) and is built symmetric; the host rounds f16 inputs first.
        const std::vector<int> components = matrix ? std::vector<int>{0, 1, 1, 2} : [&] {
            std::vector<int> all;
            for (int c = 0; c < arg.width; ++c) all.push_back(c);
            return all;
        }();
        s << "    let " << arg.name << " = " << (components.size() > 1 ? type + "(" : std::string(convert ? scalar + "(" : "("));
        for (std::size_t c = 0; c < components.size(); ++c) {
            s << (c ? ", " : "") << (convert && components.size() > 1 ? scalar + "(" : "") << "specaaInputs[inputBase + " << offset + components[c]
              << "u]" << (convert && components.size() > 1 ? ")" : "");
        }
        s << ");\n";
        offset += arg.width;
        call << (i ? ", " : "") << arg.name;
    }
    call << ")";
    s << "    let result = " << call.str() << ";\n"
      << "    let outputBase = invocation * " << spec.resultWidth << "u;\n";
    std::vector<std::string> entries;
    if (spec.resultIsMatrix)
        entries = {"result[0][0]", "result[1][0]", "result[0][1]", "result[1][1]"}; // row-major, as GLSL
    else if (spec.resultWidth == 1)
        entries = {"result"};
    else
        for (int i = 0; i < spec.resultWidth; ++i) entries.push_back(std::string("result.") + "xyzw"[i]);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        s << "    specaaOutputs[outputBase + " << i << "u] = " << storageType << "(" << entries[i] << ");\n";
    }
    s << "}\n";
    return s.str();
}

std::string computeWrapperSource(const FunctionSpec& spec, Language language, Precision precision, WrapperStorage storage)
{
    if (language == Language::Wgsl) return wgslWrapperSource(spec, precision, storage);
    const bool glsl = language == Language::Glsl;
    const bool native = storage == WrapperStorage::Native;
    const bool half = precision != Precision::Fp32 && !native; // inputs converted to the argument type
    const std::string storageType = native ? shaderTypeName(language, precision, 1) : "float";
    const int stride = spec.inputStride();
    std::ostringstream s;
    if (glsl) {
        s << "#version 450\n"
             "#extension GL_GOOGLE_include_directive : require\n";
        if (precision == Precision::Fp16) {
            s << "#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n#define SPECAA_ENABLE_FLOAT16 1\n";
            if (native) s << "#extension GL_EXT_shader_16bit_storage : require\n";
        }
        if (precision == Precision::Relaxed) s << "precision mediump float;\n";
        s << "#include \"specaa.glsl\"\n"
             "layout(local_size_x = "
          << kWorkgroupSize
          << ") in;\n"
             "layout(std430, set = 0, binding = 0) readonly buffer SpecaaInputs { "
          << storageType
          << " specaaInputs[]; };\n"
             "layout(std430, set = 0, binding = 1) writeonly buffer SpecaaOutputs { "
          << storageType
          << " specaaOutputs[]; };\n"
             "void main()\n{\n"
             "    uint invocation = gl_GlobalInvocationID.x;\n";
    } else {
        if (precision == Precision::Fp16) s << "#define SPECAA_ENABLE_FLOAT16 1\n";
        if (precision == Precision::Relaxed) {
            // Slang has no min16float; the header computes in float there (which relaxed
            // precision allows), and the wrapper's own conversions follow.
            s << "#define SPECAA_HLSL_MIN16FLOAT 1\n"
                 "#ifdef __SLANG__\ntypedef float min16float;\ntypedef float2 min16float2;\ntypedef float3 min16float3;\ntypedef float4 "
                 "min16float4;\n#endif\n";
        }
        s << "#include \"specaa.hlsl\"\n"
             "[[vk::binding(0, 0)]] StructuredBuffer<"
          << storageType
          << "> specaaInputs;\n"
             "[[vk::binding(1, 0)]] RWStructuredBuffer<"
          << storageType
          << "> specaaOutputs;\n"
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
        const bool matrix = arg.domain == Domain::Alpha2Matrix;
        const std::string type = shaderTypeName(language, precision, arg.width, matrix);
        s << "    " << type << " " << arg.name << " = " << type << "(";
        // The host rounds fp16 inputs to binary16 first, so these conversions are exact. A matrix
        // comes as (xx, xy, yy) and is built symmetric, so its layout is the same in both languages.
        const std::vector<int> components = matrix ? std::vector<int>{0, 1, 1, 2} : [&] {
            std::vector<int> all;
            for (int c = 0; c < arg.width; ++c) all.push_back(c);
            return all;
        }();
        for (std::size_t c = 0; c < components.size(); ++c) {
            s << (c ? ", " : "") << (half ? scalar : "") << (half ? "(" : "") << "specaaInputs[inputBase + " << offset + components[c] << "u]"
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
        const char* order = glsl ? "result[0][0] result[1][0] result[0][1] result[1][1]" : "result[0][0] result[0][1] result[1][0] result[1][1]";
        std::istringstream entries(order);
        std::string entry;
        for (int i = 0; entries >> entry; ++i) s << "    specaaOutputs[outputBase + " << i << "u] = " << storageType << "(" << entry << ");\n";
    } else if (spec.resultWidth == 1) {
        s << "    specaaOutputs[outputBase] = " << storageType << "(result);\n";
    } else {
        const char* components = "xyzw";
        for (int i = 0; i < spec.resultWidth; ++i) {
            s << "    specaaOutputs[outputBase + " << i << "u] = " << storageType << "(result." << components[i] << ");\n";
        }
    }
    s << "}\n";
    return s.str();
}

std::vector<std::uint32_t> compileComputeWrapper(const FunctionSpec& spec, Language language, Precision precision, const CompileRecipe& recipe,
                                                 bool preserveNanInf, WrapperStorage storage)
{
    ShaderSource source;
    source.language = language;
    source.stage = Stage::Compute;
    source.text = computeWrapperSource(spec, language, precision, storage);
    source.name = "wrapper-" + spec.name + "-" + precisionName(precision) + "." + languageName(language);
    source.enable16BitTypes = precision == Precision::Fp16;
    const std::vector<std::uint32_t> spirv = recipe.compile(source);
    // Relaxed precision declares no 16-bit type: its execution modes name float32 only.
    if (!preserveNanInf) return spirv;
    std::vector<std::uint32_t> widths{32};
    if (precision == Precision::Fp16) widths.push_back(16);
    return withSignedZeroInfNanPreserve(spirv, widths);
}

} // namespace specaa
