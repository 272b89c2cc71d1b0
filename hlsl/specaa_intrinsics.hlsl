// specaa: the HLSL building blocks of the shared body for the current precision's SPECAA_T (the
// functions behind SPECAA_MIN, SPECAA_MAX, SPECAA_ABS, SPECAA_SATURATE, SPECAA_DOT and
// SPECAA_NORMALIZE; specaa.hlsl). Included by specaa.hlsl before each inclusion of the body; not API.
// SPDX-License-Identifier: MIT
//
// Where the intrinsics run in SPECAA_T they are the intrinsics. Where they do not (glslang's HLSL
// front end on half, SPECAA_INTRINSICS_NATIVE 0: each would be an fp32 operation with a conversion
// each way) they are selects, products and one rsqrt, with the same results; for NaN a select
// returns one of the operands, which the intrinsics' contract allows too. The selects' operands are
// computed first: with a compound operand glslang may branch instead of selecting.
#if SPECAA_INTRINSICS_NATIVE
SPECAA_T specaaImplMin(SPECAA_T a, SPECAA_T b) { return SPECAA_T(min(a, b)); }
SPECAA_T2 specaaImplMin(SPECAA_T2 a, SPECAA_T2 b) { return SPECAA_T2(min(a, b)); }
SPECAA_T specaaImplMax(SPECAA_T a, SPECAA_T b) { return SPECAA_T(max(a, b)); }
SPECAA_T specaaImplAbs(SPECAA_T x) { return SPECAA_T(abs(x)); }
SPECAA_T2 specaaImplAbs(SPECAA_T2 x) { return SPECAA_T2(abs(x)); }
SPECAA_T specaaImplSaturate(SPECAA_T x) { return SPECAA_T(saturate(x)); }
SPECAA_T2 specaaImplSaturate(SPECAA_T2 x) { return SPECAA_T2(saturate(x)); }
SPECAA_T specaaImplDot(SPECAA_T3 a, SPECAA_T3 b) { return SPECAA_T(dot(a, b)); }
SPECAA_T3 specaaImplNormalize(SPECAA_T3 v) { return SPECAA_T3(normalize(v)); }
#else
// Only the half set comes here; it defines SPECAA_T_ZERO and SPECAA_T_ONE before this file.
// Vector forms select per component (HLSL's ?: on vectors). Ties return the second operand:
// max(-0, 0) and min(x, kappa) at x == kappa give the constant.
SPECAA_T specaaImplMin(SPECAA_T a, SPECAA_T b) { return a < b ? a : b; }
SPECAA_T2 specaaImplMin(SPECAA_T2 a, SPECAA_T2 b) { return a < b ? a : b; }
SPECAA_T specaaImplMax(SPECAA_T a, SPECAA_T b) { return b < a ? a : b; }
// 0 - x rather than -x, so that -0 gives +0 as abs does (with SignedZeroInfNanPreserve; without
// it the sign of a zero is not kept anyway, and spirv-opt folds 0 - x to -x).
SPECAA_T specaaImplAbs(SPECAA_T x)
{
    SPECAA_T negated = SPECAA_T_ZERO - x;
    return x <= SPECAA_T_ZERO ? negated : x;
}
SPECAA_T2 specaaImplAbs(SPECAA_T2 x)
{
    SPECAA_T2 negated = SPECAA_T_ZERO - x;
    return x <= SPECAA_T_ZERO ? negated : x;
}
SPECAA_T2 specaaImplMax(SPECAA_T2 a, SPECAA_T2 b) { return b < a ? a : b; }
SPECAA_T specaaImplSaturate(SPECAA_T x) { return specaaImplMin(specaaImplMax(x, SPECAA_T_ZERO), SPECAA_T_ONE); }
SPECAA_T2 specaaImplSaturate(SPECAA_T2 x) { return specaaImplMin(specaaImplMax(x, SPECAA_T2(SPECAA_T_ZERO, SPECAA_T_ZERO)), SPECAA_T2(SPECAA_T_ONE, SPECAA_T_ONE)); }
SPECAA_T specaaImplDot(SPECAA_T3 a, SPECAA_T3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// v * inversesqrt(dot(v, v)), the form the Vulkan precision rules give normalize: one fp32 rsqrt.
SPECAA_T3 specaaImplNormalize(SPECAA_T3 v)
{
    SPECAA_T squaredLength = specaaImplDot(v, v);
    return v * SPECAA_T(rsqrt(squaredLength));
}
#endif
#undef SPECAA_INTRINSICS_NATIVE
