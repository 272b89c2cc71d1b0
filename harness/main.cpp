// specaa: conformance harness for the specaa shader headers.
//   specaa conform   every function, both languages, against the model's interval gate
//   specaa eval      one function on inputs from a JSON file, printed as JSON
//   specaa study     the measured tables of docs/conformance.md
//   specaa list      the functions under test
//   specaa diagnose  a user's port of a filter beside the shipped one: how it deviates (docs/porting.md)
//   specaa cost      each function's fp16/fp32 operations and conversions in SPIR-V (no device)
//   specaa trade     speed against accuracy of every filter on analytic scenes (harness/trade/)
//   specaa bench     the filters' cost in the trade's pass, fragment against compute, and the arithmetic bound
//   specaa view      a live window over the trade scenes (harness/view/; builds with OpenImageIO)
//   specaa prefilter a normal map's average mips, LEAN moments, baked roughness (harness/prefilter/; OpenImageIO)
// Exit status: 0 pass, 1 conformance failure or validation message, 2 usage or setup error.
// Every command registers itself the same way (common/command.hpp); this file is the table.
#include "common/command.hpp"
#include "common/error.hpp"
#include "common/version.hpp"
#include "conform/commands.hpp"
#include "diagnose/diagnose.hpp"
#include "cost/cost.hpp"
#include "trade/bench.hpp"
#include "trade/trade.hpp"
#if SPECAA_VIEW
#include "view/view.hpp"
#endif
#if SPECAA_PREFILTER
#include "prefilter/prefilter.hpp"
#endif

#include <CLI/CLI.hpp>
#include <vulkan/vulkan_raii.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

#if !SPECAA_PREFILTER
// Without OpenImageIO the command is there to say what it needs.
static specaa::Command addPrefilterNotBuilt(CLI::App& app)
{
    CLI::App* command = app.add_subcommand("prefilter", "normal-map prefiltering (not in this build: it needs OpenImageIO)");
    command->allow_extras();
    return {command,
            []() -> int { throw specaa::Error("specaa prefilter needs OpenImageIO: this specaa was built with SPECAA_TRADE_OPENIMAGEIO=OFF"); }};
}
#endif

// Every option of every command that takes a value refuses an empty one (CLI11 would read "" as 0
// or the default), and every number option refuses NaN and infinities (CLI11 reads "nan", and a
// range check compares false with it, so NaN passed every range). Set here once for all commands.
static void refuseEmptyAndNonFiniteValues(CLI::App& app)
{
    static const CLI::Validator finite(
        [](const std::string& value) {
            char* end = nullptr;
            const double number = std::strtod(value.c_str(), &end);
            return (end != value.c_str() && !std::isfinite(number)) ? std::string("not a finite number") : std::string();
        },
        "FINITE");
    for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
        for (CLI::Option* option : command->get_options([](CLI::Option*) { return true; })) {
            if (option->get_type_size_max() == 0) continue; // a flag
            option->check(specaa::nonEmpty());
            if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite); // "FLOAT" or "FLOAT:" and its checks
        }
    }
}

int main(int argc, char** argv)
{
    CLI::App app{"specaa: conformance harness for the specaa GLSL/HLSL specular-antialiasing headers"};
    app.require_subcommand(1);
    app.set_version_flag(
        "--version", [] { return specaa::versionLine(SPECAA_SOURCE_DIR); }, "specaa's version and the default shader tree's commit");

    using Register = specaa::Command (*)(CLI::App&);
    const Register registered[] = {
        &specaa::addConformCommand,
        &specaa::addEvalCommand,
        &specaa::addStudyCommand,
        &specaa::addListCommand,
        &specaa::addCostCommand,
        &specaa::trade::addTradeCommand,
        &specaa::trade::addBenchCommand,
#if SPECAA_VIEW
        &specaa::view::addViewCommand,
#endif
#if SPECAA_PREFILTER
        &specaa::prefilter::addPrefilterCommand,
#else
        &addPrefilterNotBuilt,
#endif
        &specaa::addDiagnoseCommand,
    };
    std::vector<specaa::Command> commands;
    for (Register add : registered) commands.push_back(add(app));
    refuseEmptyAndNonFiniteValues(app);

    // CLI11 answers an unknown command with "A subcommand is required"; say what was wrong. The list
    // comes from the registered commands, so a build without the viewer names no viewer.
    if (argc > 1 && argv[1][0] != '-') {
        const std::string name = argv[1];
        if (std::none_of(commands.begin(), commands.end(), [&](const specaa::Command& c) { return c.subcommand->get_name() == name; })) {
            std::string names;
            for (const specaa::Command& c : commands) names += (names.empty() ? "" : ", ") + c.subcommand->get_name();
            std::cerr << "specaa: error: unknown command " << specaa::quoteBounded(name) << " (commands: " << names << "; see specaa --help)\n";
            return specaa::kExitError;
        }
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::Success& e) { // a flag that answers and exits (diagnose --classes)
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what()) << " (see specaa --help)\n";
        return specaa::kExitError;
    }

    try {
        for (const specaa::Command& command : commands) {
            if (*command.subcommand) return command.run();
        }
    } catch (const specaa::Error& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what(), 500) << "\n";
    } catch (const vk::SystemError& e) {
        std::cerr << "specaa: error: Vulkan: " << specaa::boundedLine(e.what(), 500) << "\n";
    } catch (const std::exception& e) {
        std::cerr << "specaa: error: " << specaa::boundedLine(e.what(), 500) << "\n";
    }
    return specaa::kExitError;
}
