#include "conform/form_pass.hpp"

#include <array>
#include <cstdio>
#include <string_view>

namespace specaa::formpass {

std::string withConstants(const std::string& text, int stride, const std::string& extraDefines)
{
    char defines[512];
    std::snprintf(defines, sizeof defines,
                  "#define ALPHA2 %.9g\n#define ALPHA2X %.9g\n#define ALPHA2Y %.9g\n#define SIGMA2 %.9g\n#define KAPPA %.9g\n"
                  "#define AVERAGE_NORMAL_LENGTH %.9g\n#define MAP_XX %.9g\n#define MAP_XY %.9g\n#define MAP_YY %.9g\n"
                  "#define SIZE %uu\n#define STRIDE %d\n",
                  static_cast<double>(kAlpha2), static_cast<double>(kAlpha2X), static_cast<double>(kAlpha2Y), static_cast<double>(kSigma2),
                  static_cast<double>(kKappa), static_cast<double>(kAverageNormalLength), static_cast<double>(kMapXX), static_cast<double>(kMapXY),
                  static_cast<double>(kMapYY), kImageSize, stride);
    std::string source = text;
    const bool versionFirst = source.rfind("#version", 0) == 0;
    const std::size_t insertAt = versionFirst ? source.find('\n') + 1 : 0;
    // #line: a compile error names the file's own line, after the lines put in front of it.
    source.insert(insertAt, defines + extraDefines + (versionFirst ? "#line 2\n" : "#line 1\n"));
    return source;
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
