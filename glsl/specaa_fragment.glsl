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
//                                      ES or MSL, which refuse the fine derivative instructions
// Define both SPECAA_DDX and SPECAA_DDY before including this file to override. Every function calls both macros in
// uniform control flow and must be called in uniform control flow (a derivative rule of GLSL).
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

// specaaFilterAnisotropic with projected-space derivatives of halfvectorTS (unit, per pixel).
mat2 specaaFilterAnisotropicFragment(vec2 alpha2XY, vec3 halfvectorTS, float sigma2)
{
    vec2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropic(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
mat2 specaaFilterAnisotropicFragment(vec2 alpha2XY, vec3 halfvectorTS)
{
    return specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAligned with projected-space derivatives of halfvectorTS (unit, per pixel).
vec2 specaaFilterAxisAlignedFragment(vec2 alpha2XY, vec3 halfvectorTS, float sigma2, float kappa)
{
    vec2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAligned(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
vec2 specaaFilterAxisAlignedFragment(vec2 alpha2XY, vec3 halfvectorTS)
{
    return specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterAnisotropicStable with projected-space derivatives of halfvectorTS (unit, per pixel).
mat2 specaaFilterAnisotropicStableFragment(vec2 alpha2XY, vec3 halfvectorTS, float sigma2)
{
    vec2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropicStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
mat2 specaaFilterAnisotropicStableFragment(vec2 alpha2XY, vec3 halfvectorTS)
{
    return specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAlignedStable with projected-space derivatives of halfvectorTS (unit, per pixel).
vec2 specaaFilterAxisAlignedStableFragment(vec2 alpha2XY, vec3 halfvectorTS, float sigma2, float kappa)
{
    vec2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAlignedStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
vec2 specaaFilterAxisAlignedStableFragment(vec2 alpha2XY, vec3 halfvectorTS)
{
    return specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterKaplanyan2016 with slope-space derivatives of halfvectorTS (unit, z != 0).
vec2 specaaFilterKaplanyan2016Fragment(vec2 alpha2XY, vec3 halfvectorTS, float sigma2, float kappa)
{
    vec2 halfvectorSlope = specaaSlopeHalfvector(halfvectorTS);
    return specaaFilterKaplanyan2016(alpha2XY, SPECAA_DDX(halfvectorSlope), SPECAA_DDY(halfvectorSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
vec2 specaaFilterKaplanyan2016Fragment(vec2 alpha2XY, vec3 halfvectorTS)
{
    return specaaFilterKaplanyan2016Fragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropic with derivatives of normalWS (the shading normal, world space; the same
// normal the BRDF uses, normalised or not, as long as it is consistent across the quad).
float specaaFilterIsotropicFragment(float alpha2, vec3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropic(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicFragment(float alpha2, vec3 normalWS)
{
    return specaaFilterIsotropicFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

float specaaFilterIsotropicMaxEigenvalueFragment(float alpha2, vec3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropicMaxEigenvalue(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicMaxEigenvalueFragment(float alpha2, vec3 normalWS)
{
    return specaaFilterIsotropicMaxEigenvalueFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

float specaaFilterIsotropicSumEigenvaluesFragment(float alpha2, vec3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropicSumEigenvalues(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicSumEigenvaluesFragment(float alpha2, vec3 normalWS)
{
    return specaaFilterIsotropicSumEigenvaluesFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// Kaplanyan 2016 deferred filter (the seed's 12 lines), for comparison.
// In:  normalWS the shading normal; tangentWS, bitangentWS, frameNormalWS the tangent frame
//      (rows of the world-to-tangent matrix); fragCoord = gl_FragCoord.xy (pixel centres at .5; the
//      quad parity is taken from floor(fragCoord)). Needs fine derivatives: SPECAA_DDX must
//      difference within the 2x2 quad for the quad average to be right.
// Out: alpha2' in [alpha2, 1]. A quad-averaged normal with z = 0 in tangent space is out of contract.
float specaaFilterKaplanyan2016DeferredFragment(float alpha2, vec3 normalWS, vec3 tangentWS, vec3 bitangentWS, vec3 frameNormalWS,
                                                vec2 fragCoord, float sigma2, float kappa)
{
    // +1/2 on even pixels, -1/2 on odd ones, as in the seed. With fine differences each pixel gets
    // the mean of its horizontal and vertical quad neighbours, not the mean of all four.
    vec2 towardQuadCentre = 0.5 - 2.0 * fract(floor(fragCoord) * 0.5);
    vec3 quadAverageNormalWS = normalWS + SPECAA_DDX(normalWS) * towardQuadCentre.x + SPECAA_DDY(normalWS) * towardQuadCentre.y;
    vec3 quadAverageNormalTS = vec3(dot(tangentWS, quadAverageNormalWS), dot(bitangentWS, quadAverageNormalWS), dot(frameNormalWS, quadAverageNormalWS));
    vec2 quadAverageNormalSlope = quadAverageNormalTS.xy / abs(quadAverageNormalTS.z);
    return specaaFilterKaplanyan2016Deferred(alpha2, SPECAA_DDX(quadAverageNormalSlope), SPECAA_DDY(quadAverageNormalSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterKaplanyan2016DeferredFragment(float alpha2, vec3 normalWS, vec3 tangentWS, vec3 bitangentWS, vec3 frameNormalWS, vec2 fragCoord)
{
    return specaaFilterKaplanyan2016DeferredFragment(alpha2, normalWS, tangentWS, bitangentWS, frameNormalWS, fragCoord,
                                                     float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

#endif // SPECAA_FRAGMENT_GLSL
