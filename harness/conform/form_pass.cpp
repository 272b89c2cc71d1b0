#include "conform/form_pass.hpp"

#include <array>
#include <cstdio>
#include <string_view>
#include <utility>

namespace specaa::formpass {

std::string withConstants(const std::string& text, Language language, int stride, const std::string& extraDefines)
{
    const std::pair<const char*, float> constants[] = {
        {"ALPHA2", kAlpha2}, {"ALPHA2X", kAlpha2X}, {"ALPHA2Y", kAlpha2Y},
        {"SIGMA2", kSigma2}, {"KAPPA", kKappa},     {"AVERAGE_NORMAL_LENGTH", kAverageNormalLength},
        {"MAP_XX", kMapXX},  {"MAP_XY", kMapXY},    {"MAP_YY", kMapYY},
    };
    const bool wgsl = language == Language::Wgsl;
    auto declaration = [&](const char* name, const std::string& value) {
        return wgsl ? std::string("const ") + name + " = " + value + ";\n" : std::string("#define ") + name + " " + value + "\n";
    };
    std::string declarations;
    for (const auto& [name, value] : constants) {
        char digits[32];
        std::snprintf(digits, sizeof digits, "%.9g", static_cast<double>(value)); // 9 digits: every float exactly
        declarations += declaration(name, digits);
    }
    declarations += declaration("SIZE", std::to_string(kImageSize) + "u") + declaration("STRIDE", std::to_string(stride));
    if (wgsl) {
        if (!extraDefines.empty()) throw Error("internal: WGSL has no #define for a pass's extra defines");
        return text + (text.empty() || text.back() == '\n' ? "" : "\n") + declarations;
    }
    if (language == Language::Glsl) {
        const std::size_t versionEnd = text.find('\n');
        if (text.rfind("#version", 0) != 0 || versionEnd == std::string::npos) {
            throw Error("internal: a GLSL pass shader that does not open with its #version line");
        }
        return text.substr(0, versionEnd + 1) + declarations + extraDefines + "#line 2\n" + text.substr(versionEnd + 1);
    }
    return declarations + extraDefines + "#line 1\n" + text;
}

std::vector<FormCase> casesOf(PassValues values)
{
    std::vector<FormCase> cases;
    for (const PassValue& value : values) {
        if (value.function) cases.push_back({value.function, widthOf(value.shape)});
    }
    return cases;
}

std::string withPassValues(const std::string& text, PassValues values, Language language)
{
    const std::string marker = "SPECAA_PASS_VALUES";
    const std::size_t at = text.find(marker);
    if (at == std::string::npos || text.find(marker, at + 1) != std::string::npos) {
        throw Error("internal: a pass shader without exactly one " + marker);
    }
    const bool rowMajorIndexing = language == Language::Hlsl;
    const char* toFloat = language == Language::Wgsl ? "f32(" : "float(";
    std::string list;
    auto add = [&](const PassValue& value, const std::string& component) {
        list += (list.empty() ? "" : ", ") + (value.toFloat ? toFloat + component + ")" : component);
    };
    for (const PassValue& value : values) {
        const std::string name = value.variable;
        switch (value.shape) {
        case ValueShape::Scalar:
            add(value, name);
            break;
        case ValueShape::Vec2:
        case ValueShape::Vec3:
            for (int i = 0; i < widthOf(value.shape); ++i) add(value, name + "." + "xyz"[i]);
            break;
        case ValueShape::Mat2:
            for (const char* entry :
                 rowMajorIndexing ? std::array{"[0][0]", "[0][1]", "[1][0]", "[1][1]"} : std::array{"[0][0]", "[1][0]", "[0][1]", "[1][1]"}) {
                add(value, name + entry);
            }
            break;
        }
    }
    return text.substr(0, at) + list + text.substr(at + marker.size());
}

} // namespace specaa::formpass
