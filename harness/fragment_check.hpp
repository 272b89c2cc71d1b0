// The fragment forms, tested for real: an offscreen draw over an analytic surface calls each
// fragment form with hardware derivatives; the model gets the same 2x2 quad values.
#pragma once

#include "conform.hpp"

namespace specaa {

[[nodiscard]] std::vector<CaseResult> runFragmentCheck(const VulkanContext& context, const RunOptions& options, Language language);

} // namespace specaa
