// specaa pixel-shader forms: the filters of specaa.hlsl fed by hardware screen-space derivatives.
// SPDX-License-Identifier: MIT
//
// Pixel shaders only (or any stage with derivatives, e.g. SM 6.6 compute). In a stage without
// derivatives call the core forms of specaa.hlsl with your own differences (ray cones, ray
// differentials); where the compiler names the stage (DXC's __SHADER_TARGET_STAGE) including
// this file there stops with an #error saying so. Derivatives are taken through two macros so
// that an engine can substitute its own (coarse derivatives, ray differentials,
// dynamic-resolution scale). Defaults, the finest each target has:
//   shader model 5.0 and later         ddx_fine / ddy_fine
//   Slang, per target                  ddx_fine for SPIR-V, HLSL and GLSL, dpdxFine for WGSL, ddx
//                                      (dfdx) for Metal: one source builds them all, no define
//   SPECAA_PLAIN_DERIVATIVES defined   ddx / ddy: for SPIR-V that SPIRV-Cross will turn into GLSL
//   or a shader model below 5.0        ES, which refuses the fine derivative instructions
// Define both SPECAA_DDX and SPECAA_DDY before including this file to override. The functions and
// their contracts are in ../include/specaa/shader/specaa_fragment_body.h, written once for GLSL and
// HLSL; every one calls both macros in uniform control flow and must be called in uniform control
// flow (a derivative rule).
// fp32 only: with SPECAA_ENABLE_FLOAT16 call the core forms with your own half derivatives.

#ifndef SPECAA_FRAGMENT_HLSL
#define SPECAA_FRAGMENT_HLSL 1

#include "specaa.hlsl"

#if defined(SPECAA_DDX) != defined(SPECAA_DDY)
#error "specaa: define both SPECAA_DDX and SPECAA_DDY, or neither"
#endif
// DXC names the stage; derivatives exist in pixel shaders, and from shader model 6.6 in compute,
// mesh and amplification shaders (and libraries may hold any stage).
#if defined(__SHADER_TARGET_STAGE) && defined(__SHADER_STAGE_PIXEL) && defined(__SHADER_STAGE_LIBRARY)
#if __SHADER_TARGET_STAGE != __SHADER_STAGE_PIXEL && __SHADER_TARGET_STAGE != __SHADER_STAGE_LIBRARY && \
    !(__SHADER_TARGET_MAJOR > 6 || (__SHADER_TARGET_MAJOR == 6 && __SHADER_TARGET_MINOR >= 6))
#error "specaa: specaa_fragment.hlsl needs screen-space derivatives, which this stage lacks: include specaa.hlsl and call the core forms with explicit differences"
#endif
#endif
// Nested, not `defined(X) && X < 5`: Slang warns about the undefined name even where && skips it.
#if defined(__SHADER_TARGET_MAJOR) && !defined(SPECAA_PLAIN_DERIVATIVES)
#if __SHADER_TARGET_MAJOR < 5
#define SPECAA_PLAIN_DERIVATIVES 1
#endif
#endif
#ifndef SPECAA_DDX
#if defined(SPECAA_PLAIN_DERIVATIVES)
#define SPECAA_DDX(value) ddx(value)
#define SPECAA_DDY(value) ddy(value)
#elif defined(__SLANG__)
// Slang compiles one source for many targets, and refuses ddx_fine for Metal and WGSL: pick per
// target. Metal has one derivative kind (dfdx); WGSL has dpdxFine, which Slang's ddx_fine does not
// reach, so it is named directly; every other target (SPIR-V, HLSL, GLSL) takes ddx_fine. Not API
// (specaaImpl*, like specaa_intrinsics.hlsl's building blocks).
float specaaImplSlangDdx(float value)
{
    __target_switch
    {
    case metal: return ddx(value);
    case wgsl: __intrinsic_asm "dpdxFine($0)";
    default: return ddx_fine(value);
    }
}
__generic<let N : int> vector<float, N> specaaImplSlangDdx(vector<float, N> value)
{
    __target_switch
    {
    case metal: return ddx(value);
    case wgsl: __intrinsic_asm "dpdxFine($0)";
    default: return ddx_fine(value);
    }
}
float specaaImplSlangDdy(float value)
{
    __target_switch
    {
    case metal: return ddy(value);
    case wgsl: __intrinsic_asm "dpdyFine($0)";
    default: return ddy_fine(value);
    }
}
__generic<let N : int> vector<float, N> specaaImplSlangDdy(vector<float, N> value)
{
    __target_switch
    {
    case metal: return ddy(value);
    case wgsl: __intrinsic_asm "dpdyFine($0)";
    default: return ddy_fine(value);
    }
}
#define SPECAA_DDX(value) specaaImplSlangDdx(value)
#define SPECAA_DDY(value) specaaImplSlangDdy(value)
#else
#define SPECAA_DDX(value) ddx_fine(value)
#define SPECAA_DDY(value) ddy_fine(value)
#endif
#endif

// The fragment forms, fp32 only, written once for both languages.
#define SPECAA_T float
#define SPECAA_T2 float2
#define SPECAA_T3 float3
#define SPECAA_T2X2 float2x2
#include "../include/specaa/shader/specaa_fragment_body.h"
#undef SPECAA_T
#undef SPECAA_T2
#undef SPECAA_T3
#undef SPECAA_T2X2

#endif // SPECAA_FRAGMENT_HLSL
