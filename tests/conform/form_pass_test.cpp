// The pass value lists (conform/form_pass.hpp): one list gives the order in which a pass's shader
// stores its values and the model writes them, so the generated store line and the model's writer
// must both follow it, and each must refuse what would put a value in the wrong place.
#include "conform/form_pass.hpp"

#include <gtest/gtest.h>

#include <array>

namespace {

using specaa::Language;
using namespace specaa::formpass;
using enum ValueShape;

// An input, a matrix result and an integer pair stored as floats: every way a value is spelled.
constexpr PassValue kList[] = {
    {"normalWS", Vec3, nullptr},
    {"filtered", Mat2, "specaaFilterSomething"},
    {"pixel", Vec2, "specaaQuadTilePixel", true},
};

TEST(FormPass, SizesAndOffsetsFollowTheList)
{
    static_assert(isWellFormed(kList));
    static_assert(strideOf(kList) == 3 + 4 + 2);
    static_assert(inputCountOf(kList) == 3);
    static_assert(resultCountOf(kList) == 6);
    static_assert(offsetOf(kList, "filtered") == 3 && offsetOf(kList, "pixel") == 7);
    EXPECT_THROW((void)offsetOf(kList, "absent"), specaa::Error);
    const auto cases = casesOf(kList);
    ASSERT_EQ(cases.size(), 2U);
    EXPECT_STREQ(cases[0].name, "specaaFilterSomething");
    EXPECT_EQ(cases[0].width, 4);
    EXPECT_EQ(cases[1].width, 2);
}

// An input after a result would shift every result the model writes; a name twice is ambiguous.
TEST(FormPass, AListWithAnInputAfterAResultOrANameTwiceIsRefused)
{
    constexpr PassValue inputLast[] = {{"filtered", Mat2, "specaaFilterSomething"}, {"normalWS", Vec3, nullptr}};
    constexpr PassValue nameTwice[] = {{"normalWS", Vec3, nullptr}, {"normalWS", Vec2, "specaaFilterSomething"}};
    static_assert(!isWellFormed(inputLast) && !isWellFormed(nameTwice));
    std::array<double, 4> out{};
    EXPECT_THROW(ModelValues<double>(inputLast, out.data()), specaa::Error);
}

// The constants go where each language allows and compile errors still name the file's lines:
// GLSL's after its #version line with `#line 2`, HLSL's in front with `#line 1`, WGSL's `const`
// declarations after the text.
TEST(FormPass, ConstantsKeepTheFilesLineNumbers)
{
    const std::string glsl = withConstants("#version 450\nbody\n", Language::Glsl, 37, "#define EXTRA 1\n");
    EXPECT_EQ(glsl.rfind("#version 450\n#define ALPHA2 ", 0), 0U) << glsl;
    EXPECT_NE(glsl.find("#define STRIDE 37\n#define EXTRA 1\n#line 2\nbody\n"), std::string::npos) << glsl;
    const std::string hlsl = withConstants("body\n", Language::Hlsl, 37);
    EXPECT_EQ(hlsl.rfind("#define ALPHA2 ", 0), 0U) << hlsl;
    EXPECT_NE(hlsl.find("#define SIZE 64u\n#define STRIDE 37\n#line 1\nbody\n"), std::string::npos) << hlsl;
    const std::string wgsl = withConstants("body", Language::Wgsl, 37);
    EXPECT_EQ(wgsl.rfind("body\nconst ALPHA2 = ", 0), 0U) << wgsl;
    EXPECT_NE(wgsl.find("const STRIDE = 37;\n"), std::string::npos) << wgsl;
    // A comment before #version would put the defines first, which GLSL rejects; WGSL has no #define.
    EXPECT_THROW((void)withConstants("// comment\n#version 450\nbody\n", Language::Glsl, 37), specaa::Error);
    EXPECT_THROW((void)withConstants("body", Language::Wgsl, 37, "#define EXTRA 1\n"), specaa::Error);
}

// A matrix is stored row by row: HLSL indexes m[row][column], GLSL and WGSL m[column][row].
TEST(FormPass, TheStoreLineSpellsEachValueInItsLanguage)
{
    const std::string text = "before(SPECAA_PASS_VALUES)after";
    EXPECT_EQ(withPassValues(text, kList, Language::Glsl), "before(normalWS.x, normalWS.y, normalWS.z, filtered[0][0], filtered[1][0], "
                                                           "filtered[0][1], filtered[1][1], float(pixel.x), float(pixel.y))after");
    EXPECT_EQ(withPassValues(text, kList, Language::Hlsl), "before(normalWS.x, normalWS.y, normalWS.z, filtered[0][0], filtered[0][1], "
                                                           "filtered[1][0], filtered[1][1], float(pixel.x), float(pixel.y))after");
    EXPECT_EQ(withPassValues(text, kList, Language::Wgsl), "before(normalWS.x, normalWS.y, normalWS.z, filtered[0][0], filtered[1][0], "
                                                           "filtered[0][1], filtered[1][1], f32(pixel.x), f32(pixel.y))after");
    // No marker, or two: the shader and the list no longer match one to one.
    EXPECT_THROW((void)withPassValues("values()", kList, Language::Glsl), specaa::Error);
    EXPECT_THROW((void)withPassValues("SPECAA_PASS_VALUES SPECAA_PASS_VALUES", kList, Language::Glsl), specaa::Error);
}

// The model's writer puts each result where the shader stored it, matrices in the same row order.
TEST(FormPass, TheModelWritesEachResultWhereTheShaderStoredIt)
{
    struct Pair {
        double x, y;
    };
    using Columns = std::array<std::array<double, 2>, 2>; // m[column][row], as the model indexes
    std::array<double, 6> out{};
    ModelValues<double> values(kList, out.data());
    EXPECT_FALSE(values.complete());
    values.putVec2("pixel", Pair{5.0, 6.0});
    values.putMat2("filtered", Columns{{{1.0, 3.0}, {2.0, 4.0}}}); // rows (1, 2) and (3, 4)
    EXPECT_TRUE(values.complete());
    EXPECT_EQ(out, (std::array<double, 6>{1.0, 2.0, 3.0, 4.0, 5.0, 6.0}));
}

TEST(FormPass, TheModelWriterRefusesAValueOutOfPlace)
{
    std::array<double, 6> out{};
    ModelValues<double> values(kList, out.data());
    EXPECT_THROW(values.put("normalWS", 1.0), specaa::Error); // an input: the shader's, not the model's
    EXPECT_THROW(values.put("filtered", 1.0), specaa::Error); // a matrix written as a scalar
    EXPECT_THROW(values.put("absent", 1.0), specaa::Error);
    struct Pair {
        double x, y;
    };
    values.putVec2("pixel", Pair{5.0, 6.0});
    EXPECT_THROW(values.putVec2("pixel", Pair{5.0, 6.0}), specaa::Error); // twice
    EXPECT_FALSE(values.complete());                                      // the matrix is still missing
}

} // namespace
