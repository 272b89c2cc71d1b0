// specaa: geometric specular antialiasing by NDF filtering, HLSL drop-in header.
// SPDX-License-Identifier: MIT
//
// Widens GGX roughness by the spread of the half vector (forward shading) or of the normal
// (deferred shading) over a pixel, estimated from screen-space differences:
//   Kaplanyan, Hill, Patney, Lefohn 2016, "Filtering Distributions of Normals for Shading Antialiasing";
//   Tokuyoshi, Kaplanyan 2019, "Improved Geometric Specular Antialiasing" (I3D);
//   Tokuyoshi, Kaplanyan 2021, "Stable Geometric Specular Antialiasing with Projected-Space NDF
//   Filtering" (JCGT 10(2)).
//
// INPUT CONTRACT (all functions)
//   * Roughness is passed in the domain named by the argument: `alpha2` is GGX alpha squared
//     (alpha = perceptualRoughness^2), never perceptual roughness or smoothness. Convert with the
//     specaa*From* helpers below; adding the kernel to the wrong domain is the most common bug.
//   * `deltaU`/`deltaV` are screen-space differences over one pixel step in x and y (ddx/ddy) of the
//     quantity named by the function; units: that quantity per pixel.
//   * `sigma2` is the variance of the Gaussian pixel filter in pixels^2, `kappa` the clamp on the
//     kernel's contribution to alpha2. Presets: SPECAA_SIGMA2_I3D2019, SPECAA_SIGMA2_JCGT2021,
//     SPECAA_KAPPA_DEFAULT. Overloads without them use SPECAA_DEFAULT_SIGMA2 / SPECAA_DEFAULT_KAPPA.
//   * Tangent-space vectors (suffix TS) are (dot(t, w), dot(b, w), dot(n, w)) for a world vector w.
//   * Stateless: no uniforms, no globals; every name starts with specaa / SPECAA_ (specaaImpl* and
//     SPECAA_T* are internal building blocks, not API).
//
// INCLUDE (glslang -D and Slang are tested; written for DXC too, untested: none here; SM 5.0 or later)
//   #include "specaa.hlsl"            // core forms: explicit derivatives, any shader stage
//   #include "specaa_fragment.hlsl"   // pixel-shader forms: derivatives through SPECAA_DDX / SPECAA_DDY
// Or paste one self-contained file: single/hlsl/specaa.hlsl or single/hlsl/specaa_fragment.hlsl
// (generated from these headers; docs/adoption.md).
//
// OPTIONS (#define before including)
//   SPECAA_DEFAULT_SIGMA2   sigma^2 used by the short overloads (default SPECAA_SIGMA2_JCGT2021)
//   SPECAA_DEFAULT_KAPPA    kappa used by the short overloads (default SPECAA_KAPPA_DEFAULT = 0.18)
//   SPECAA_ENABLE_FLOAT16   also declare every function for half / half2 / half3 / half2x2, as
//                           overloads of the same names (needs real 16-bit types: DXC
//                           -enable-16bit-types, glslang -D with 16-bit types enabled; without
//                           them half is float and the overloads would collide). glslang's HLSL
//                           front end evaluates intrinsics on half in fp32: for it the half set
//                           avoids all but sqrt and rsqrt (SPECAA_HLSL_HALF_INTRINSICS_NATIVE
//                           below; `specaa cost` counts what is left).
//   SPECAA_HLSL_MIN16FLOAT  declare the default set over min16float instead of float (relaxed
//                           precision: each operation may run in fp16 or fp32). glslang treats
//                           min16float as float when resolving overloads, so it replaces the float
//                           set rather than adding to it. In GLSL the same is `precision mediump float;`
//                           before the include.
//
// CONTRACT LIMITS AND NaN/Inf (checked by specaa conform for every conforming implementation)
//   Inside each function's contract (roughness in [0, 1], derivatives finite with
//   |d| <= sqrt(largest finite) / 4 = 4.6e18 in fp32 and 64 in fp16, sigma2 in [1/256, 1], kappa in
//   [0, 1], unit vectors within 1% of length 1; for the matrix GGX, alpha2 matrices with eigenvalues
//   in [2^-16, 1] in fp32 and [2^-6, 1] in fp16 / relaxed, as each function states) no intermediate
//   can overflow, and the results are finite. Outside it: with the SignedZeroInfNanPreserve execution mode results follow IEEE rules as
//   each contract says (min/max/clamp may return either operand for NaN); without it a NaN or Inf
//   operand, or an overflowing intermediate, gives an undefined value. Nothing here loops or
//   branches on data, so no input can hang a shader.

#ifndef SPECAA_HLSL
#define SPECAA_HLSL 1

