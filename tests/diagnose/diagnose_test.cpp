// specaa diagnose on lavapipe with the validation layers: every fixture (one per bug class, the
// engines' formulas, faithful ports) gets exactly the deviations it has, named, and no others; bad
// input gets one line and exit 2.
#include "common/process.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <set>

namespace {

using specaa::test::expectOneLineError;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

constexpr int kMatches = 0;
constexpr int kDeviates = 1;

std::string fixture(const std::string& name) { return std::string(SPECAA_SOURCE_DIR) + "/tests/diagnose/fixtures/" + name; }

// The bracketed tags of the deviation lines ("  [clamp] ..."), in order of appearance.
std::multiset<std::string> tagsOf(const std::string& out)
{
    std::multiset<std::string> tags;
    const std::regex tag("\n  \\[([a-z0-9-]+)\\] ");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), tag); it != std::sregex_iterator(); ++it) tags.insert((*it)[1]);
    return tags;
}

struct Case {
    std::string file;
    std::string arguments;
    std::multiset<std::string> tags; // empty: it must match
    std::vector<std::string> words;  // each must appear in the output
};

void expectDiagnosis(const Case& c)
{
    const auto result = runSpecaa("diagnose --validation " + fixture(c.file) + " " + c.arguments);
    SCOPED_TRACE(c.file + "\n" + result.out + result.err);
    EXPECT_TRUE(result.err.empty());
    EXPECT_EQ(tagsOf(result.out), c.tags);
    for (const std::string& word : c.words) EXPECT_NE(result.out.find(word), std::string::npos) << word;
    if (c.tags.empty()) {
        EXPECT_EQ(result.exitCode, kMatches);
        // "matches within N ulp": N below the classification tolerance, 2^-12 relative, which is at
        // most 2^12 ulp of fp32 (2^-11 relative is one ulp at the bottom of a binade of fp16).
        std::smatch match;
        ASSERT_TRUE(std::regex_search(result.out, match, std::regex("matches within ([0-9]+) ulp")));
        EXPECT_LE(std::stoll(match[1]), c.arguments.find("fp16") == std::string::npos ? 4096 : 32);
    } else {
        EXPECT_EQ(result.exitCode, kDeviates);
        EXPECT_NE(result.out.find("shown by:\n  "), std::string::npos); // at least one input that shows it
        EXPECT_EQ(result.out.find("matches within"), std::string::npos);
    }
}

const std::string kIsotropic = "--kind isotropic --entry portIsotropic --sigma2 0.25 --kappa 0.18";
const std::string kPerceptual = " --roughness-in perceptual-roughness --roughness-out perceptual-roughness";

TEST(Diagnose, FaithfulPortsMatchWithinMeasuredUlp)
{
    expectDiagnosis({"correct_alpha2.glsl", kIsotropic, {}, {"matches within", "specaaFilterIsotropic"}});
    expectDiagnosis({"correct_perceptual.glsl", kIsotropic + kPerceptual, {}, {"matches within"}});
    expectDiagnosis({"correct_parameters.hlsl", "--kind isotropic --entry portIsotropic --parameters --sigma2 0.3 --kappa 0.1", {}, {"hlsl"}});
    expectDiagnosis({"correct_fp16.glsl", kIsotropic + " --precision fp16", {}, {"fp16", "matches within"}});
    expectDiagnosis({"correct_fp16.hlsl", kIsotropic + " --precision fp16 --compiler slang", {}, {"hlsl fp16", "matches within"}});
    expectDiagnosis({"axis_correct.glsl", "--kind axis-aligned --entry portAxisAligned --sigma2 0.25", {}, {"specaaFilterAxisAligned"}});
    expectDiagnosis({"aniso_correct.glsl", "--kind anisotropic --entry portAnisotropic --sigma2 0.25", {}, {"specaaFilterAnisotropic"}});
}

