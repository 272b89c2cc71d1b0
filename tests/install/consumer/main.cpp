// Uses the installed (or sub-project) specaa: the model gives the documented value, and the GLSL
// folder the build was told about holds the header. Exit status 0 only if both hold.
#include <specaa/model.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

int main()
{
    // alpha2 0.25 plus sigma2 * (|dn/dx|^2 + |dn/dy|^2) = 0.25 * (0.01 + 0.04), below kappa.
    const double filtered = specaa::model::filterIsotropic(0.25, glm::dvec3(0.1, 0.0, 0.0), glm::dvec3(0.0, 0.2, 0.0), 0.25, 0.18);
    const bool modelOk = std::abs(filtered - 0.2625) < 1e-15;
    const bool headerOk = std::filesystem::is_regular_file(std::filesystem::path(SPECAA_GLSL_DIR) / "specaa_fragment.glsl");
    std::printf("specaa consumer: model %s, headers %s\n", modelOk ? "ok" : "WRONG", headerOk ? "found" : "MISSING");
    return modelOk && headerOk ? 0 : 1;
}