// sigma^2 of the Gaussian pixel filter, pixels^2.
#define SPECAA_SIGMA2_I3D2019 0.25                  // sigma = 1/2 pixel (I3D 2019 slides)
#define SPECAA_SIGMA2_JCGT2021 0.159154943091895336 // 1/(2 pi): unit peak, like a 1-pixel box (JCGT 2021)
// Clamp on the kernel's contribution to alpha^2 (I3D 2019 and JCGT 2021).
#define SPECAA_KAPPA_DEFAULT 0.18
// 1/pi, for the GGX normal distribution.
#define SPECAA_INV_PI 0.318309886183790672
// 2^-14, the smallest normal binary16 value: the guard against 0/0 in the eigen split and G2. One
// constant that is a normal number in every precision here (an fp32-sized guard would flush to 0
// where relaxed precision runs in fp16).
#define SPECAA_TINY 6.103515625e-05
// 1/64: the smallest |cos| of the incidence angle the ray-differential transfer divides by, so
// grazing rays give a footprint at most 64 cone widths long (89.1 degrees; the kernel saturates at
// kappa long before) and no input in the contract overflows fp16.
#define SPECAA_MIN_COS_INCIDENCE 0.015625

// glslang's HLSL front end (the one compiler of the three that defines none of __HLSL_VERSION,
// __hlsl_dx_compiler and __SLANG__) evaluates min, max, abs, saturate, dot, normalize, sqrt and
// rsqrt on half in fp32, with a conversion each way. For it the half set writes the first six
// without intrinsics (specaa_body.hlsl); DXC and Slang run them in half. Define it 0 or 1 to choose.
#ifndef SPECAA_HLSL_HALF_INTRINSICS_NATIVE
#if defined(__HLSL_VERSION) || defined(__hlsl_dx_compiler) || defined(__SLANG__)
#define SPECAA_HLSL_HALF_INTRINSICS_NATIVE 1
#else
#define SPECAA_HLSL_HALF_INTRINSICS_NATIVE 0
#endif
#endif

#ifndef SPECAA_DEFAULT_SIGMA2
#define SPECAA_DEFAULT_SIGMA2 SPECAA_SIGMA2_JCGT2021
#endif
#ifndef SPECAA_DEFAULT_KAPPA
#define SPECAA_DEFAULT_KAPPA SPECAA_KAPPA_DEFAULT
#endif

// The body is written once over these type names and included once per precision.
#if defined(SPECAA_HLSL_MIN16FLOAT) && defined(__SLANG__)
// Slang has no min16float; float is what min16float may always run in (relaxed precision allows
// fp32), so under Slang the option compiles and computes in fp32.
#define SPECAA_T float
#define SPECAA_T2 float2
#define SPECAA_T3 float3
#define SPECAA_T4 float4
#define SPECAA_T2X2 float2x2
#elif defined(SPECAA_HLSL_MIN16FLOAT)
#define SPECAA_T min16float
#define SPECAA_T2 min16float2
#define SPECAA_T3 min16float3
#define SPECAA_T4 min16float4
#define SPECAA_T2X2 float2x2 // glslang has no min16float matrices; the entries are computed in min16float
#else
#define SPECAA_T float
#define SPECAA_T2 float2
#define SPECAA_T3 float3
#define SPECAA_T4 float4
#define SPECAA_T2X2 float2x2
#endif
#define SPECAA_INTRINSICS_NATIVE 1
#define SPECAA_T_ZERO SPECAA_T(0.0)
#define SPECAA_T_ONE_HALF SPECAA_T(0.5)
#define SPECAA_T_ONE SPECAA_T(1.0)
#define SPECAA_T_TWO SPECAA_T(2.0)
#define SPECAA_T_INV_PI SPECAA_T(SPECAA_INV_PI)
#define SPECAA_T_TINY SPECAA_T(SPECAA_TINY)
#define SPECAA_T_MIN_COS_INCIDENCE SPECAA_T(SPECAA_MIN_COS_INCIDENCE)
#include "specaa_body.hlsl"

#ifdef SPECAA_ENABLE_FLOAT16
// Without real 16-bit types half is float and every half overload collides with its float twin
// ("function already has a body"). No preprocessor symbol tells (glslang defines none), so this
// pair collides first: the first error then names the cause and the fix.
void SPECAA_ERROR_SPECAA_ENABLE_FLOAT16_needs_16bit_types_compile_with_enable_16bit_types_or_remove_SPECAA_ENABLE_FLOAT16(float value) {}
void SPECAA_ERROR_SPECAA_ENABLE_FLOAT16_needs_16bit_types_compile_with_enable_16bit_types_or_remove_SPECAA_ENABLE_FLOAT16(half value) {}
#define SPECAA_T half
#define SPECAA_T2 half2
#define SPECAA_T3 half3
#define SPECAA_T4 half4
#define SPECAA_T2X2 half2x2
#define SPECAA_INTRINSICS_NATIVE SPECAA_HLSL_HALF_INTRINSICS_NATIVE
// The constants above as half literals: glslang leaves half(2.0) a conversion in the SPIR-V, and
// its preprocessor cannot paste the suffix on, so the digits are repeated here.
#define SPECAA_T_ZERO 0.0h
#define SPECAA_T_ONE_HALF 0.5h
#define SPECAA_T_ONE 1.0h
#define SPECAA_T_TWO 2.0h
#define SPECAA_T_INV_PI 0.318309886183790672h
#define SPECAA_T_TINY 6.103515625e-05h
#define SPECAA_T_MIN_COS_INCIDENCE 0.015625h
#include "specaa_body.hlsl"
#endif

#endif // SPECAA_HLSL
