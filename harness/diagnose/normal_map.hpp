// specaa diagnose, the map kinds: a normal map's term on the filtered normal's length (normal-map,
// against specaaNormalMapVarianceAlpha2 added to the roughness) and a LEAN map's term on the slope
// moments (lean-map, against specaaNormalMapCovarianceAlpha2).
#pragma once

#include "diagnose/diagnose.hpp"

#include <cstdint>
#include <ostream>
#include <vector>

namespace specaa::diagnosis {

// Each returns 0 when the port matches, 1 when it deviates (the words say how).
int runNormalMapDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::vector<std::uint32_t>& portSpirv, double sigma2,
                         double kappa, std::ostream& out);
int runLeanMapDiagnose(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::vector<std::uint32_t>& portSpirv, std::ostream& out);

} // namespace specaa::diagnosis