TEST(Diagnose, EachBugClassIsNamed)
{
    expectDiagnosis({"alpha_domain.glsl", kIsotropic, {"domain"}, {"kernel added to alpha (GGX roughness)"}});
    expectDiagnosis({"perceptual_domain.glsl", kIsotropic + kPerceptual, {"domain"}, {"kernel added to perceptual roughness"}});
    expectDiagnosis({"double_kernel.glsl", kIsotropic, {"coefficient"}, {"2x the average kernel"}});
    expectDiagnosis({"half_kernel.glsl", kIsotropic, {"coefficient"}, {"1/2 the average kernel"}});
    expectDiagnosis({"missing_clamp.glsl", kIsotropic, {"clamp"}, {"missing clamp"}});
    // A clamp on the sum narrows rough inputs: the contract says so too, with the zero-derivative case.
    expectDiagnosis({"misplaced_clamp.glsl",
                     kIsotropic,
                     {"clamp", "contract", "contract"},
                     {"misplaced clamp", "alpha2 + kernel", "returns less than its input", "where both derivatives are zero"}});
    expectDiagnosis({"threshold_not_squared.glsl",
                     "--kind isotropic --entry portIsotropic --sigma2 0.25 --kappa 0.04",
                     {"clamp"},
                     {"threshold not squared", "sqrt(kappa) = 0.2"}});
    expectDiagnosis({"dndx_twice.glsl", kIsotropic, {"contract", "derivatives"}, {"only dndx is used", "not symmetric in dndx and dndy"}});
    expectDiagnosis({"nan_at_zero.glsl", kIsotropic + " --roughness-out alpha", {"nan-inf"}, {"NaN or Inf outputs", "yours NaN"}});
    expectDiagnosis({"fp16_relative.glsl", kIsotropic + " --precision fp16", {"fp16"}, {"fp16 failure", "follows the shipped filter"}});
    expectDiagnosis({"axis_swapped.glsl", "--kind axis-aligned --entry portAxisAligned --sigma2 0.25", {"derivatives"}, {"swapped axes"}});
    expectDiagnosis({"axis_missing_abs.glsl", "--kind axis-aligned --entry portAxisAligned --sigma2 0.25", {"derivatives"}, {"missing abs()"}});
    expectDiagnosis({"negative_output.glsl",
                     kIsotropic,
                     {"range", "contract", "contract", "coefficient", "clamp"},
                     {"negative outputs", "negative kernel", "missing saturate"}});
    expectDiagnosis({"negative_kernel.glsl",
                     kIsotropic,
                     {"contract", "contract", "coefficient"},
                     {"negative kernel", "returns less than its input roughness", "doubling them lowers the output"}});
    expectDiagnosis({"aniso_transposed.glsl",
                     "--kind anisotropic --entry portAnisotropic --sigma2 0.25",
                     {"contract", "contract", "derivatives"},
                     {"transposed delta matrix", "not symmetric in deltaU and deltaV", "rotating the screen axes"}});
}

// The engines' formulas with the constants their code names (docs/porting.md, docs/trade.md).
TEST(Diagnose, EngineFormulas)
{
    expectDiagnosis({"engine_unity_hdrp.hlsl",
                     "--kind isotropic --entry engineUnityHdrp --roughness-in smoothness --roughness-out smoothness --sigma2 0.1 --kappa 0.2",
                     {"coefficient", "clamp"},
                     {"2x the average kernel", "threshold squared"}});
    expectDiagnosis({"engine_filament.glsl",
                     "--kind isotropic --entry engineFilament --sigma2 0.15 --kappa 0.2" + kPerceptual,
                     {"coefficient", "clamp"},
                     {"2x the average kernel", "threshold squared"}});
    expectDiagnosis({"engine_godot.glsl",
                     "--kind isotropic --entry engineGodot --sigma2 0.25 --kappa 0.18" + kPerceptual,
                     {"domain", "coefficient"},
                     {"kernel added to alpha (GGX roughness)", "2x the average kernel"}});
    expectDiagnosis(
        {"engine_o3de.hlsl", "--kind isotropic --entry engineO3de --sigma2 0.25 --kappa 0.18", {"coefficient"}, {"2x the average kernel"}});
    expectDiagnosis({"engine_bevy_24427.glsl", "--kind isotropic --entry engineBevy --sigma2 0.25 --kappa 0.18", {}, {"matches within"}});
}

