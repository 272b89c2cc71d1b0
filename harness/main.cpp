// specaa: conformance harness for the specaa shader headers.
//   specaa conform   every function, both languages, against the model's interval gate
//   specaa eval      one function on inputs from a JSON file, printed as JSON
//   specaa study     the measured tables of docs/conformance.md
//   specaa list      the functions under test
//   specaa cost      each function's fp16/fp32 operations and conversions in SPIR-V (no device)
//   specaa trade     speed against accuracy of every filter on analytic scenes (harness/trade/)
//   specaa view      a live window over the trade scenes (harness/view/; builds with OpenImageIO)
// Exit status: 0 pass, 1 conformance failure or validation message, 2 usage or setup error.
#include "conform/conform.hpp"
#include "conform/report.hpp"
#include "common/error.hpp"
#include "gpu/options.hpp"
#include "conform/eval.hpp"
#include "conform/functions.hpp"
#include "cost/cost.hpp"
#include "conform/study.hpp"
#include "trade/trade.hpp"
#if SPECAA_VIEW
#include "view/view.hpp"
#endif

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <charconv>
#include <iostream>
#include <set>

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitError = 2;

specaa::Language parseLanguage(const std::string& text)
{
    return text == "hlsl" ? specaa::Language::Hlsl : specaa::Language::Glsl;
}

// A whole number written as digits ("1048576") or in exponent form ("1e6", "2.5e3"), exactly;
// nothing is wrapped, truncated or rounded: a sign, a fraction or a value above `maximum` is refused.
std::uint64_t parseWholeNumber(const std::string& option, const std::string& text, std::uint64_t maximum)
{
    auto refuse = [&] {
        return specaa::Error(option + ": " + specaa::quoteBounded(text) + " is not a whole number from 0 to " + std::to_string(maximum));
    };
    std::string digits;
    long long exponent = 0; // value = digits * 10^exponent
    std::size_t i = 0;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) digits += text[i];
    if (i < text.size() && text[i] == '.') {
        for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i, --exponent) digits += text[i];
    }
    if (digits.empty()) throw refuse();
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        ++i;
        if (i < text.size() && text[i] == '+') ++i;
        long long written = 0;
        const auto [end, error] = std::from_chars(text.data() + i, text.data() + text.size(), written);
        if (error != std::errc{} || end == text.data() + i || written > 64) throw refuse();
        exponent += written;
        i = static_cast<std::size_t>(end - text.data());
    }
    if (i != text.size()) throw refuse();
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
    for (; exponent < 0; ++exponent) {
        if (digits.back() != '0') throw refuse(); // a fraction
        digits.pop_back();
        if (digits.empty()) digits = "0";
    }
    if (digits != "0") digits.append(static_cast<std::size_t>(exponent), '0');
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error != std::errc{} || end != digits.data() + digits.size() || value > maximum) throw refuse();
    return value;
}

// Report files are checked before any device work, so that a bad path never costs a whole run (and
// never hides its verdict); the file itself is written at the end.
void checkReportPath(const std::string& option, const std::string& path)
{
    namespace fs = std::filesystem;
    const std::string shown = specaa::quoteBounded(path, 120);
    std::error_code error;
    if (fs::is_directory(path, error)) throw specaa::Error(option + " " + shown + " is a directory");
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    if (!fs::is_directory(parent, error)) throw specaa::Error(option + " " + shown + ": its folder does not exist");
    const bool exists = fs::exists(path, error);
    if (access(exists ? path.c_str() : parent.c_str(), W_OK) != 0) throw specaa::Error(option + " " + shown + ": not writable");
}

// Writes one report; a failure is one line on stderr and does not stop the other report.
template <class Write> bool writeReport(Write write)
{
    try {
        write();
        return true;
    } catch (const std::exception& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what()) << "\n";
        return false;
    }
}

const CLI::Validator kNonEmpty(
    [](const std::string& value) { return value.empty() ? std::string("an empty value") : std::string(); }, "NONEMPTY");

