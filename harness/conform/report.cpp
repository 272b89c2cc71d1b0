#include "conform/report.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/version.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <tuple>
#include <map>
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

std::string formatInterval(const AllowedRange& interval)
{
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.
    std::string text = "[";
    text += hexFloat(interval.lo);
    text += ", ";
    text += hexFloat(interval.hi);
    text += "]";
    if (interval.maybeNaN) text += " or NaN";
    return text;
}

std::string caseName(const CaseResult& r) { return r.function + " " + languageName(r.language) + " " + variantName(r); }

// JSON has no Inf or NaN; write those as strings.
nlohmann::json number(double value)
{
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    return value;
}

nlohmann::json intervalJson(const AllowedRange& interval)
{
    return {{"lo", number(interval.lo)},
            {"hi", number(interval.hi)},
            {"loHex", hexFloat(interval.lo)},
            {"hiHex", hexFloat(interval.hi)},
            {"maybeNaN", interval.maybeNaN}};
}

} // namespace

void printReport(const ConformReport& report, std::ostream& out)
{
    bool anyFailure = false;
    for (const CaseResult& r : report.results) {
        if (r.failures == 0) continue;
        for (const Failure& f : r.firstFailures) {
            out << "FAIL " << caseName(r) << " input #" << f.inputIndex;
            if (!f.label.empty()) out << " (" << f.label << ")";
            out << ": " << f.reason;
            out << "\n  inputs:";
            for (float value : f.inputs) out << " " << hexFloat(value);
            out << "\n";
            for (std::size_t j = 0; j < f.outputs.size(); ++j) {
                out << "  result[" << j << "] = " << hexFloat(f.outputs[j]) << "  allowed " << formatInterval(f.allowed[j]) << "  ideal "
                    << hexFloat(f.ideal[j]) << "\n";
            }
        }
        out << caseName(r) << ": " << r.failures << "/" << r.inputs << " inputs failed\n";
        anyFailure = true;
    }
    char line[320];
    std::snprintf(line, sizeof line, "%-44s %-4s %-13s %9s %8s %10s %10s %10s %11s\n", "function", "lang", "variant", "inputs", "failures", "max ULP",
                  "algo ULP", "device ULP", "max abs err");
    out << "\n" << line;
    out << std::string(127, '-') << "\n";
    for (const CaseResult& r : report.results) {
        const std::string kind = variantName(r);
        if (r.unsupported) {
            std::snprintf(line, sizeof line, "%-44s %-4s %-13s %9s  not run: the device lacks SignedZeroInfNanPreserve\n", r.function.c_str(),
                          languageName(r.language), kind.c_str(), "-");
            out << line;
            continue;
        }
        std::snprintf(line, sizeof line, "%-44s %-4s %-13s %9" PRIu64 " %8" PRIu64 " %10.2f %10.2f %10.2f %11.3e\n", r.function.c_str(),
                      languageName(r.language), kind.c_str(), r.inputs, r.failures, r.maxUlp, r.algorithmMaxUlp, r.deviceMaxUlp, r.maxAbsError);
        out << line;
    }
    for (const std::string& message : report.validationMessages) out << "validation: " << message << "\n";
    if (anyFailure && !report.precise) {
        out << "note: Vulkan lets a compiler rearrange (reassociate, distribute) arithmetic that is not NoContraction; "
               "if a failure goes away with --precise, it is such a rearrangement rather than a precision bug\n";
    }
    std::uint64_t failures = 0;
    for (const CaseResult& r : report.results) failures += r.failures;
    std::snprintf(line, sizeof line, "%s: %zu cases, %" PRIu64 " failures, %zu validation messages on %s (%s) in %.1f s (compile %.1f s)\n",
                  report.passed() ? "PASS" : "FAIL", report.results.size(), failures, report.validationMessages.size(), report.device.name.c_str(),
                  report.device.driverInfo.c_str(), report.totalSeconds, report.compileSeconds);
    out << "\n" << line;
}