// Ports of real engines' code (each file's header names the repository, file and commit, and the
// diagnosis made by hand before the tool ran): each gets exactly that diagnosis.
TEST(Diagnose, RealEnginesCodeGetsItsHandDiagnosis)
{
    expectDiagnosis({"engine_threejs.glsl",
                     "--kind isotropic --entry engineThreejs" + kPerceptual,
                     {"contract", "contract", "domain", "floor", "kernel", "clamp"},
                     {"changes the roughness where both derivatives are zero", "not invariant under rotating both derivative vectors",
                      "kernel added to perceptual roughness", "raised to at least 0.0525 before the kernel is added",
                      "linear in the largest derivative component: k = 1 ", "missing clamp"}});
    expectDiagnosis({"engine_galacean.glsl",
                     "--kind isotropic --entry engineGalacean" + kPerceptual,
                     {"contract", "contract", "domain", "floor", "kernel", "clamp"},
                     {"raised to at least 0.045 after the kernel", "linear in the largest derivative component: k = 1 "}});
    expectDiagnosis({"engine_unity_hdrp_projected.hlsl",
                     "--kind isotropic --entry engineHdrpProjected --roughness-in smoothness --roughness-out smoothness --sigma2 0.1 --kappa 0.2",
                     {"contract", "contract", "domain", "coefficient", "clamp"},
                     {"kernel added in projected space", "alpha2' never exceeds 1/2", "2x the average kernel", "kappa^2 = 0.04",
                      "returns less than its input roughness"}});
    expectDiagnosis({"engine_babylon.glsl",
                     "--kind isotropic --entry engineBabylon" + kPerceptual,
                     {"combine", "kernel", "derivatives", "clamp"},
                     {"combined by max(roughness, kernel)", "power law", "in the port's perceptual roughness: k = 1 m^0.333",
                      "the larger of |dndx|^2 and |dndy|^2"}});
}

// The contract comes before any fit, and a port no known deviation explains is "unexplained", its
// nearest hypothesis shown as closest and never as a deviation.
TEST(Diagnose, ContractBreachesAndUnexplainedPortsAreSaidAsSuch)
{
    expectDiagnosis({"contract_floor.glsl",
                     kIsotropic,
                     {"contract", "floor"},
                     {"changes the roughness where both derivatives are zero", "raised to at least 0.002 after the kernel"}});
    expectDiagnosis({"contract_cap.glsl",
                     kIsotropic,
                     {"contract", "contract", "unexplained"},
                     {"returns less than its input roughness", "e.g. alpha2 ", "closest: "}});
}

// Kernels engines ship that are not the shipped quadratic: each named as what it is, its constants
// fitted (a majority rule once named three deviations the max-combined power law does not have).
TEST(Diagnose, OtherKernelFormsAreNamed)
{
    expectDiagnosis({"linear_length.glsl", kIsotropic, {"kernel", "clamp"}, {"linear in |d|: k = 0.5 sqrt(|dndx|^2 + |dndy|^2)", "missing clamp"}});
    expectDiagnosis({"aniso_projected.glsl",
                     "--kind anisotropic --entry portAnisotropic --sigma2 0.25",
                     {"contract", "domain"},
                     {"kernel added in projected space, P' = P + K", "rotating the screen axes"}});
    expectDiagnosis({"axis_linear_bound.glsl",
                     "--kind axis-aligned --entry portAxisAligned --sigma2 0.25",
                     {"kernel", "clamp"},
                     {"linear in the bound: k = 0.5 (|deltaU.x| + |deltaV.x|) per axis", "missing clamp"}});
    const std::string anisotropic = "--kind anisotropic --entry portAnisotropic --sigma2 0.25";
    expectDiagnosis({"aniso_max_combine.glsl",
                     anisotropic,
                     {"contract", "combine"},
                     {"returns less than its input roughness", "combined by max per diagonal entry, max(alpha2.x, K.xx)"}});
    expectDiagnosis({"aniso_power.glsl", anisotropic, {"kernel"}, {"power law: K = 0.5 t^-0.25 M, tr K = 0.5 t^0.75"}});
    expectDiagnosis({"aniso_linear.glsl", anisotropic, {"kernel"}, {"linear in |d|: K = 0.5 M / sqrt(tr M)"}});
    expectDiagnosis({"linear_component_max.glsl",
                     "--kind isotropic --entry portThree" + kPerceptual,
                     {"contract", "domain", "kernel", "clamp"},
                     {"not invariant under rotating both derivative vectors", "linear in the largest derivative component: k = 1 ",
                      "kernel added to perceptual roughness"}});
}

