// specaa diagnose, inside: the hypotheses for a derivative-kind port, the shipped filter and the
// known ways ports get it wrong, each a variant of the model in double precision; what each
// predicts, whether it explains an output, and the words a verdict says for it.
#pragma once

#include "diagnose/support.hpp"
#include "diagnose/sweep.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace specaa::diagnosis {

enum class Shape { Correct, FirstTwice, SecondTwice, SwappedAxes, Transposed, MissingAbs };

// What the kernel is a function of (isotropic ports): the shipped quadratic, c (|dndx|^2 + |dndy|^2);
// a power law c m^p of the sum or of the larger of the two squared lengths; linear in the length,
// c sqrt(|dndx|^2 + |dndy|^2); or linear in the largest component of max(|dndx|, |dndy|).
enum class KernelForm { Quadratic, PowerOfSum, PowerOfLarger, Length, ComponentMax };

struct Hypothesis {
    RoughnessDomain domain = RoughnessDomain::Alpha2; // where the kernel is added
    double coefficient = 0;                           // the kernel's factor on |d|^2
    std::string coefficientWords;                     // empty: the shipped one
    std::optional<double> clamp;                      // on the kernel (or on the sum)
    std::string clampWords;                           // empty: the shipped one
    bool clampOnSum = false;
    bool saturate = true;
    Shape shape = Shape::Correct;
    KernelForm form = KernelForm::Quadratic;
    double exponent = 1;         // a power law's p
    std::string formWords;       // empty: the quadratic kernel
    bool maxCombine = false;     // max(roughness, kernel) in the domain, not the sum
    std::optional<double> floor; // a minimum roughness in the domain (fitted)
    bool floorOnInput = false;   // raised before the kernel is added, or the result after

    [[nodiscard]] int deviations() const
    {
        return (domain != RoughnessDomain::Alpha2) + !coefficientWords.empty() + !clampWords.empty() + clampOnSum + (shape != Shape::Correct) +
               (form != KernelForm::Quadratic) + (form == KernelForm::PowerOfLarger) + maxCombine + floor.has_value();
    }
};

struct Candidates {
    std::vector<Hypothesis> all;
    Hypothesis shipped;
};

// The prediction in alpha2: 1 value (isotropic), 2 (axis-aligned) or 3 (xx, xy, yy).
[[nodiscard]] std::array<double, 3> predict(PortKind kind, const Hypothesis& h, const Sample& s);

// Whether the port's output is the prediction within the tolerance: relative to the prediction, or
// to the input roughness where that is larger.
[[nodiscard]] bool explains(PortKind kind, const std::array<double, 3>& predicted, const PortOutput& y, const Tolerance& t, const Sample& s);

// Every hypothesis for the kind, constants fitted from the port's outputs where a form needs them.
[[nodiscard]] Candidates makeCandidates(const DiagnoseOptions& o, double sigma2, double kappa, const std::vector<Sample>& samples,
                                        const std::vector<PortOutput>& outputs);

// The verdict's lines for a hypothesis, each starting with its catalogued tag.
[[nodiscard]] std::vector<std::string> deviationWords(PortKind kind, const Hypothesis& h, bool shippedSaturates, RoughnessDomain portDomain);

} // namespace specaa::diagnosis
