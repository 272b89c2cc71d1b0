// specaa study: the measured tables of docs/conformance.md, computed on the device through the
// shipped headers: slope against projected space at grazing angles, and where fp16 is safe.
#pragma once

#include "gpu/device.hpp"
#include "catalogue/wrapper.hpp"

#include <ostream>

namespace specaa {

void runStudy(const RunOptions& options, const CompileRecipe& recipe, std::ostream& out);

} // namespace specaa
