#include "cost/cost.hpp"

#include "gpu/options.hpp"

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/version.hpp"
#include "gpu/instruction_classes.hpp"
#include "catalogue/functions.hpp"
#include "common/parallel.hpp"
#include "cost/spirv_cost.hpp"
#include "gpu/spirv.hpp"
#include "catalogue/wrapper.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace specaa {

namespace {

struct Target {
    Language language;
    Compiler compiler;
    Precision precision;
    const char* label;
};

// Relaxed precision declares no 16-bit type: its SPIR-V is fp32, and what counts is how many
// operations carry RelaxedPrecision (the driver may run only those in fp16). Slang has no
// min16float, so it has no relaxed column.
std::vector<Target> costTargets()
{
    std::vector<Target> targets{{Language::Glsl, Compiler::Glslang, Precision::Fp32, "GLSL fp32"},
                                {Language::Glsl, Compiler::Glslang, Precision::Fp16, "GLSL fp16"},
                                {Language::Glsl, Compiler::Glslang, Precision::Relaxed, "GLSL mediump"},
                                {Language::Hlsl, Compiler::Glslang, Precision::Fp32, "HLSL fp32 glslang"},
                                {Language::Hlsl, Compiler::Glslang, Precision::Fp16, "HLSL fp16 glslang"},
                                {Language::Hlsl, Compiler::Glslang, Precision::Relaxed, "HLSL min16float"}};
#ifdef SPECAA_HAVE_SLANG
    targets.push_back({Language::Hlsl, Compiler::Slang, Precision::Fp32, "HLSL fp32 Slang"});
    targets.push_back({Language::Hlsl, Compiler::Slang, Precision::Fp16, "HLSL fp16 Slang"});
#endif
#ifdef SPECAA_HAVE_WGPU
    // WGSL through naga (wgpu-native's SPIR-V; it opens a Vulkan adapter to build the pipeline).
    targets.push_back({Language::Wgsl, Compiler::Glslang, Precision::Fp32, "WGSL fp32 naga"});
    targets.push_back({Language::Wgsl, Compiler::Glslang, Precision::Fp16, "WGSL fp16 naga"});
#endif
    return targets;
}

struct Measured {
    FloatOperationCounts counts;
    InstructionClasses classes; // lane operations by unit, of float-valued results only (the wrapper's index work left out)
};

Measured measure(const FunctionSpec& spec, const Target& target, const ShaderTree& tree)
{
    const CompileRecipe recipe{tree, target.compiler, false};
    // Arguments and results are read and written in their own type, so every conversion and
    // every fp32 operation left in the module belongs to the function.
    const auto spirv = compileComputeWrapper(spec, target.language, target.precision, recipe, false, WrapperStorage::Native);
    const auto optimized = spirv::optimizeForPerformance(spirv);
    return {countFloatOperations(optimized), classifyInstructions(optimized, true)};
}

nlohmann::json classesJson(const InstructionClasses& c)
{
    return {{"fp32", c.fp32}, {"fp16", c.fp16}, {"special", c.special}, {"alu", c.alu}, {"conversions", c.conversions}, {"shuffles", c.shuffles}};
}

std::string cell(const FloatOperationCounts& counts, Precision precision)
{
    char text[32];
    if (precision == Precision::Fp32) {
        std::snprintf(text, sizeof text, "%d", counts.fp32);
    } else if (precision == Precision::Relaxed) {
        std::snprintf(text, sizeof text, "%d of %d", counts.relaxed, counts.fp32);
    } else {
        const int length = std::snprintf(text, sizeof text, "%d/%d/%d", counts.fp16, counts.fp32, counts.conversions);
        if (counts.constantConversions) std::snprintf(text + length, sizeof text - length, "+%dc", counts.constantConversions);
    }
    return text;
}

nlohmann::json toJson(const FloatOperationCounts& counts)
{
    return {{"fp16Operations", counts.fp16},
            {"fp32Operations", counts.fp32},
            {"relaxedOperations", counts.relaxed},
            {"conversions", counts.conversions},
            {"constantConversions", counts.constantConversions},
            {"fp16ByName", counts.fp16ByName},
            {"fp32ByName", counts.fp32ByName}};
}

} // namespace

