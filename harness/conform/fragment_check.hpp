// The fragment forms, tested for real: an offscreen draw over an analytic surface calls each
// fragment form with hardware derivatives; the model gets the same 2x2 quad values.
#pragma once

#include "conform/gate.hpp"
#include "gpu/device.hpp"
#include "catalogue/wrapper.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace specaa {

// The number of cases runFragmentCheck returns for one language (one per fragment form not skipped).
[[nodiscard]] std::size_t fragmentCaseCount(const std::vector<std::string>& skipped = {});

// Whether `name` is one of the fragment forms the pass checks.
[[nodiscard]] bool isFragmentForm(const std::string& name);

struct FragmentPass {
    std::vector<CaseResult> cases;
    std::vector<std::uint32_t> fragmentModule; // the SPIR-V it drew with, for the report's record
};

// The fragment pass's shader in `language` (every fragment form, fed by its surface): what
// runFragmentCheck compiles, for tests that read its SPIR-V.
[[nodiscard]] std::string fragmentPassSource(Language language, const std::vector<std::string>& skipped = {});

// `skipped`: fragment forms the header leaves out (ConformOptions::skippedFragmentForms).
[[nodiscard]] FragmentPass runFragmentCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language,
                                            const std::vector<std::string>& skipped = {});

} // namespace specaa