// --kind normal-map: a map term on the filtered normal's length against the shipped vMF term, its
// shape, constant, domain and clamp named (Unity HDRP's from its code, with --kappa 0.2 for its
// threshold 0.2).
TEST(Diagnose, NormalMapTermsAreNamed)
{
    expectDiagnosis({"map_correct.glsl", "--kind normal-map --entry portMap", {}, {"normal-map", "matches within"}});
    expectDiagnosis({"map_toksvig.glsl", "--kind normal-map --entry portMap", {"term"}, {"Toksvig's (1 - r) / r"}});
    expectDiagnosis({"engine_unity_hdrp_texture_normal.hlsl",
                     "--kind normal-map --entry engineHdrpTextureNormal --roughness-in smoothness --roughness-out smoothness --kappa 0.2",
                     {"constant", "clamp"},
                     {"the term's constant is 0.5, 0.25 times the shipped 2 (a quarter)", "clamped at kappa^2 = 0.04"}});
    // --kind lean-map: the LEAN term on the slope moments against specaaNormalMapCovarianceAlpha2.
    expectDiagnosis({"lean_correct.glsl", "--kind lean-map --entry portLean", {}, {"lean-map", "matches within"}});
    expectDiagnosis({"lean_beckmann.glsl",
                     "--kind lean-map --entry portLean",
                     {"contract", "constant", "clamp", "clamp"},
                     {"not positive semidefinite", "the term's constant is 1, 0.5 times the shipped 2 (a half", "variances are not clamped at 0",
                      "covariance is not clamped"}});
    expectDiagnosis({"lean_raw_moments.glsl",
                     "--kind lean-map --entry portLean",
                     {"contract", "term"},
                     {"gives a term where the map is flat", "the raw second moments E[b b^T]"}});
    expectOneLineError(runSpecaa("diagnose " + fixture("lean_correct.glsl") + " --entry portLean --kind lean-map --kappa 0.2"),
                       "a LEAN term has no constant to set");
    expectOneLineError(runSpecaa("diagnose " + fixture("map_correct.glsl") + " --entry portMap --kind lean-map"),
                       "does not have the signature of a lean-map port, mat2 portMap(vec2 meanSlope, vec3 secondMoments)");
    expectOneLineError(runSpecaa("diagnose " + fixture("map_correct.glsl") + " --entry portMap --kind normal-map --parameters"),
                       "--parameters is for the derivative kinds");
    expectOneLineError(runSpecaa("diagnose " + fixture("correct_alpha2.glsl") + " --entry portIsotropic --kind normal-map"),
                       "does not have the signature of a normal-map port, float portIsotropic(float roughness, float averageNormalLength)");
}

// Constants the port does not name: the fitted ones are reported, and naming the right ones matches.
TEST(Diagnose, UnnamedConstantsAreFittedAndReported)
{
    expectDiagnosis({"engine_o3de.hlsl",
                     "--kind isotropic --entry engineO3de",
                     {"coefficient"},
                     {"coefficient 0.5 on |d|^2", "at --sigma2 0.5 --kappa 0.18: confirm with `specaa diagnose"}});
    expectDiagnosis({"engine_o3de.hlsl", "--kind isotropic --entry engineO3de --sigma2 0.5 --kappa 0.18", {}, {"matches within"}});
}