void addRunOptions(CLI::App& command, specaa::RunOptions& run, specaa::ShaderOptions& shaders)
{
    command.add_option("--device", run.device, "Vulkan device: index or part of its name (default: the first)")->check(kNonEmpty);
    command.add_flag("--validation", run.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    specaa::addShaderOptions(command, shaders);
}

const std::vector<specaa::Language> kBothLanguages{specaa::Language::Glsl, specaa::Language::Hlsl};

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"specaa: conformance harness for the specaa GLSL/HLSL specular-antialiasing headers"};
    app.require_subcommand(1);

    specaa::ConformOptions conform;
    specaa::ShaderOptions conformShaders;
    std::string conformJson;
    std::string conformLanguage = "both";
    CLI::App* conformCommand = app.add_subcommand("conform", "check every header function on a Vulkan device against the model");
    addRunOptions(*conformCommand, conform.run, conformShaders);
    std::string conformCount, conformSeed;
    conformCommand->add_option("--count", conformCount, "random inputs per function and language in fp32, 0 to 2^40 (default 2^20; 1e6 is fine; fp16 takes a quarter, relaxed and preserve runs a sixteenth)");
    conformCommand->add_option("--seed", conformSeed, "seed of the random inputs, 0 to 2^64 - 1 (default 1)");
    conformCommand->add_option("--json", conformJson, "write the machine-readable report to this file")->check(kNonEmpty);
    conformCommand->add_option("--function", conform.functions, "only these functions (repeatable; default all)");
    conformCommand->add_option("--language", conformLanguage, "glsl, hlsl or both (default)")
        ->check(CLI::IsMember({"glsl", "hlsl", "both"}));
    conformCommand->add_flag("!--no-fragment", conform.fragment, "skip the fragment-form pass");
    conformCommand->add_flag("!--no-preserve", conform.preserveNanInf, "skip the SignedZeroInfNanPreserve runs");
    std::string conformPrecision = "all";
    conformCommand->add_option("--precision", conformPrecision, "fp32, fp16, relaxed (mediump/min16float) or all (default)")
        ->check(CLI::IsMember({"fp32", "fp16", "relaxed", "all"}));
    std::string conformJunit;
    conformCommand->add_option("--junit", conformJunit, "write a JUnit XML report to this file")->check(kNonEmpty);

    specaa::EvalOptions eval;
    specaa::ShaderOptions evalShaders;
    std::string evalLanguage;
    CLI::App* evalCommand = app.add_subcommand("eval", "evaluate one function on the device for inputs from a JSON file");
    addRunOptions(*evalCommand, eval.run, evalShaders);
    evalCommand->add_option("--function", eval.function, "the function's name, e.g. specaaFilterIsotropic")->required();
    evalCommand->add_option("--language,--lang", evalLanguage, "glsl or hlsl (--lang is its old name, kept for one release)")->required()->check(CLI::IsMember({"glsl", "hlsl"}));
    std::string evalPrecision = "fp32";
    evalCommand->add_option("--precision", evalPrecision, "fp32 (default), fp16 or relaxed")->check(CLI::IsMember({"fp32", "fp16", "relaxed"}));
    evalCommand->add_option("--input", eval.inputPath,
                            "JSON array of inputs; each an array of the function's arguments in order, vectors as arrays")
        ->required()
        ->check(kNonEmpty);

    specaa::RunOptions study;
    specaa::ShaderOptions studyShaders;
    CLI::App* studyCommand = app.add_subcommand("study", "print the measured tables of docs/conformance.md (grazing angles, fp16 ranges)");
    addRunOptions(*studyCommand, study, studyShaders);

    CLI::App* listCommand = app.add_subcommand("list", "list the functions under test with their arguments");

    specaa::CostOptions cost;
    std::filesystem::path costShaderRoot;
    CLI::App* costCommand =
        app.add_subcommand("cost", "count each function's fp16 and fp32 operations and conversions in SPIR-V after spirv-opt -O (no device)");
    specaa::addShaderRootOption(*costCommand, costShaderRoot, "glsl/ and hlsl/");
    costCommand->add_option("--function", cost.functions, "only these functions (repeatable; default all)");
    costCommand->add_option("--json", cost.jsonPath, "also write the counts to this file")->check(kNonEmpty);

    specaa::trade::TradeOptions trade;
    CLI::App* tradeCommand = app.add_subcommand("trade", "render analytic scenes with every filter against a supersampled reference; time each");
    specaa::trade::addTradeOptions(*tradeCommand, trade);

#if SPECAA_VIEW
    specaa::view::ViewOptions view;
    CLI::App* viewCommand = app.add_subcommand("view", "a live window over the trade scenes: switch variants, see the reference and the error");
    specaa::view::addViewOptions(*viewCommand, view);
