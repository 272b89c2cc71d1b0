// specaa trade: the advice's rule (docs/trade.md, "The advice"), apart from the study so that it can
// be checked on constructed figures. Which variant to pick for a set of pixels: among those within
// the margin of the best on RMSE, flicker and bias, the cheapest.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace specaa::trade {

// One variant's figures over the pixels advised for, taken over all frames.
struct AdviceCandidate {
    double rmseToneMapped = 0; // as measured, against the reference's full estimate
    double flicker = 0;        // mean temporal standard deviation, tone-mapped
    double bias = 0;           // mean radiance over the reference's
    double cost = 0;           // time ratio to unfiltered shading, or 1 + SPIR-V / 1000 when untimed
    int spirv = 0;             // the filter's arithmetic instructions (the tie-break)
};

struct AdviceReference {
    double halfNoiseToneMapped = 0; // RMSE(half A, half B) / sqrt 2: one half's noise
    double flicker = 0;             // the reference's flicker with its own noise removed
};

// RMSE against a noise-free reference: the full reference's noise is 1/sqrt 2 of one half's, and
// independent noise adds in quadrature, E[measured^2] = true^2 + halfNoise^2 / 2.
[[nodiscard]] double noiseFreeRmse(double measuredRmse, double halfNoise);

// How far a candidate's figures are outside their margins, each in units of its margin (<= 0:
// inside; +Inf for a candidate with a non-finite figure).
struct MarginShortfalls {
    double rmse = 0, flicker = 0, bias = 0;
    [[nodiscard]] double worst() const;
    [[nodiscard]] bool within() const { return worst() <= 0; }
};

struct AdviceChoice {
    std::size_t chosen = 0;     // index into the candidates
    bool withinMargins = false; // false: none was; chosen is the least outside
    double shortfall = 0;       // chosen's worst figure outside its margin, in margins (<= 0 inside)
    std::size_t bestRmse = 0, bestFlicker = 0, bestBias = 0;
    std::vector<MarginShortfalls> shortfalls; // per candidate, against the margins the candidates set
};

// The margins the candidates set (the best RMSE, the closest flicker and bias), as the rule below
// states them; a further figure (a calibration's) is measured against them without moving them.
struct AdviceMargins {
    double bestRmse = 0, bestFlickerDistance = 0, bestBiasDistance = 0;
    double margin = 0, referenceFlicker = 0, halfNoise = 0;
    [[nodiscard]] MarginShortfalls of(const AdviceCandidate& candidate) const;
};
[[nodiscard]] AdviceMargins adviceMargins(const std::vector<AdviceCandidate>& candidates, const AdviceReference& reference, double margin);

// The rule. A candidate is within the margins when
//   noise-free RMSE <= (1 + margin) x the best noise-free RMSE,
//   |flicker - reference flicker| <= the closest candidate's distance + margin x reference flicker,
//   |bias - 1| <= the closest candidate's |bias - 1| + margin;
// of those the cheapest wins, costs within costTie being a tie won by fewer SPIR-V instructions,
// then by the earlier candidate. With none within, the one whose worst figure is the fewest margins
// outside. Candidates with a non-finite figure are never chosen; `candidates` must hold a finite one.
[[nodiscard]] AdviceChoice chooseVariant(const std::vector<AdviceCandidate>& candidates, const AdviceReference& reference, double margin,
                                         double costTie);

} // namespace specaa::trade