std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text)
{
    std::ofstream(path) << text;
    return path;
}

TEST(Diagnose, BadInputIsOneLineAndExitTwo)
{
    const auto dir = scratchDirectory("diagnose-bad-input");
    const std::string correct = fixture("correct_alpha2.glsl");
    expectOneLineError(runSpecaa("diagnose " + (dir / "missing.glsl").string() + " --entry f --kind isotropic"), "no such file");
    expectOneLineError(runSpecaa("diagnose " + dir.string() + "/ --entry f --kind isotropic --language glsl"), "not a file");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry notThere --kind isotropic"), "no function 'notThere'");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind anisotropic"),
                       "does not have the signature of an anisotropic port, mat2 portIsotropic(vec2 roughnessXY, vec2 deltaU, vec2 deltaV)");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind isotropic --parameters"),
                       "float portIsotropic(float roughness, vec3 dndx, vec3 dndy, float sigma2, float kappa)");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind isotropic --precision fp16"), "f16vec3 dndx");
    const auto broken = writeFile(dir / "broken.glsl", "float broken(float a { return a; }\n");
    expectOneLineError(runSpecaa("diagnose " + broken.string() + " --entry broken --kind isotropic"), "broken.glsl' does not compile: ");
    const auto binary = writeFile(dir / "binary.glsl", std::string("\x7f"
                                                                   "ELF\x02\x01\x01\0\0\0\xff\xfe",
                                                                   12));
    expectOneLineError(runSpecaa("diagnose " + binary.string() + " --entry f --kind isotropic"), "binary.glsl' does not compile: ");
    // Just under the cap, all blanks after a '#': scanned in bounded stack (a std::regex over it overflowed).
    const auto blanks = writeFile(dir / "blanks.glsl", "#" + std::string((std::size_t{1} << 20) - 2, ' '));
    expectOneLineError(runSpecaa("diagnose " + blanks.string() + " --entry f --kind isotropic"), "no function 'f'");
    const auto large = writeFile(dir / "large.glsl", std::string((std::size_t{1} << 20) + 1, ' '));
    expectOneLineError(runSpecaa("diagnose " + large.string() + " --entry f --kind isotropic"), "is over 1 MiB");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry 'port(Isotropic' --kind isotropic"), "no function 'port(Isotropic'");
    // A 4,000,000-element local array kept lavapipe's compiler busy past 120 s and 3.3 GB: refused
    // from its SPIR-V before the device sees it.
    const auto huge = writeFile(dir / "huge.glsl", "float f(float alpha2, vec3 dndx, vec3 dndy)\n{\n    float a[4000000];\n"
                                                   "    for (int i = 0; i < 4000000; ++i) a[i] = float(i) * dot(dndx, dndy);\n"
                                                   "    return alpha2 + a[int(alpha2 * 3999999.0)];\n}\n");
    expectOneLineError(runSpecaa("diagnose " + huge.string() + " --entry f --kind isotropic"), "scalars of local storage (more than 65536)");
    const auto text = writeFile(dir / "port.txt", "float f(float a, vec3 b, vec3 c) { return a; }\n");
    expectOneLineError(runSpecaa("diagnose " + text.string() + " --entry f --kind isotropic"), "pass --language");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind isotropic --sigma2 5"), "--sigma2 must lie in");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind isotropic --kappa 0"), "--kappa must lie in");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind sideways"), "--kind");
    expectOneLineError(runSpecaa("diagnose " + correct + " --entry portIsotropic --kind anisotropic --roughness-in alpha"),
                       "an anisotropic port takes and returns alpha2");
}

