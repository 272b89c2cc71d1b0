#include "conform/form_pass.hpp"

#include <cstdio>

namespace specaa::formpass {

std::string withConstants(const char* text, int stride, const std::string& extraDefines)
{
    char defines[512];
    std::snprintf(defines, sizeof defines,
                  "#define ALPHA2 %.9g\n#define ALPHA2X %.9g\n#define ALPHA2Y %.9g\n#define SIGMA2 %.9g\n#define KAPPA %.9g\n"
                  "#define AVERAGE_NORMAL_LENGTH %.9g\n#define MAP_XX %.9g\n#define MAP_XY %.9g\n#define MAP_YY %.9g\n"
                  "#define SIZE %uu\n#define STRIDE %d\n",
                  static_cast<double>(kAlpha2), static_cast<double>(kAlpha2X), static_cast<double>(kAlpha2Y), static_cast<double>(kSigma2),
                  static_cast<double>(kKappa), static_cast<double>(kAverageNormalLength), static_cast<double>(kMapXX), static_cast<double>(kMapXY),
                  static_cast<double>(kMapYY), kImageSize, stride);
    std::string source(text);
    const std::size_t insertAt = source.rfind("#version", 0) == 0 ? source.find('\n') + 1 : 0;
    source.insert(insertAt, defines + extraDefines);
    return source;
}

} // namespace specaa::formpass
