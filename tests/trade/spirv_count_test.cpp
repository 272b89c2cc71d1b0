// The class counts behind bench's class bound: lanes per unit, as spirv_count.hpp states them.
#include "trade/spirv_count.hpp"

#include "common/error.hpp"
#include "gpu/compiler.hpp"

#include <gtest/gtest.h>

namespace {

using specaa::trade::InstructionClasses;

InstructionClasses classesOf(const std::string& body)
{
    specaa::ShaderSource source;
    source.language = specaa::Language::Glsl;
    source.stage = specaa::Stage::Compute;
    source.name = "spirv-count-test";
    source.text =
        "#version 450\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { vec4 v[]; };\nvoid main()\n{\n" + body + "\n}\n";
    return specaa::trade::countOptimizedInstructions(specaa::compileToSpirv(source)).classes;
}

TEST(SpirvCount, LanesGoToTheUnitThatRunsThem)
{
    const InstructionClasses base = classesOf("v[1] = v[0];");
    InstructionClasses multiply = classesOf("v[1] = vec4(v[0].xyz * v[2].xyz, 1.0);");
    multiply -= base;
    EXPECT_EQ(multiply.fp32, 3); // a vec3 multiply: three FP32 lanes
    EXPECT_EQ(multiply.special, 0);
    InstructionClasses divide = classesOf("v[1] = vec4(v[0].x / v[2].x);");
    divide -= base;
    EXPECT_EQ(divide.special, 1); // a reciprocal ...
    EXPECT_EQ(divide.fp32, 1);    // ... and a multiply
    InstructionClasses root = classesOf("v[1] = vec4(inversesqrt(v[0].x));");
    root -= base;
    EXPECT_EQ(root.special, 1);
    InstructionClasses clamped = classesOf("v[1] = vec4(clamp(v[0].x, v[2].x, v[3].x));");
    clamped -= base;
    EXPECT_EQ(clamped.alu, 2); // a min and a max
    const specaa::trade::ClassRates& h200 = specaa::trade::classRatesByName("h200");
    std::string limiting;
    InstructionClasses work;
    work.fp32 = 128;   // one clock of FP32
    work.special = 32; // two clocks of the special-function unit: it limits
    EXPECT_DOUBLE_EQ(specaa::trade::classClocksPerPixel(work, h200, &limiting), 2.0);
    EXPECT_EQ(limiting, "special-function");
    EXPECT_THROW((void)specaa::trade::classRatesByName("rtx-9090"), specaa::Error);
}

} // namespace
