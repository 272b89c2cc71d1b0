// Requests SPV_KHR_float_controls' SignedZeroInfNanPreserve in a compiled module. Neither GLSL
// nor HLSL can say it in source, so the harness adds it to the SPIR-V: without it an implementation
// may treat NaN and Inf operands as undefined values.
#pragma once

#include <cstdint>
#include <vector>

namespace specaa {

// Adds OpCapability SignedZeroInfNanPreserve, OpExtension "SPV_KHR_float_controls" and, for every
// entry point, OpExecutionMode SignedZeroInfNanPreserve for each float width in `widths`.
[[nodiscard]] std::vector<std::uint32_t> withSignedZeroInfNanPreserve(const std::vector<std::uint32_t>& spirv,
                                                                      const std::vector<std::uint32_t>& widths);

// Decorates the result of every floating-point arithmetic instruction NoContraction, which in
// Vulkan forbids both fusion and rearrangement (associativity, distributivity) of that operation.
[[nodiscard]] std::vector<std::uint32_t> withNoContraction(const std::vector<std::uint32_t>& spirv);

} // namespace specaa
