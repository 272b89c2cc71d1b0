// specaa conform: every header function, in each language, against the model's interval gate.
#pragma once

#include "conform/gate.hpp"
#include "gpu/device.hpp"
#include "gpu/recipe.hpp"
#include "catalogue/wrapper.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace specaa {

struct ConformOptions {
    RunOptions run;
    std::uint64_t randomCount = 1ULL << 20; // random inputs per function in fp32, on top of the extreme cases (see randomInputsOf)
    std::uint64_t seed = 1;
    std::vector<std::string> functions; // empty: all
    std::vector<Language> languages{Language::Glsl, Language::Hlsl};
    std::vector<Precision> precisions{Precision::Fp32, Precision::Fp16, Precision::Relaxed};
    // Also run each wrapper with SignedZeroInfNanPreserve, where non-finite inputs are gated too
    // (on the extreme cases plus randomCount / 16 random inputs).
    bool preserveNanInf = true;
    bool fragment = true; // also run the fragment-form pass
    // Fragment forms the header under test leaves out (the web paste): the pass's shader defines
    // each as a macro of zeros, so one the header still declares fails to compile, and one it
    // lacks but that is not named here fails as undeclared; either way no form is skipped unseen.
    std::vector<std::string> skippedFragmentForms;
};

// Random inputs one run takes: randomCount in fp32, a quarter in fp16, a sixteenth in relaxed
// precision and with SignedZeroInfNanPreserve (each the start of the function's one stream).
[[nodiscard]] std::uint64_t randomInputsOf(std::uint64_t randomCount, Precision precision, bool preserve);

// The modules of one pass and language that one compiler wrote, as read back from their SPIR-V (the
// generator word of the header, the NoContraction decorations): what --compiler and --precise
// reached, pass by pass.
struct CompiledModules {
    std::string pass; // "compute", "fragment" or "quad" (the compute forms)
    Language language = Language::Glsl;
    std::string generator;
    std::size_t modules = 0;
    std::size_t withNoContraction = 0;
};

struct ConformReport {
    DeviceInfo device;
    std::uint64_t seed = 0;
    std::uint64_t randomCount = 0;
    std::vector<CaseResult> results;
    std::vector<std::string> validationMessages;
    bool validationEnabled = false;
    bool precise = false;
    std::vector<CompiledModules> compiledModules;
    double compileSeconds = 0.0;
    double totalSeconds = 0.0;
    std::filesystem::path shaderRoot; // the tree the headers came from (the JSON names its commit)
    [[nodiscard]] bool passed() const;
};

[[nodiscard]] ConformReport runConform(const ConformOptions& options, const CompileRecipe& recipe);

} // namespace specaa
