// specaa prefilter's command line: options, the output folder's checks, the summary table.
#include "prefilter/prefilter.hpp"
#include "prefilter/image_files.hpp"

#include "common/error.hpp"
#include "specaa/model.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

namespace specaa::prefilter {

namespace {

struct PrefilterOptions {
    std::filesystem::path input;
    std::filesystem::path outputDirectory;
    std::string green = "opengl";
    std::filesystem::path roughnessMap;
    int roughnessChannel = 0;
    double alpha = 0.0;
    bool alphaGiven = false;       // --alpha named
    bool force = false;            // --force: replace an earlier run's files in --output
    std::vector<std::string> what; // empty: mips, lean, and roughness when a base is given
};

// The output folder, checked before any image is read and made only once the inputs are read.
struct OutputFolder {
    std::filesystem::path directory;
    bool existed = false;
    std::vector<std::filesystem::path> earlierOutputs; // files of an earlier run found in it
};

// The nearest folder on the path that exists must be writable (where the folder will be made);
// a file in its place is refused. Nothing is created here.
OutputFolder checkOutputFolder(const std::filesystem::path& directory, bool force)
{
    const std::string shownPath = quoteBounded(directory.string(), 120);
    std::error_code error;
    OutputFolder folder{directory, false, {}};
    if (std::filesystem::exists(directory, error)) {
        if (!std::filesystem::is_directory(directory, error)) throw Error("--output " + shownPath + " is not a folder");
        if (access(directory.c_str(), W_OK | X_OK) != 0) throw Error("--output " + shownPath + ": not writable");
        folder.existed = true;
        for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
            if (isOutputFileName(entry.path().filename().string())) folder.earlierOutputs.push_back(entry.path());
        }
        std::sort(folder.earlierOutputs.begin(), folder.earlierOutputs.end());
        if (!folder.earlierOutputs.empty() && !force) {
            throw Error("--output " + shownPath + " holds " + std::to_string(folder.earlierOutputs.size()) + " files of an earlier run (" +
                        folder.earlierOutputs.front().filename().string() + "): pass --force to replace them, or choose another folder");
        }
        return folder;
    }
    std::filesystem::path parent = std::filesystem::absolute(directory, error).parent_path();
    while (!parent.empty() && !std::filesystem::exists(parent, error)) parent = parent.parent_path();
    if (parent.empty()) throw Error("--output " + shownPath + ": cannot be made");
    if (!std::filesystem::is_directory(parent, error))
        throw Error("--output " + shownPath + ": cannot be made: " + quoteBounded(parent.string(), 120) + " is a file");
    if (access(parent.c_str(), W_OK | X_OK) != 0)
        throw Error("--output " + shownPath + ": cannot be made in " + quoteBounded(parent.string(), 120) + " (not writable)");
    return folder;
}

double mean(const std::vector<float>& values, std::size_t stride, std::size_t offset)
{
    double sum = 0.0;
    for (std::size_t i = offset; i < values.size(); i += stride) sum += values[i];
    return sum / static_cast<double>(values.size() / stride);
}

void printHeader(const PrefilterOptions& options, const NormalMap& map, std::ostream& out)
{
    out << "specaa prefilter: " << quoteBounded(options.input.string(), 120) << ", " << map.width << " x " << map.height << ", "
        << mipLevelCount(map.width, map.height) << " levels, green " << (options.green == "directx" ? "DirectX (y flipped)" : "OpenGL") << "; "
        << map.steepTexels << " texels steeper than atan(" << kMaxSlopeLength << ") had their slope limited (" << imageFiles().version << ")\n";
    out << "level  size         mean vMF alpha2   mean LEAN alpha2 (xx+yy)/2   mean roughness\n";
}

void printLevel(std::size_t k, const MipLevel& level, const std::vector<float>* roughness, std::ostream& out)
{
    double vmf = 0.0, lean = 0.0;
    const std::size_t texels = static_cast<std::size_t>(level.width) * level.height;
    for (std::size_t t = 0; t < texels; ++t) {
        const double x = level.averageNormal[t * 3], y = level.averageNormal[t * 3 + 1], z = level.averageNormal[t * 3 + 2];
        vmf += model::normalMapVarianceAlpha2(std::sqrt(x * x + y * y + z * z));
        // In float, as an fp32 shader computes it from the stored moments (a flat map gives 0).
        const model::Mat2<float> m = model::normalMapCovarianceAlpha2(
            model::Vec2<float>(level.meanSlope[t * 2], level.meanSlope[t * 2 + 1]),
            model::Vec3<float>(level.secondMoments[t * 3], level.secondMoments[t * 3 + 1], level.secondMoments[t * 3 + 2]));
        lean += 0.5 * (static_cast<double>(m[0][0]) + m[1][1]);
    }
    char line[160];
    const std::string size = std::to_string(level.width) + "x" + std::to_string(level.height);
    if (roughness != nullptr) {
        std::snprintf(line, sizeof line, "%-6zu %-12s %-17.6g %-28.6g %.6g\n", k, size.c_str(), vmf / texels, lean / texels, mean(*roughness, 1, 0));
    } else {
        std::snprintf(line, sizeof line, "%-6zu %-12s %-17.6g %-28.6g -\n", k, size.c_str(), vmf / texels, lean / texels);
    }
    out << line;
}

int runPrefilter(const PrefilterOptions& options)
{
    Outputs outputs;
    const bool haveBase = !options.roughnessMap.empty() || options.alphaGiven;
    if (options.what.empty()) {
        outputs.roughness = haveBase;
    } else {
        outputs = {false, false, false};
        for (const std::string& item : options.what) {
            if (item == "mips") outputs.mips = true;
            if (item == "lean") outputs.lean = true;
            if (item == "roughness") outputs.roughness = true;
        }
    }
    if (outputs.roughness && !haveBase) throw Error("--what roughness needs a base: --roughness FILE or --alpha A");
    if (options.alphaGiven && !(options.alpha >= 0.0 && options.alpha <= 1.0)) {
        throw Error("--alpha " + std::to_string(options.alpha) + ": outside [0, 1]");
    }
    OutputFolder folder = checkOutputFolder(options.outputDirectory, options.force);

    const GreenConvention green = options.green == "directx" ? GreenConvention::DirectX : GreenConvention::OpenGL;
    const NormalMap map = loadNormalMap(options.input, green);
    std::optional<RoughnessBake> bake;
    if (outputs.roughness && options.roughnessMap.empty()) bake.emplace(options.alpha);
    if (outputs.roughness && !options.roughnessMap.empty()) {
        const RoughnessMap base = loadRoughnessMap(options.roughnessMap, options.roughnessChannel);
        if (base.width != map.width || base.height != map.height) {
            throw Error("--roughness " + quoteBounded(options.roughnessMap.string(), 120) + " is " + std::to_string(base.width) + " x " +
                        std::to_string(base.height) + ", the normal map " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                        ": they must be the same size");
        }
        bake.emplace(base);
    }
    // The chain's power-of-two check, before any folder or file is made.
    if ((map.width & (map.width - 1)) != 0 || (map.height & (map.height - 1)) != 0) forEachMipLevel(map, [](std::size_t, const MipLevel&) {});

    // From here on files appear; a failure removes what this run wrote (and the folder it made).
    std::error_code error;
    if (!folder.existed) {
        std::filesystem::create_directories(options.outputDirectory, error);
        if (error) throw Error("--output " + quoteBounded(options.outputDirectory.string(), 120) + ": cannot make it (" + error.message() + ")");
    }
    std::vector<std::filesystem::path> written;
    try {
        printHeader(options, map, std::cout);
        forEachMipLevel(map, [&](std::size_t k, const MipLevel& level) {
            std::optional<std::vector<float>> roughness;
            if (bake) roughness = bake->next(level);
            printLevel(k, level, roughness ? &*roughness : nullptr, std::cout);
            for (auto& file : writeLevel(options.outputDirectory, outputs, k, level, roughness ? &*roughness : nullptr)) written.push_back(file);
        });
    } catch (...) {
        for (const auto& file : written) {
            if (std::find(folder.earlierOutputs.begin(), folder.earlierOutputs.end(), file) == folder.earlierOutputs.end())
                std::filesystem::remove(file, error);
        }
        if (!folder.existed) std::filesystem::remove(options.outputDirectory, error); // only if empty
        throw;
    }
    // --force: the earlier run's files this run did not rewrite would be read as this map's levels.
    std::size_t removed = 0;
    for (const auto& file : folder.earlierOutputs) {
        if (std::find(written.begin(), written.end(), file) == written.end() && std::filesystem::remove(file, error)) ++removed;
    }
    std::cout << "wrote " << written.size() << " files (OpenEXR, float, one per level) to " << quoteBounded(options.outputDirectory.string(), 120);
    if (removed > 0) std::cout << "; removed " << removed << " files of the earlier run that this one does not write";
    std::cout << "\n";
    return kExitPassed;
}

} // namespace

