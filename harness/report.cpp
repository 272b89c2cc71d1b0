#include "conform.hpp"

#include "error.hpp"

#include <nlohmann/json.hpp>

#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>

namespace specaa {

namespace {

std::string hexFloat(double value)
{
    // The float32 bit pattern, as CTS logs print it, then the decimal value.
    const float f = static_cast<float>(value);
    char text[64];
    std::snprintf(text, sizeof text, "0x%08" PRIx32 " (%.9g)", std::bit_cast<std::uint32_t>(f), static_cast<double>(f));
    return text;
}

std::string formatInterval(const Interval32& interval)
{
    std::string text = "[" + hexFloat(interval.lo) + ", " + hexFloat(interval.hi) + "]";
    if (interval.maybeNaN) text += " or NaN";
    return text;
}

std::string caseName(const CaseResult& r)
{
    return r.function + " " + languageName(r.language) + (r.kind == "compute" ? "" : " " + r.kind);
}

// JSON has no Inf or NaN; write those as strings.
nlohmann::json number(double value)
{
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    return value;
}

nlohmann::json intervalJson(const Interval32& interval)
{
    return {{"lo", number(interval.lo)}, {"hi", number(interval.hi)}, {"loHex", hexFloat(interval.lo)}, {"hiHex", hexFloat(interval.hi)},
            {"maybeNaN", interval.maybeNaN}};
}


} // namespace

void printReport(const ConformReport& report, std::ostream& out)
{
    for (const CaseResult& r : report.results) {
        if (r.failures == 0) continue;
        for (const Failure& f : r.firstFailures) {
            out << "FAIL " << caseName(r) << " input #" << f.inputIndex;
            if (!f.label.empty()) out << " (" << f.label << ")";
            out << "\n  inputs:";
            for (float value : f.inputs) out << " " << hexFloat(value);
            out << "\n";
            for (std::size_t j = 0; j < f.outputs.size(); ++j) {
                out << "  result[" << j << "] = " << hexFloat(f.outputs[j]) << "  allowed " << formatInterval(f.allowed[j])
                    << "  ideal " << hexFloat(f.ideal[j]) << "\n";
            }
        }
        out << caseName(r) << ": " << r.failures << "/" << r.gatedInputs << " inputs failed\n";
    }
    char line[256];
    std::snprintf(line, sizeof line, "%-44s %-4s %-8s %9s %8s %9s %12s\n", "function", "lang", "kind", "inputs", "failures",
                  "max ULP", "max abs err");
    out << "\n" << line;
    out << std::string(100, '-') << "\n";
    for (const CaseResult& r : report.results) {
        std::snprintf(line, sizeof line, "%-44s %-4s %-8s %9" PRIu64 " %8" PRIu64 " %9.2f %12.3e\n", r.function.c_str(),
                      languageName(r.language), r.kind.c_str(), r.inputs, r.failures, r.maxUlp, r.maxAbsError);
        out << line;
    }
    for (const std::string& message : report.validationMessages) out << "validation: " << message << "\n";
    std::uint64_t failures = 0;
    for (const CaseResult& r : report.results) failures += r.failures;
    std::snprintf(line, sizeof line, "%s: %zu cases, %" PRIu64 " failures, %zu validation messages on %s (%s) in %.1f s (compile %.1f s)\n",
                  report.passed() ? "PASS" : "FAIL", report.results.size(), failures, report.validationMessages.size(),
                  report.device.name.c_str(), report.device.driverInfo.c_str(), report.totalSeconds, report.compileSeconds);
    out << "\n" << line;
}

void writeJsonReport(const ConformReport& report, const std::filesystem::path& path)
{
    const DeviceInfo& d = report.device;
    nlohmann::json json;
    json["passed"] = report.passed();
    json["device"] = {{"name", d.name},
                      {"driverName", d.driverName},
                      {"driverInfo", d.driverInfo},
                      {"deviceType", d.deviceType},
                      {"apiVersion", formatApiVersion(d.apiVersion)},
                      {"driverVersion", d.driverVersion},
                      {"vendorId", d.vendorId},
                      {"deviceId", d.deviceId},
                      {"floatControls",
                       {{"denormPreserveFloat16", d.denormPreserve16},
                        {"denormPreserveFloat32", d.denormPreserve32},
                        {"denormFlushToZeroFloat16", d.denormFlushToZero16},
                        {"denormFlushToZeroFloat32", d.denormFlushToZero32},
                        {"signedZeroInfNanPreserveFloat16", d.signedZeroInfNanPreserve16},
                        {"signedZeroInfNanPreserveFloat32", d.signedZeroInfNanPreserve32}}},
                      {"shaderFloat16", d.shaderFloat16}};
    json["seed"] = report.seed;
    json["randomInputsPerFunction"] = report.randomCount;
    json["validationEnabled"] = report.validationEnabled;
    json["validationMessages"] = report.validationMessages;
    json["compileSeconds"] = report.compileSeconds;
    json["totalSeconds"] = report.totalSeconds;
    json["cases"] = nlohmann::json::array();
    for (const CaseResult& r : report.results) {
        nlohmann::json c = {{"function", r.function},
                            {"language", languageName(r.language)},
                            {"kind", r.kind},
                            {"precision", "fp32"},
                            {"inputs", r.inputs},
                            {"extremeInputs", r.extremeInputs},
                            {"gatedInputs", r.gatedInputs},
                            {"failures", r.failures},
                            {"maxUlp", r.maxUlp},
                            {"maxAbsError", r.maxAbsError}};
        c["firstFailures"] = nlohmann::json::array();
        for (const Failure& f : r.firstFailures) {
            nlohmann::json failure = {{"inputIndex", f.inputIndex}, {"label", f.label}};
            for (float value : f.inputs) failure["inputs"].push_back(number(value));
            for (float value : f.outputs) failure["outputs"].push_back(number(value));
            for (double value : f.ideal) failure["ideal"].push_back(number(value));
            for (const Interval32& interval : f.allowed) failure["allowed"].push_back(intervalJson(interval));
            c["firstFailures"].push_back(failure);
        }
        json["cases"].push_back(c);
    }
    std::ofstream file(path);
    if (!file) throw Error("--json: cannot write " + path.string());
    file << json.dump(2) << "\n";
    if (!file) throw Error("--json: error writing " + path.string());
}

} // namespace specaa
