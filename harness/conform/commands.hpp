// The commands over the conformance registry: conform, eval, study and list (common/command.hpp).
#pragma once

#include "common/command.hpp"

namespace specaa {

[[nodiscard]] Command addConformCommand(CLI::App& app);
[[nodiscard]] Command addEvalCommand(CLI::App& app);
[[nodiscard]] Command addStudyCommand(CLI::App& app);
[[nodiscard]] Command addListCommand(CLI::App& app);

} // namespace specaa
