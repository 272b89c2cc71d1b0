// The compute forms, tested for real: a compute dispatch over an analytic surface cut into
// several surfaces lays 8x8 tiles out with specaaQuadTilePixel and calls each compute form with
// subgroup quad differences; the model gets the same quad's values and surface IDs.
#pragma once

#include "conform/gate.hpp"
#include "gpu/device.hpp"
#include "catalogue/wrapper.hpp"

#include <cstddef>
#include <vector>

namespace specaa {

// The number of cases runQuadCheck returns for one language: one per public function of
// specaa_compute.glsl / .hlsl that specaa_fragment does not declare.
[[nodiscard]] std::size_t quadCaseCount();

struct QuadPass {
    std::vector<CaseResult> cases;
    std::vector<std::uint32_t> computeModule; // the SPIR-V it dispatched, for the report's record
};

// Throws specaa::Error where the device lacks subgroup quad operations in compute.
[[nodiscard]] QuadPass runQuadCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language);

} // namespace specaa