void writeJsonReport(const ConformReport& report, const std::filesystem::path& path)
{
    const DeviceInfo& d = report.device;
    nlohmann::json json;
    json["specaa"] = provenanceJson(report.shaderRoot);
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
    json["precise"] = report.precise;
    json["compiledModules"] = nlohmann::json::array();
    // In a fixed order (pass, language, generator): the compile jobs finish in any order on the cores.
    std::vector<CompiledModules> modules = report.compiledModules;
    auto passRank = [](const std::string& pass) { return pass == "compute" ? 0 : pass == "fragment" ? 1 : 2; };
    std::stable_sort(modules.begin(), modules.end(), [&](const CompiledModules& a, const CompiledModules& b) {
        return std::make_tuple(passRank(a.pass), int(a.language), a.generator) < std::make_tuple(passRank(b.pass), int(b.language), b.generator);
    });
    for (const CompiledModules& m : modules) {
        json["compiledModules"].push_back({{"pass", m.pass},
                                           {"language", languageName(m.language)},
                                           {"generator", m.generator},
                                           {"modules", m.modules},
                                           {"withNoContraction", m.withNoContraction}});
    }
    json["validationMessages"] = report.validationMessages;
    json["compileSeconds"] = report.compileSeconds;
    json["totalSeconds"] = report.totalSeconds;
    json["cases"] = nlohmann::json::array();
    for (const CaseResult& r : report.results) {
        nlohmann::json c = {{"function", r.function},
                            {"language", languageName(r.language)},
                            {"kind", r.kind},
                            {"precision", precisionName(r.precision)},
                            {"signedZeroInfNanPreserve", r.preserveNanInf},
                            {"unsupported", r.unsupported},
                            {"inputs", r.inputs},
                            {"extremeInputs", r.extremeInputs},
                            {"gatedInputs", r.gatedInputs},
                            {"inContractInputs", r.inContractInputs},
                            {"failures", r.failures},
                            {"maxUlp", r.maxUlp},
                            {"maxAbsError", r.maxAbsError},
                            {"algorithmError", {{"maxUlp", r.algorithmMaxUlp}, {"maxAbs", r.algorithmMaxAbs}}},
                            {"deviceError", {{"maxUlp", r.deviceMaxUlp}, {"maxAbs", r.deviceMaxAbs}}}};
        c["firstFailures"] = nlohmann::json::array();
        for (const Failure& f : r.firstFailures) {
            nlohmann::json failure = {{"inputIndex", f.inputIndex}, {"label", f.label}, {"reason", f.reason}};
            for (float value : f.inputs) failure["inputs"].push_back(number(value));
            for (float value : f.outputs) failure["outputs"].push_back(number(value));
            for (double value : f.ideal) failure["ideal"].push_back(number(value));
            for (const AllowedRange& interval : f.allowed) failure["allowed"].push_back(intervalJson(interval));
            c["firstFailures"].push_back(failure);
        }
        c["extremeCases"] = nlohmann::json::array();
        for (const ExtremeOutcome& e : r.extremes) {
            nlohmann::json outputs = nlohmann::json::array();
            for (float value : e.outputs) outputs.push_back(number(value));
            c["extremeCases"].push_back({{"name", e.label}, {"gated", e.gated}, {"passed", e.passed}, {"outputs", outputs}});
        }
        json["cases"].push_back(c);
    }
    writeTextFileAtomically("--json", path, json.dump(2) + "\n");
}

namespace {

std::string xmlEscape(const std::string& text)
{
    std::string escaped;
    for (char c : text) {
        switch (c) {
        case '&':
            escaped += "&amp;";
            break;
        case '<':
            escaped += "&lt;";
            break;
        case '>':
            escaped += "&gt;";
            break;
        case '"':
            escaped += "&quot;";
            break;
        default:
            escaped += c;
        }
    }
    return escaped;
}

} // namespace

// One testsuite per language and kind/precision, one testcase per function; validation messages
// are one more testcase.
void writeJunitReport(const ConformReport& report, const std::filesystem::path& path)
{
    std::map<std::string, std::vector<const CaseResult*>> suites;
    for (const CaseResult& r : report.results) {
        suites[std::string("specaa.") + languageName(r.language) + "." + variantName(r)].push_back(&r);
    }
    std::ostringstream file;
    std::size_t failures = 0;
    for (const CaseResult& r : report.results) failures += r.failures ? 1 : 0;
    const bool validationFailed = !report.validationMessages.empty();
    file << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    file << "<testsuites name=\"specaa conform\" tests=\"" << report.results.size() + 1 << "\" failures=\"" << failures + (validationFailed ? 1 : 0)
         << "\" time=\"" << report.totalSeconds << "\">\n";
    for (const auto& [name, cases] : suites) {
        std::size_t suiteFailures = 0;
        for (const CaseResult* r : cases) suiteFailures += r->failures ? 1 : 0;
        file << "  <testsuite name=\"" << xmlEscape(name) << "\" tests=\"" << cases.size() << "\" failures=\"" << suiteFailures << "\">\n";
        for (const CaseResult* r : cases) {
            file << "    <testcase classname=\"" << xmlEscape(name) << "\" name=\"" << xmlEscape(r->function) << "\">\n";
            if (r->unsupported) file << "      <skipped message=\"the device lacks SignedZeroInfNanPreserve\"/>\n";
            if (r->failures) {
                file << "      <failure message=\"" << r->failures << "/" << r->inputs << " inputs failed\">";
                for (const Failure& f : r->firstFailures) {
                    file << xmlEscape("input #" + std::to_string(f.inputIndex) + (f.label.empty() ? "" : " (" + f.label + ")") + ": " + f.reason)
                         << "\n";
                }
                file << "</failure>\n";
            }
            file << "      <system-out>inputs=" << r->inputs << " maxUlp=" << r->maxUlp << " algorithmMaxUlp=" << r->algorithmMaxUlp
                 << " deviceMaxUlp=" << r->deviceMaxUlp << "</system-out>\n";
            file << "    </testcase>\n";
        }
        file << "  </testsuite>\n";
    }
    file << "  <testsuite name=\"specaa.validation\" tests=\"1\" failures=\"" << (validationFailed ? 1 : 0) << "\">\n";
    file << "    <testcase classname=\"specaa.validation\" name=\"" << xmlEscape(report.device.name) << "\">\n";
    for (const std::string& message : report.validationMessages) {
        file << "      <failure message=\"validation message\">" << xmlEscape(message) << "</failure>\n";
    }
    file << "    </testcase>\n  </testsuite>\n</testsuites>\n";
    writeTextFileAtomically("--junit", path, file.str());
}

} // namespace specaa
