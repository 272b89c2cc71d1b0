// specaa diagnose, inside: the sweep of inputs a derivative-kind port (isotropic, axis-aligned,
// anisotropic) is run on, with the contract's probes, and the port's outputs as read back.
#pragma once

#include "diagnose/diagnose.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace specaa::diagnosis {

// The contract's probes: a base sample's derivatives swapped (every filter is symmetric in them),
// rotated (isotropic: one rotation of both vectors in 3D; anisotropic: the pair mixed by a rotation
// of the screen, which keeps dU dU^T + dV dV^T; axis-aligned bounds have no such invariance) and
// doubled (no filter narrows as the normal varies more).
enum class Probe { None, Swapped, Rotated, Doubled };

struct Sample {
    std::vector<float> portInputs;    // what the port reads, in its roughness domain
    std::vector<float> shippedInputs; // the shipped function's arguments (alpha2 domain)
    std::array<double, 2> alpha2{};   // the alpha2 the port's (rounded) roughness stands for, per axis
    std::array<double, 3> du{}, dv{}; // derivatives: dndx, dndy (isotropic) or deltaU, deltaV (xy)
    Probe probe = Probe::None;        // a contract probe of base sample `base`, never fitted
    std::size_t base = 0;

    [[nodiscard]] bool zeroDerivatives() const { return du == std::array<double, 3>{} && dv == std::array<double, 3>{}; }
};

struct PortOutput {
    std::array<double, 3> alpha2{}; // the port's output in alpha2 (xx, xy, yy for a matrix)
    bool finite = true;
    bool negative = false;
};

// Roughness from smooth to fully rough, derivative lengths from 0 to the contract's limit in
// several directions and ratios, each rounded to the port's precision; followed by the contract's
// probes of every base sample with a derivative.
[[nodiscard]] std::vector<Sample> makeSweep(const DiagnoseOptions& o, double sigma2, double kappa);

} // namespace specaa::diagnosis
