// The fragment forms, tested for real: an offscreen draw over an analytic surface calls each
// fragment form with hardware derivatives; the model gets the same 2x2 quad values.
#pragma once

#include "conform/gate.hpp"
#include "gpu/device.hpp"
#include "conform/wrapper.hpp"

#include <cstddef>
#include <vector>

namespace specaa {

// The number of cases runFragmentCheck returns for one language (one per fragment form).
[[nodiscard]] std::size_t fragmentCaseCount();

struct FragmentPass {
    std::vector<CaseResult> cases;
    std::vector<std::uint32_t> fragmentModule; // the SPIR-V it drew with, for the report's record
};

[[nodiscard]] FragmentPass runFragmentCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language);

} // namespace specaa
