// specaa trade's report: the text tables, the JSON and the plot (plot_trade.py, spawned), from the
// study's results (scene_results.hpp). Nothing here touches the device.
#pragma once

#include "trade/scene_results.hpp"
#include "trade/trade.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace specaa::trade {

// The scene's tables: figures per variant (and per material), timings, the advice.
void printScene(const SceneResult& result, const TradeOptions& options, std::ostream& out);
// The scene as the report's JSON has it (docs/trade.md's format).
[[nodiscard]] nlohmann::json toJson(const SceneResult& result);
// --calibrate's summary over the scenes, printed and returned for the JSON.
nlohmann::json printCalibration(const std::vector<SceneResult>& results, const std::vector<Variant>& grid, std::ostream& out);
// A standing's figures against its margins, as the tables word them.
[[nodiscard]] std::string shortfallText(const Standing& s);
// --plot: the Python with matplotlib is there (checked before the device starts), and the plot drawn
// from the written report into outputDirectory. Both throw specaa::Error, one line.
void checkPlotPython();
void runPlot(const std::filesystem::path& root, const std::filesystem::path& jsonPath, const std::filesystem::path& outputDirectory);

} // namespace specaa::trade
