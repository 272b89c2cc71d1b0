// specaa fragment forms: the filters of specaa.glsl fed by hardware screen-space derivatives.
// SPDX-License-Identifier: MIT
//
// Fragment stage only (or any stage with derivatives, e.g. compute with
// GL_NV/KHR_compute_shader_derivatives). In a stage without derivatives call the core forms of
// specaa.glsl with your own differences (ray cones, ray differentials): GLSL compilers report
// the derivative call here (glslang: "'dFdxFine' : required extension not requested:
// GL_NV_compute_shader_derivatives"), since GLSL has no macro naming the stage.
// Derivatives are taken through two macros so that an engine can substitute its own (coarse
// derivatives, ray differentials, dynamic-resolution scale). Defaults, the finest each target has:
//   desktop GLSL 4.50 and later        dFdxFine / dFdyFine (core since 4.50)
//   GLSL ES (any version), WebGL 2,    dFdx / dFdy (no fine derivatives there; desktop 4.0-4.4
//   desktop GLSL before 4.50           with GL_ARB_derivative_control enabled: define
//                                      SPECAA_DDX(v) as dFdxFine(v) yourself)
//   SPECAA_PLAIN_DERIVATIVES defined   dFdx / dFdy: for SPIR-V that SPIRV-Cross will turn into GLSL
//                                      ES, which refuses the fine derivative instructions (MSL
//                                      takes them)
// Define both SPECAA_DDX and SPECAA_DDY before including this file to override. The functions and
// their contracts are in ../include/specaa/shader/specaa_fragment_body.h, written once for GLSL and
// HLSL; every one calls both macros in uniform control flow and must be called in uniform control
// flow (a derivative rule).
// fp32 only: with SPECAA_ENABLE_FLOAT16 call the core forms with your own f16 derivatives.

#ifndef SPECAA_FRAGMENT_GLSL
#define SPECAA_FRAGMENT_GLSL 1

#include "specaa.glsl"

#if defined(SPECAA_DDX) != defined(SPECAA_DDY)
#error "specaa: define both SPECAA_DDX and SPECAA_DDY, or neither"
#endif
#ifndef SPECAA_DDX
#if defined(GL_ES) || __VERSION__ < 450 || defined(SPECAA_PLAIN_DERIVATIVES)
#define SPECAA_DDX(value) dFdx(value)
#define SPECAA_DDY(value) dFdy(value)
#else
#define SPECAA_DDX(value) dFdxFine(value)
#define SPECAA_DDY(value) dFdyFine(value)
#endif
#endif

// The fragment forms, fp32 only, written once for both languages.
#define SPECAA_T float
#define SPECAA_T2 vec2
#define SPECAA_T3 vec3
#define SPECAA_T2X2 mat2
#include "../include/specaa/shader/specaa_fragment_body.h"
#undef SPECAA_T
#undef SPECAA_T2
#undef SPECAA_T3
#undef SPECAA_T2X2

#endif // SPECAA_FRAGMENT_GLSL