Command addPrefilterCommand(CLI::App& app)
{
    auto options = std::make_shared<PrefilterOptions>();
    CLI::App* command =
        app.add_subcommand("prefilter", "a normal map's mip chain of unnormalised averages, its LEAN moments and a roughness per mip with the "
                                        "map's variance baked in (OpenEXR files; docs/prefilter.md)");
    command->add_option("input", options->input, "the normal map: any file OpenImageIO reads; 2, 3 or 4 channels; power-of-two sides")
        ->required()
        ->check(nonEmpty());
    command->add_option("--output", options->outputDirectory, "the folder for the outputs (made if missing)")->required()->check(nonEmpty());
    command->add_flag("--force", options->force, "replace the files of an earlier run in --output (and remove those this run does not write)");
    command->add_option("--green", options->green, "opengl (default: +y up the texture; glTF) or directx (+y down; flipped on load)")
        ->check(CLI::IsMember({"opengl", "directx"}));
    CLI::Option* roughness =
        command->add_option("--roughness", options->roughnessMap, "base perceptual roughness map, the normal map's size")->check(nonEmpty());
    command
        ->add_option("--roughness-channel", options->roughnessChannel,
                     "the --roughness file's channel, from 0 (default 0; glTF's metallicRoughness texture: 1)")
        ->check(CLI::Range(0, 3))
        ->needs(roughness);
    CLI::Option* alpha =
        command->add_option("--alpha", options->alpha, "constant base alpha in [0, 1] (perceptual roughness sqrt(alpha))")->excludes(roughness);
    command
        ->add_option("--what", options->what,
                     "outputs, comma-separated: mips, lean, roughness (default mips,lean and roughness when a base is given)")
        ->delimiter(',')
        ->check(CLI::IsMember({"mips", "lean", "roughness"}));
    return {command, [options, alpha] {
                options->alphaGiven = alpha->count() > 0;
                return runPrefilter(*options);
            }};
}

} // namespace specaa::prefilter
