// specaa cost: what each header function costs in SPIR-V after `spirv-opt -O`, per language,
// compiler and precision: its float operations by the width they run in, and the conversions
// between fp16 and fp32. No device is needed.
#pragma once

#include "common/command.hpp"
#include "gpu/recipe.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace specaa {

struct CostOptions {
    std::vector<std::string> functions; // empty: all
    std::string jsonPath;               // also write the counts here
};

// Counts through `tree`, checked for both languages.
void runCost(const CostOptions& options, const ShaderTree& tree, std::ostream& out);

// specaa cost (common/command.hpp): --shader-root, --function, --json.
[[nodiscard]] Command addCostCommand(CLI::App& app);

} // namespace specaa
