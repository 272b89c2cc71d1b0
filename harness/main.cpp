// specaa: conformance harness for the specaa shader headers.
//   specaa conform   every function, both languages, against the model's interval gate
//   specaa eval      one function on inputs from a JSON file, printed as JSON
//   specaa study     the measured tables of docs/conformance.md
//   specaa list      the functions under test
// Exit status: 0 pass, 1 conformance failure or validation message, 2 usage or setup error.
#include "conform.hpp"
#include "error.hpp"
#include "eval.hpp"
#include "functions.hpp"
#include "study.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitError = 2;

specaa::Language parseLanguage(const std::string& text)
{
    return text == "hlsl" ? specaa::Language::Hlsl : specaa::Language::Glsl;
}

void addRunOptions(CLI::App& command, specaa::RunOptions& run)
{
    command.add_option("--device", run.device, "Vulkan device: index or part of its name (default: the first)");
    command.add_flag("--validation", run.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    command.add_option("--shader-root", run.shaderRoot, "folder holding glsl/ and hlsl/ (default: this source tree)");
    command.add_flag("--precise", run.precise,
                     "decorate the wrappers' arithmetic NoContraction, so the compiler may not rearrange it (see docs/conformance.md)");
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"specaa: conformance harness for the specaa GLSL/HLSL specular-antialiasing headers"};
    app.require_subcommand(1);

    specaa::ConformOptions conform;
    std::string conformJson;
    std::string conformLanguage = "both";
    CLI::App* conformCommand = app.add_subcommand("conform", "check every header function on a Vulkan device against the model");
    addRunOptions(*conformCommand, conform.run);
    conformCommand->add_option("--count", conform.randomCount, "random inputs per function and language in fp32 (default 2^20; fp16 takes a quarter, relaxed and preserve runs a sixteenth)")
        ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1} << 40));
    conformCommand->add_option("--seed", conform.seed, "seed of the random inputs (default 1)");
    conformCommand->add_option("--json", conformJson, "write the machine-readable report to this file");
    conformCommand->add_option("--function", conform.functions, "only these functions (repeatable; default all)");
    conformCommand->add_option("--language", conformLanguage, "glsl, hlsl or both (default)")
        ->check(CLI::IsMember({"glsl", "hlsl", "both"}));
    conformCommand->add_flag("!--no-fragment", conform.fragment, "skip the fragment-form pass");
    conformCommand->add_flag("!--no-preserve", conform.preserveNanInf, "skip the SignedZeroInfNanPreserve runs");
    std::string conformPrecision = "all";
    conformCommand->add_option("--precision", conformPrecision, "fp32, fp16, relaxed (mediump/min16float) or all (default)")
        ->check(CLI::IsMember({"fp32", "fp16", "relaxed", "all"}));
    std::string conformJunit;
    conformCommand->add_option("--junit", conformJunit, "write a JUnit XML report to this file");

    specaa::EvalOptions eval;
    std::string evalLanguage;
    CLI::App* evalCommand = app.add_subcommand("eval", "evaluate one function on the device for inputs from a JSON file");
    addRunOptions(*evalCommand, eval.run);
    evalCommand->add_option("--function", eval.function, "the function's name, e.g. specaaFilterIsotropic")->required();
    evalCommand->add_option("--lang", evalLanguage, "glsl or hlsl")->required()->check(CLI::IsMember({"glsl", "hlsl"}));
    std::string evalPrecision = "fp32";
    evalCommand->add_option("--precision", evalPrecision, "fp32 (default), fp16 or relaxed")->check(CLI::IsMember({"fp32", "fp16", "relaxed"}));
    evalCommand->add_option("--input", eval.inputPath,
                            "JSON array of inputs; each an array of the function's arguments in order, vectors as arrays")
        ->required();

    specaa::RunOptions study;
    CLI::App* studyCommand = app.add_subcommand("study", "print the measured tables of docs/conformance.md (grazing angles, fp16 ranges)");
    addRunOptions(*studyCommand, study);

    CLI::App* listCommand = app.add_subcommand("list", "list the functions under test with their arguments");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "specaa: error: " << e.what() << " (see specaa --help)\n";
        return kExitError;
    }

    try {
        if (*listCommand) {
            for (const specaa::FunctionSpec& spec : specaa::functionRegistry()) {
                std::cout << spec.name << "(";
                for (std::size_t i = 0; i < spec.args.size(); ++i) {
                    std::cout << (i ? ", " : "") << spec.args[i].name;
                    if (spec.args[i].width > 1) std::cout << "[" << spec.args[i].width << "]";
                }
                std::cout << ") -> " << (spec.resultIsMatrix ? "2x2" : std::to_string(spec.resultWidth)) << "\n";
            }
            return 0;
        }
        if (*studyCommand) {
            specaa::runStudy(study, std::cout);
            return 0;
        }
        if (*evalCommand) {
            eval.language = parseLanguage(evalLanguage);
            eval.precision = evalPrecision == "fp16"      ? specaa::Precision::Fp16
                             : evalPrecision == "relaxed" ? specaa::Precision::Relaxed
                                                          : specaa::Precision::Fp32;
            return specaa::runEval(eval, std::cout) == 0 ? 0 : kExitFailed;
        }
        if (conformLanguage != "both") conform.languages = {parseLanguage(conformLanguage)};
        if (conformPrecision == "fp32") conform.precisions = {specaa::Precision::Fp32};
        if (conformPrecision == "fp16") conform.precisions = {specaa::Precision::Fp16};
        if (conformPrecision == "relaxed") conform.precisions = {specaa::Precision::Relaxed};
        specaa::ConformReport report = specaa::runConform(conform);
        specaa::printReport(report, std::cout);
        if (!conformJson.empty()) specaa::writeJsonReport(report, conformJson);
        if (!conformJunit.empty()) specaa::writeJunitReport(report, conformJunit);
        return report.passed() ? 0 : kExitFailed;
    } catch (const specaa::Error& e) {
        std::cerr << "specaa: error: " << e.what() << "\n";
    } catch (const vk::SystemError& e) {
        std::cerr << "specaa: error: Vulkan: " << e.what() << "\n";
    } catch (const std::exception& e) {
        std::cerr << "specaa: error: " << e.what() << "\n";
    }
    return kExitError;
}