// A file with its own #version (a whole engine shader's habit) is taken, the line commented out.
TEST(Diagnose, VersionLineOfTheFileIsIgnored)
{
    const auto dir = scratchDirectory("diagnose-version");
    const auto port = writeFile(dir / "port.glsl", "#version 450\nfloat f(float a, vec3 b, vec3 c) { return a; }\n");
    const auto result = runSpecaa("diagnose --validation " + port.string() + " --entry f --kind isotropic");
    EXPECT_EQ(result.exitCode, kDeviates) << result.err;
    EXPECT_NE(result.out.find("[coefficient] no kernel"), std::string::npos) << result.out;
}

} // namespace

namespace {

// A port named like the wrapper's own variables or a reserved GLSL name was told it "does not have
// the signature"; an unclosed function was reported at line 100001, past the file's end; and a port
// could bind a buffer of its own at the wrapper's output binding. Each is now said as what it is.
// A port the device does not finish: stopped at --time-limit with one line, well before a test's
// own timeout (the limit plus the run's start and its compile, a few seconds on lavapipe).
TEST(Diagnose, APortThatDoesNotFinishIsStoppedAtTheTimeLimit)
{
    const auto start = std::chrono::steady_clock::now();
    const auto result = runSpecaa("diagnose " + fixture("long_loop.glsl") + " " + kIsotropic + " --time-limit 2");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectOneLineError(result, "did not finish compiling and running 'portIsotropic' on ");
    EXPECT_NE(result.err.find("within 2 s (--time-limit"), std::string::npos) << result.err;
    EXPECT_LT(seconds, 30) << result.err;
    expectOneLineError(runSpecaa("diagnose " + fixture("correct_alpha2.glsl") + " " + kIsotropic + " --time-limit 0"), "--time-limit");
}

TEST(Diagnose, ReservedNamesEndOfFileAndOwnResourcesAreSaid)
{
    const auto dir = scratchDirectory("diagnose-reserved");
    const auto named = writeFile(dir / "named.glsl", "float invocation(float alpha2, vec3 dndx, vec3 dndy) { return alpha2; }\n");
    expectOneLineError(runSpecaa("diagnose " + named.string() + " --entry invocation --kind isotropic"), "a name the harness's wrapper uses");
    const auto reserved = writeFile(dir / "reserved.glsl", "float gl_Foo(float alpha2, vec3 dndx, vec3 dndy) { return alpha2; }\n");
    expectOneLineError(runSpecaa("diagnose " + reserved.string() + " --entry gl_Foo --kind isotropic"), "names beginning gl_ are reserved");
    const auto open = writeFile(dir / "open.glsl", "float f(float alpha2, vec3 dndx, vec3 dndy)\n{\n    return alpha2;\n");
    const auto unclosed = runSpecaa("diagnose " + open.string() + " --entry f --kind isotropic");
    expectOneLineError(unclosed, "open.glsl:5 (end of file)");
    EXPECT_EQ(unclosed.err.find("10000"), std::string::npos) << unclosed.err;
    const auto buffer = writeFile(dir / "buffer.glsl", "layout(std430, set = 0, binding = 1) buffer Evil { float evil[]; };\n"
                                                       "float f(float alpha2, vec3 dndx, vec3 dndy) { evil[0] = 7.0; return alpha2; }\n");
    expectOneLineError(runSpecaa("diagnose " + buffer.string() + " --entry f --kind isotropic"), "declares resources of its own");
    const auto push = writeFile(dir / "push.glsl", "layout(push_constant) uniform P { float scale; } p;\n"
                                                   "float f(float alpha2, vec3 dndx, vec3 dndy) { return alpha2 * p.scale; }\n");
    expectOneLineError(runSpecaa("diagnose " + push.string() + " --entry f --kind isotropic"), "declares resources of its own (push constants)");
    // A swizzle named like the entry is no clash: a port called x is checked, not refused.
    const auto x = writeFile(dir / "x.glsl", "float x(float alpha2, vec3 dndx, vec3 dndy) { return alpha2; }\n");
    const auto swizzle = runSpecaa("diagnose " + x.string() + " --entry x --kind isotropic");
    EXPECT_EQ(swizzle.err.find("wrapper uses"), std::string::npos) << swizzle.err;
}

} // namespace
