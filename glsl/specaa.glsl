// specaa: geometric specular antialiasing by NDF filtering, GLSL drop-in header.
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
//   * Stateless: no uniforms, no globals; every name starts with specaa / SPECAA_.
//
// INCLUDE
//   #extension GL_GOOGLE_include_directive : require
//   #include "specaa.glsl"            // core forms: explicit derivatives, any shader stage
//   #include "specaa_fragment.glsl"   // fragment forms: derivatives through SPECAA_DDX / SPECAA_DDY
// Or paste one self-contained file: single/glsl/specaa.glsl or single/glsl/specaa_fragment.glsl
// (generated from these headers; docs/adoption.md).
//
// OPTIONS (#define before including)
//   SPECAA_DEFAULT_SIGMA2   sigma^2 used by the short overloads (default SPECAA_SIGMA2_JCGT2021)
//   SPECAA_DEFAULT_KAPPA    kappa used by the short overloads (default SPECAA_KAPPA_DEFAULT = 0.18)
//   SPECAA_ENABLE_FLOAT16   also declare every function for float16_t / f16vec* / f16mat2, as
//                           overloads of the same names (needs
//                           GL_EXT_shader_explicit_arithmetic_types_float16, which this header
//                           enables itself; a compiler without it stops with an #error)
//   (relaxed precision)     `precision mediump float;` before the include makes every function
//                           here relaxed (each operation may run in fp16 or fp32), as HLSL's
//                           SPECAA_HLSL_MIN16FLOAT does.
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

#ifndef SPECAA_GLSL
#define SPECAA_GLSL 1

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

#ifndef SPECAA_DEFAULT_SIGMA2
#define SPECAA_DEFAULT_SIGMA2 SPECAA_SIGMA2_JCGT2021
#endif
#ifndef SPECAA_DEFAULT_KAPPA
#define SPECAA_DEFAULT_KAPPA SPECAA_KAPPA_DEFAULT
#endif

// The body is written once over these type names and included once per precision.
#define SPECAA_T float
#define SPECAA_T2 vec2
#define SPECAA_T3 vec3
#define SPECAA_T4 vec4
#define SPECAA_T2X2 mat2
#include "specaa_body.glsl"

#ifdef SPECAA_ENABLE_FLOAT16
// float16_t is a type only once the extension is enabled; without it the body fails with a bare
// "syntax error". Enable it here (glslang accepts #extension after declarations, desktop and ES),
// and say what to do where the compiler lacks the extension altogether.
#ifndef GL_EXT_shader_explicit_arithmetic_types_float16
#error "specaa: SPECAA_ENABLE_FLOAT16 needs GL_EXT_shader_explicit_arithmetic_types_float16, which this compiler lacks: remove SPECAA_ENABLE_FLOAT16 and use the float forms (or precision mediump float)"
#endif
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
#define SPECAA_T float16_t
#define SPECAA_T2 f16vec2
#define SPECAA_T3 f16vec3
#define SPECAA_T4 f16vec4
#define SPECAA_T2X2 f16mat2
#include "specaa_body.glsl"
#endif

#endif // SPECAA_GLSL
