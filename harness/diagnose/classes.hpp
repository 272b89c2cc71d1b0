// specaa diagnose: every class of deviation the tool can name, in one place. A verdict line starts
// with a class's tag in brackets ("  [clamp] missing clamp: ..."); `specaa diagnose --classes` prints
// this catalogue, and docs/porting.md holds that table (a test compares them).
#pragma once

#include <string>
#include <vector>

namespace specaa {

struct DeviationClass {
    const char* tag;     // the bracketed word of the verdict line
    const char* kinds;   // the ports it is named for: isotropic, axis-aligned, anisotropic, normal-map, lean-map, or all
    const char* meaning; // what it says about the port
    const char* fixture; // a file of tests/diagnose/fixtures/ that shows it
};

// In the order the verdict lists them.
[[nodiscard]] const std::vector<DeviationClass>& deviationClasses();

// Whether a verdict line's tag is one of the catalogue's.
[[nodiscard]] bool isDeviationTag(const std::string& tag);

// The catalogue as a markdown table (what --classes prints).
[[nodiscard]] std::string deviationClassesTable();

} // namespace specaa