void runCost(const CostOptions& options, const ShaderTree& tree, std::ostream& out)
{
    const std::vector<const FunctionSpec*> selected = selectFunctions(options.functions);

    const std::vector<Target> targets = costTargets();
    std::vector<Measured> counts(selected.size() * targets.size());
    runJobsOnAllCores(counts.size(),
                      [&](std::size_t job) { counts[job] = measure(*selected[job / targets.size()], targets[job % targets.size()], tree); });

    out << "Float operations per function in SPIR-V after spirv-opt -O (a vector operation counts once).\n"
           "fp32 columns: operations; fp16 columns: fp16 operations / fp32 operations / conversions;\n"
           "relaxed columns (mediump, min16float): operations decorated RelaxedPrecision of all\n"
           "(+Nc: conversions of constants, which drivers fold and Debian 12's spirv-opt does not).\n";
#ifndef SPECAA_HAVE_SLANG
    out << "This build has no Slang (run ./bootstrap.sh and configure again): its columns are left out.\n";
#endif
#ifndef SPECAA_HAVE_WGPU
    out << "This build has no WGSL compiler (run ./bootstrap.sh and configure again): its columns are left out.\n";
#endif
    std::size_t nameWidth = 8;
    for (const FunctionSpec* spec : selected) nameWidth = std::max(nameWidth, spec->name.size());
    char line[512];
    std::string header = std::string("function") + std::string(nameWidth - 8, ' ');
    for (const Target& target : targets) {
        std::snprintf(line, sizeof line, " | %17s", target.label);
        header += line;
    }
    out << header << "\n" << std::string(header.size(), '-') << "\n";
    nlohmann::json report = {{"specaa", provenanceJson(tree.root())}, {"optimizer", "spirv-opt -O"}, {"functions", nlohmann::json::array()}};
    for (std::size_t f = 0; f < selected.size(); ++f) {
        std::string row = selected[f]->name + std::string(nameWidth - selected[f]->name.size(), ' ');
        nlohmann::json entry = {{"name", selected[f]->name}, {"targets", nlohmann::json::array()}};
        for (std::size_t t = 0; t < targets.size(); ++t) {
            const FloatOperationCounts& c = counts[f * targets.size() + t].counts;
            std::snprintf(line, sizeof line, " | %17s", cell(c, targets[t].precision).c_str());
            row += line;
            nlohmann::json target = toJson(c);
            target["classes"] = classesJson(counts[f * targets.size() + t].classes);
            target["language"] = languageName(targets[t].language);
            target["compiler"] = targets[t].language == Language::Wgsl ? "naga" : compilerName(targets[t].compiler);
            target["precision"] = precisionName(targets[t].precision);
            entry["targets"].push_back(std::move(target));
        }
        out << row << "\n";
        report["functions"].push_back(std::move(entry));
    }
    // The lane operations by unit of the GLSL fp32 and fp16 targets: what specaa bench's class bound
    // reads (gpu/instruction_classes.hpp; float-valued results only).
    out << "\nLane operations by unit (gpu/instruction_classes.hpp), GLSL fp32 | GLSL fp16: FP32 FMA / FP16 FMA (pair lanes) / special-function / "
           "ALU / conversion\n";
    std::size_t fp32Target = targets.size(), fp16Target = targets.size();
    for (std::size_t t = 0; t < targets.size(); ++t) {
        if (targets[t].language != Language::Glsl) continue;
        if (targets[t].precision == Precision::Fp32) fp32Target = t;
        if (targets[t].precision == Precision::Fp16) fp16Target = t;
    }
    auto unitCell = [](const InstructionClasses& c) {
        char text[96]; // five %g fields of at most 13 characters each, four slashes and the terminator
        std::snprintf(text, sizeof text, "%g/%g/%g/%g/%g", c.fp32, c.fp16, c.special, c.alu, c.conversions);
        return std::string(text);
    };
    for (std::size_t f = 0; f < selected.size() && fp32Target < targets.size(); ++f) {
        std::string row = selected[f]->name + std::string(nameWidth - selected[f]->name.size(), ' ');
        row += " | " + unitCell(counts[f * targets.size() + fp32Target].classes);
        if (fp16Target < targets.size()) row += " | " + unitCell(counts[f * targets.size() + fp16Target].classes);
        out << row << "\n";
    }
    if (!options.jsonPath.empty()) writeTextFileAtomically("--json", options.jsonPath, report.dump(2) + "\n");
}

Command addCostCommand(CLI::App& app)
{
    struct State {
        CostOptions cost;
        std::filesystem::path shaderRoot;
    };
    auto state = std::make_shared<State>();
    CLI::App* command =
        app.add_subcommand("cost", "count each function's fp16 and fp32 operations and conversions in SPIR-V after spirv-opt -O (no device)");
    addShaderRootOption(*command, state->shaderRoot, "glsl/ and hlsl/");
    command->add_option("--function", state->cost.functions, "only these functions (repeatable; default all)");
    command->add_option("--json", state->cost.jsonPath, "also write the counts to this file")->check(nonEmpty());
    return {command, [state] {
                if (!state->cost.jsonPath.empty()) checkReportPath("--json", state->cost.jsonPath);
                runCost(state->cost, ShaderTree(state->shaderRoot, {Language::Glsl, Language::Hlsl}), std::cout);
                return kExitPassed;
            }};
}

} // namespace specaa
