// The reports of specaa conform: the terminal table with a CTS-style failure log, the JSON
// report and the JUnit XML report.
#pragma once

#include "conform/conform.hpp"

#include <filesystem>
#include <ostream>

namespace specaa {

void printReport(const ConformReport& report, std::ostream& out);
void writeJsonReport(const ConformReport& report, const std::filesystem::path& path);
void writeJunitReport(const ConformReport& report, const std::filesystem::path& path);

} // namespace specaa