#endif

    // CLI11 answers an unknown command with "A subcommand is required"; say what was wrong.
    if (argc > 1 && argv[1][0] != '-') {
        const std::string command = argv[1];
        const auto commands = app.get_subcommands([](CLI::App*) { return true; });
        if (std::none_of(commands.begin(), commands.end(), [&](CLI::App* c) { return c->get_name() == command; })) {
            // The list comes from the registered commands, so a build without the viewer names no viewer.
            std::string names;
            for (CLI::App* c : commands) names += (names.empty() ? "" : ", ") + c->get_name();
            std::cerr << "specaa: error: unknown command " << specaa::quoteBounded(command) << " (commands: " << names
                      << "; see specaa --help)\n";
            return kExitError;
        }
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what()) << " (see specaa --help)\n";
        return kExitError;
    }

    try {
        if (*listCommand) {
            for (const specaa::FunctionSpec& spec : specaa::functionRegistry()) {
                std::cout << spec.name << "(";
                for (std::size_t i = 0; i < spec.args.size(); ++i) {
                    const specaa::ArgSpec& arg = spec.args[i];
                    std::cout << (i ? ", " : "") << arg.name;
                    // A matrix travels as its three distinct entries; say which.
                    if (arg.domain == specaa::Domain::Alpha2Matrix) {
                        std::cout << "[xx, xy, yy]";
                    } else if (arg.width > 1) {
                        std::cout << "[" << arg.width << "]";
                    }
                }
                std::cout << ") -> " << (spec.resultIsMatrix ? "2x2" : std::to_string(spec.resultWidth)) << "\n";
            }
            return 0;
        }
        if (*costCommand) {
            if (!cost.jsonPath.empty()) checkReportPath("--json", cost.jsonPath);
            specaa::runCost(cost, specaa::ShaderTree(costShaderRoot, kBothLanguages), std::cout);
            return 0;
        }
#if SPECAA_VIEW
        if (*viewCommand) return specaa::view::runView(view, specaa::ShaderOptions{view.shaderRoot}.resolve({specaa::Language::Glsl})) == 0 ? 0 : kExitFailed;
#endif
        if (*tradeCommand) {
            return specaa::trade::runTrade(trade, specaa::ShaderOptions{trade.shaderRoot}.resolve({specaa::Language::Glsl}), std::cout) == 0 ? 0 : kExitFailed;
        }
        if (*studyCommand) {
            specaa::runStudy(study, studyShaders.resolve(kBothLanguages), std::cout);
            return 0;
        }
        if (*evalCommand) {
            eval.language = parseLanguage(evalLanguage);
            eval.precision = evalPrecision == "fp16"      ? specaa::Precision::Fp16
                             : evalPrecision == "relaxed" ? specaa::Precision::Relaxed
                                                          : specaa::Precision::Fp32;
            return specaa::runEval(eval, evalShaders.resolve({eval.language}), std::cout) == 0 ? 0 : kExitFailed;
        }
        if (!conformCount.empty()) conform.randomCount = parseWholeNumber("--count", conformCount, std::uint64_t{1} << 40);
        if (!conformSeed.empty()) conform.seed = parseWholeNumber("--seed", conformSeed, ~std::uint64_t{0});
        std::set<std::string> named;
        for (const std::string& name : conform.functions) {
            if (!named.insert(name).second) throw specaa::Error("--function " + specaa::quoteBounded(name) + " is given twice");
        }
        if (!conformJson.empty()) checkReportPath("--json", conformJson);
        if (!conformJunit.empty()) checkReportPath("--junit", conformJunit);
        if (conformLanguage != "both") conform.languages = {parseLanguage(conformLanguage)};
        if (conformPrecision == "fp32") conform.precisions = {specaa::Precision::Fp32};
        if (conformPrecision == "fp16") conform.precisions = {specaa::Precision::Fp16};
        if (conformPrecision == "relaxed") conform.precisions = {specaa::Precision::Relaxed};
        specaa::ConformReport report = specaa::runConform(conform, conformShaders.resolve(conform.languages));
        specaa::printReport(report, std::cout);
        // Both reports are attempted; a conformance failure stays exit 1 whatever happens to them.
        bool written = true;
        if (!conformJson.empty()) written = writeReport([&] { specaa::writeJsonReport(report, conformJson); }) && written;
        if (!conformJunit.empty()) written = writeReport([&] { specaa::writeJunitReport(report, conformJunit); }) && written;
        if (!report.passed()) return kExitFailed;
        return written ? 0 : kExitError;
    } catch (const specaa::Error& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what(), 500) << "\n";
    } catch (const vk::SystemError& e) {
        std::cerr << "specaa: error: Vulkan: " << specaa::boundedLine(e.what(), 500) << "\n";
    } catch (const std::exception& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what(), 500) << "\n";
    }
    return kExitError;
}
