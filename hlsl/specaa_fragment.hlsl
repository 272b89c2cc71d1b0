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
//   SPECAA_PLAIN_DERIVATIVES defined   ddx / ddy: for targets without fine derivatives (Slang or
//   or a shader model below 5.0        SPIRV-Cross to Metal or GLSL ES)
// Define both SPECAA_DDX and SPECAA_DDY before including this file to override. Every function calls both macros in
// uniform control flow and must be called in uniform control flow (a derivative rule).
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
#else
#define SPECAA_DDX(value) ddx_fine(value)
#define SPECAA_DDY(value) ddy_fine(value)
#endif
#endif

// specaaFilterAnisotropic with projected-space derivatives of halfvectorTS (unit, per pixel).
float2x2 specaaFilterAnisotropicFragment(float2 alpha2XY, float3 halfvectorTS, float sigma2)
{
    float2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropic(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
float2x2 specaaFilterAnisotropicFragment(float2 alpha2XY, float3 halfvectorTS)
{
    return specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAligned with projected-space derivatives of halfvectorTS (unit, per pixel).
float2 specaaFilterAxisAlignedFragment(float2 alpha2XY, float3 halfvectorTS, float sigma2, float kappa)
{
    float2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAligned(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float2 specaaFilterAxisAlignedFragment(float2 alpha2XY, float3 halfvectorTS)
{
    return specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterAnisotropicStable with projected-space derivatives of halfvectorTS (unit, per pixel).
float2x2 specaaFilterAnisotropicStableFragment(float2 alpha2XY, float3 halfvectorTS, float sigma2)
{
    float2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropicStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
float2x2 specaaFilterAnisotropicStableFragment(float2 alpha2XY, float3 halfvectorTS)
{
    return specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAlignedStable with projected-space derivatives of halfvectorTS (unit, per pixel).
float2 specaaFilterAxisAlignedStableFragment(float2 alpha2XY, float3 halfvectorTS, float sigma2, float kappa)
{
    float2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAlignedStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float2 specaaFilterAxisAlignedStableFragment(float2 alpha2XY, float3 halfvectorTS)
{
    return specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterKaplanyan2016 with slope-space derivatives of halfvectorTS (unit, z != 0).
float2 specaaFilterKaplanyan2016Fragment(float2 alpha2XY, float3 halfvectorTS, float sigma2, float kappa)
{
    float2 halfvectorSlope = specaaSlopeHalfvector(halfvectorTS);
    return specaaFilterKaplanyan2016(alpha2XY, SPECAA_DDX(halfvectorSlope), SPECAA_DDY(halfvectorSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float2 specaaFilterKaplanyan2016Fragment(float2 alpha2XY, float3 halfvectorTS)
{
    return specaaFilterKaplanyan2016Fragment(alpha2XY, halfvectorTS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropic with derivatives of normalWS (the shading normal, world space; the same
// normal the BRDF uses, normalised or not, as long as it is consistent across the quad).
float specaaFilterIsotropicFragment(float alpha2, float3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropic(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicFragment(float alpha2, float3 normalWS)
{
    return specaaFilterIsotropicFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

float specaaFilterIsotropicMaxEigenvalueFragment(float alpha2, float3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropicMaxEigenvalue(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicMaxEigenvalueFragment(float alpha2, float3 normalWS)
{
    return specaaFilterIsotropicMaxEigenvalueFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

float specaaFilterIsotropicSumEigenvaluesFragment(float alpha2, float3 normalWS, float sigma2, float kappa)
{
    return specaaFilterIsotropicSumEigenvalues(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterIsotropicSumEigenvaluesFragment(float alpha2, float3 normalWS)
{
    return specaaFilterIsotropicSumEigenvaluesFragment(alpha2, normalWS, float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

// Kaplanyan 2016 deferred filter (the seed's 12 lines), for comparison.
// In:  normalWS the shading normal; tangentWS, bitangentWS, frameNormalWS the tangent frame
//      (rows of the world-to-tangent matrix); fragCoord = SV_Position.xy (pixel centres at .5; the
//      quad parity is taken from floor(fragCoord)). Needs fine derivatives: SPECAA_DDX must
//      difference within the 2x2 quad for the quad average to be right.
// Out: alpha2' in [alpha2, 1]. A quad-averaged normal with z = 0 in tangent space is out of contract.
float specaaFilterKaplanyan2016DeferredFragment(float alpha2, float3 normalWS, float3 tangentWS, float3 bitangentWS, float3 frameNormalWS,
                                                float2 fragCoord, float sigma2, float kappa)
{
    // +1/2 on even pixels, -1/2 on odd ones, as in the seed. With fine differences each pixel gets
    // the mean of its horizontal and vertical quad neighbours, not the mean of all four.
    float2 towardQuadCentre = 0.5 - 2.0 * frac(floor(fragCoord) * 0.5);
    float3 quadAverageNormalWS = normalWS + SPECAA_DDX(normalWS) * towardQuadCentre.x + SPECAA_DDY(normalWS) * towardQuadCentre.y;
    float3 quadAverageNormalTS = float3(dot(tangentWS, quadAverageNormalWS), dot(bitangentWS, quadAverageNormalWS), dot(frameNormalWS, quadAverageNormalWS));
    float2 quadAverageNormalSlope = quadAverageNormalTS.xy / abs(quadAverageNormalTS.z);
    return specaaFilterKaplanyan2016Deferred(alpha2, SPECAA_DDX(quadAverageNormalSlope), SPECAA_DDY(quadAverageNormalSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
float specaaFilterKaplanyan2016DeferredFragment(float alpha2, float3 normalWS, float3 tangentWS, float3 bitangentWS, float3 frameNormalWS, float2 fragCoord)
{
    return specaaFilterKaplanyan2016DeferredFragment(alpha2, normalWS, tangentWS, bitangentWS, frameNormalWS, fragCoord,
                                                     float(SPECAA_DEFAULT_SIGMA2), float(SPECAA_DEFAULT_KAPPA));
}

#endif // SPECAA_FRAGMENT_HLSL
