#include "conform/commands.hpp"

#include "common/error.hpp"
#include "conform/conform.hpp"
#include "conform/eval.hpp"
#include "conform/fragment_check.hpp"
#include "catalogue/functions.hpp"
#include "conform/report.hpp"
#include "conform/study.hpp"
#include "gpu/options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <set>

namespace specaa {

namespace {

const std::vector<Language> kBothLanguages{Language::Glsl, Language::Hlsl};

Language parseLanguage(const std::string& text) { return text == "hlsl" ? Language::Hlsl : (text == "wgsl" ? Language::Wgsl : Language::Glsl); }

// --device, --validation and the shader options (--shader-root, --compiler, --precise).
void addRunOptions(CLI::App& command, RunOptions& run, ShaderOptions& shaders)
{
    command.add_option("--device", run.device, "Vulkan device: index or part of its name (default: the first)")->check(nonEmpty());
    command.add_flag("--validation", run.validation, "enable VK_LAYER_KHRONOS_validation; any message fails the run");
    addShaderOptions(command, shaders);
}

} // namespace

Command addConformCommand(CLI::App& app)
{
    struct State {
        ConformOptions conform;
        ShaderOptions shaders;
        std::string json, junit, count, seed;
        std::string language = "both";
        std::string precision = "all";
    };
    auto state = std::make_shared<State>();
    CLI::App* command = app.add_subcommand("conform", "check every header function on a Vulkan device against the model");
    addRunOptions(*command, state->conform.run, state->shaders);
    command->add_option("--count", state->count,
                        "random inputs per function and language in fp32, 0 to 2^40 (default 2^20; 1e6 is fine; fp16 takes a "
                        "quarter, relaxed and preserve runs a sixteenth)");
    command->add_option("--seed", state->seed, "seed of the random inputs, 0 to 2^64 - 1 (default 1)");
    command->add_option("--json", state->json, "write the machine-readable report to this file")->check(nonEmpty());
    command->add_option("--function", state->conform.functions, "only these functions (repeatable; default all)");
    command->add_option("--language", state->language, "glsl, hlsl, wgsl, both (glsl and hlsl, the default) or all three")
        ->check(CLI::IsMember({"glsl", "hlsl", "wgsl", "both", "all"}));
    command->add_flag("!--no-fragment", state->conform.fragment, "skip the fragment-form and compute-form passes");
    command->add_option("--skip-fragment-form", state->conform.skippedFragmentForms,
                        "a fragment form the header under test leaves out, e.g. the web paste's (repeatable; the pass fails "
                        "if the header declares it)");
    command->add_flag("!--no-preserve", state->conform.preserveNanInf, "skip the SignedZeroInfNanPreserve runs");
    command->add_option("--precision", state->precision, "fp32, fp16, relaxed (mediump/min16float) or all (default)")
        ->check(CLI::IsMember({"fp32", "fp16", "relaxed", "all"}));
    command->add_option("--junit", state->junit, "write a JUnit XML report to this file")->check(nonEmpty());
    return {command, [state] {
                ConformOptions& conform = state->conform;
                if (!state->count.empty()) conform.randomCount = parseWholeNumber("--count", state->count, std::uint64_t{1} << 40);
                if (!state->seed.empty()) conform.seed = parseWholeNumber("--seed", state->seed, ~std::uint64_t{0});
                std::set<std::string> named;
                for (const std::string& name : conform.functions) {
                    if (!named.insert(name).second) throw Error("--function " + quoteBounded(name) + " is given twice");
                }
                std::set<std::string> skipped;
                for (const std::string& name : conform.skippedFragmentForms) {
                    if (!skipped.insert(name).second) throw Error("--skip-fragment-form " + quoteBounded(name) + " is given twice");
                    if (!isFragmentForm(name)) throw Error("--skip-fragment-form " + quoteBounded(name) + " is not a fragment form");
                }
                if (!state->json.empty()) checkReportPath("--json", state->json);
                if (!state->junit.empty()) checkReportPath("--junit", state->junit);
                if (state->language == "all")
                    conform.languages = {Language::Glsl, Language::Hlsl, Language::Wgsl};
                else if (state->language != "both")
                    conform.languages = {parseLanguage(state->language)};
                if (!conform.skippedFragmentForms.empty() &&
                    std::find(conform.languages.begin(), conform.languages.end(), Language::Wgsl) != conform.languages.end()) {
                    throw Error("--skip-fragment-form: GLSL and HLSL only (WGSL has no preprocessor to stand in for a form)");
                }
                if (state->precision == "relaxed" && conform.languages == std::vector<Language>{Language::Wgsl}) {
                    throw Error("--precision relaxed: WGSL has no relaxed precision (fp32 or fp16)");
                }
                if (state->precision == "fp32") conform.precisions = {Precision::Fp32};
                if (state->precision == "fp16") conform.precisions = {Precision::Fp16};
                if (state->precision == "relaxed") conform.precisions = {Precision::Relaxed};
                ConformReport report = runConform(conform, state->shaders.resolve(conform.languages));
                printReport(report, std::cout);
                // Both reports are attempted; a conformance failure stays exit 1 whatever happens to them.
                bool written = true;
                if (!state->json.empty()) written = writeReport([&] { writeJsonReport(report, state->json); }) && written;
                if (!state->junit.empty()) written = writeReport([&] { writeJunitReport(report, state->junit); }) && written;
                if (!report.passed()) return kExitFailed;
                return written ? kExitPassed : kExitFailed; // README: 1 also when a report could not be written
            }};
}

Command addEvalCommand(CLI::App& app)
{
    struct State {
        EvalOptions eval;
        ShaderOptions shaders;
        std::string language;
        std::string precision = "fp32";
    };
    auto state = std::make_shared<State>();
    CLI::App* command = app.add_subcommand("eval", "evaluate one function on the device for inputs from a JSON file");
    addRunOptions(*command, state->eval.run, state->shaders);
    command->add_option("--function", state->eval.function, "the function's name, e.g. specaaFilterIsotropic")->required();
    command->add_option("--language,--lang", state->language, "glsl, hlsl or wgsl (--lang is its old name, kept for one release)")
        ->required()
        ->check(CLI::IsMember({"glsl", "hlsl", "wgsl"}));
    command->add_option("--precision", state->precision, "fp32 (default), fp16 or relaxed")->check(CLI::IsMember({"fp32", "fp16", "relaxed"}));
    command
        ->add_option("--input", state->eval.inputPath, "JSON array of inputs; each an array of the function's arguments in order, vectors as arrays")
        ->required()
        ->check(nonEmpty());
    return {command, [state] {
                EvalOptions& eval = state->eval;
                eval.language = parseLanguage(state->language);
                eval.precision = state->precision == "fp16" ? Precision::Fp16 : state->precision == "relaxed" ? Precision::Relaxed : Precision::Fp32;
                return runEval(eval, state->shaders.resolve({eval.language}), std::cout) == 0 ? kExitPassed : kExitFailed;
            }};
}

Command addStudyCommand(CLI::App& app)
{
    struct State {
        RunOptions run;
        ShaderOptions shaders;
    };
    auto state = std::make_shared<State>();
    CLI::App* command = app.add_subcommand("study", "print the measured tables of docs/conformance.md (grazing angles, fp16 ranges)");
    addRunOptions(*command, state->run, state->shaders);
    return {command, [state] {
                runStudy(state->run, state->shaders.resolve(kBothLanguages), std::cout);
                return kExitPassed;
            }};
}

Command addListCommand(CLI::App& app)
{
    CLI::App* command = app.add_subcommand("list", "list the functions under test with their arguments");
    return {command, [] {
                for (const FunctionSpec& spec : functionRegistry()) {
                    std::cout << spec.name << "(";
                    for (std::size_t i = 0; i < spec.args.size(); ++i) {
                        const ArgSpec& arg = spec.args[i];
                        std::cout << (i ? ", " : "") << arg.name;
                        // A matrix travels as its three distinct entries; say which.
                        if (arg.domain == Domain::Alpha2Matrix) {
                            std::cout << "[xx, xy, yy]";
                        } else if (arg.width > 1) {
                            std::cout << "[" << arg.width << "]";
                        }
                    }
                    std::cout << ") -> " << (spec.resultIsMatrix ? "2x2" : std::to_string(spec.resultWidth)) << "\n";
                }
                return kExitPassed;
            }};
}

} // namespace specaa
