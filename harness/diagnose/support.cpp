#include "diagnose/support.hpp"
#include "diagnose/classes.hpp"

#include "common/error.hpp"
#include "specaa/half.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace specaa::diagnosis {

const char* domainName(RoughnessDomain domain)
{
    switch (domain) {
    case RoughnessDomain::Alpha2:
        return "alpha2";
    case RoughnessDomain::Alpha:
        return "alpha";
    case RoughnessDomain::PerceptualRoughness:
        return "perceptual roughness";
    case RoughnessDomain::Smoothness:
        return "smoothness";
    case RoughnessDomain::Projected:
        return "projected alpha2";
    }
    return "?";
}

const char* kindName(PortKind kind)
{
    switch (kind) {
    case PortKind::Isotropic:
        return "isotropic";
    case PortKind::AxisAligned:
        return "axis-aligned";
    case PortKind::Anisotropic:
        return "anisotropic";
    case PortKind::NormalMap:
        return "normal-map";
    case PortKind::LeanMap:
        return "lean-map";
    }
    return "?";
}

double toAlpha2(RoughnessDomain domain, double x)
{
    switch (domain) {
    case RoughnessDomain::Alpha2:
        return x;
    case RoughnessDomain::Alpha:
        return x * x;
    case RoughnessDomain::PerceptualRoughness:
        return (x * x) * (x * x);
    case RoughnessDomain::Smoothness:
        return ((1 - x) * (1 - x)) * ((1 - x) * (1 - x));
    case RoughnessDomain::Projected:
        return x / (1 + x);
    }
    return x;
}

double fromAlpha2(RoughnessDomain domain, double alpha2)
{
    const double a = std::max(alpha2, 0.0);
    switch (domain) {
    case RoughnessDomain::Alpha2:
        return alpha2;
    case RoughnessDomain::Alpha:
        return std::sqrt(a);
    case RoughnessDomain::PerceptualRoughness:
        return std::sqrt(std::sqrt(a));
    case RoughnessDomain::Smoothness:
        return 1 - std::sqrt(std::sqrt(a));
    case RoughnessDomain::Projected:
        return a < 1 ? a / (1 - a) : HUGE_VAL;
    }
    return alpha2;
}

double upperMedian(std::vector<double> values)
{
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
}

double roundTo(Precision precision, double x)
{
    return precision == Precision::Fp16 ? static_cast<double>(Half(x)) : static_cast<double>(static_cast<float>(x));
}

// alpha2 from smooth to fully rough; 0 shows a kernel alone, which tells the domains apart.
const std::vector<double> kAlpha2Sweep{0, 1e-6, 1e-4, 1e-3, 0.01, 0.04, 0.1, 0.2, 0.3, 0.5, 0.8, 1};

Tolerance toleranceOf(Precision precision) { return precision == Precision::Fp16 ? Tolerance{0x1p-5, 0x1p-12} : Tolerance{0x1p-12, 0x1p-100}; }

std::string number(double x)
{
    if (std::isnan(x)) return "NaN";
    if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
    std::ostringstream s;
    s << std::setprecision(4) << x;
    return s.str();
}

void requireCatalogued(const std::vector<std::string>& words)
{
    for (const std::string& w : words) {
        const std::size_t end = w.find(']');
        if (w.empty() || w.front() != '[' || end == std::string::npos || !isDeviationTag(w.substr(1, end - 1))) {
            throw Error("internal: a verdict line without a catalogued tag: " + boundedLine(w, 120));
        }
    }
}

} // namespace specaa::diagnosis
