// specaa fragment forms: the filters of specaa_body.h fed by the hardware screen-space derivatives
// SPECAA_DDX / SPECAA_DDY, written once for GLSL and HLSL.
// SPDX-License-Identifier: MIT
//
// Do not include this file yourself: glsl/specaa_fragment.glsl and hlsl/specaa_fragment.hlsl
// define SPECAA_DDX, SPECAA_DDY, SPECAA_FRACT and the fp32 type names SPECAA_T, SPECAA_T2,
// SPECAA_T3, SPECAA_T2X2, include it once, and undefine the type names after. Every function calls
// both derivative macros in uniform control flow and must itself be called in uniform control flow
// (derivatives are undefined otherwise, in both languages).

#ifndef SPECAA_DDX
#error "specaa: do not include specaa_fragment_body.h directly: include specaa_fragment.glsl or specaa_fragment.hlsl"
#endif

// specaaFilterAnisotropic with projected-space derivatives of halfvectorTS (unit, per pixel).
SPECAA_T2X2 specaaFilterAnisotropicFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T sigma2)
{
    SPECAA_T2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropic(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
SPECAA_T2X2 specaaFilterAnisotropicFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS)
{
    return specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS, SPECAA_T(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAligned with projected-space derivatives of halfvectorTS (unit, per pixel).
SPECAA_T2 specaaFilterAxisAlignedFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAligned(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T2 specaaFilterAxisAlignedFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS)
{
    return specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterAnisotropicStable with projected-space derivatives of halfvectorTS (unit, per pixel).
SPECAA_T2X2 specaaFilterAnisotropicStableFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T sigma2)
{
    SPECAA_T2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropicStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
SPECAA_T2X2 specaaFilterAnisotropicStableFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS)
{
    return specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS, SPECAA_T(SPECAA_DEFAULT_SIGMA2));
}

// specaaFilterAxisAlignedStable with projected-space derivatives of halfvectorTS (unit, per pixel).
SPECAA_T2 specaaFilterAxisAlignedStableFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAxisAlignedStable(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T2 specaaFilterAxisAlignedStableFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS)
{
    return specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterKaplanyan2016 with slope-space derivatives of halfvectorTS (unit, z != 0).
SPECAA_T2 specaaFilterKaplanyan2016Fragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T2 halfvectorSlope = specaaSlopeHalfvector(halfvectorTS);
    return specaaFilterKaplanyan2016(alpha2XY, SPECAA_DDX(halfvectorSlope), SPECAA_DDY(halfvectorSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T2 specaaFilterKaplanyan2016Fragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS)
{
    return specaaFilterKaplanyan2016Fragment(alpha2XY, halfvectorTS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropic with derivatives of normalWS (the shading normal, world space; the same
// normal the BRDF uses, normalised or not, as long as it is consistent across the quad).
SPECAA_T specaaFilterIsotropicFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T sigma2, SPECAA_T kappa)
{
    return specaaFilterIsotropic(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicFragment(SPECAA_T alpha2, SPECAA_T3 normalWS)
{
    return specaaFilterIsotropicFragment(alpha2, normalWS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropicMaxEigenvalue with derivatives of normalWS (as specaaFilterIsotropicFragment).
SPECAA_T specaaFilterIsotropicMaxEigenvalueFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T sigma2, SPECAA_T kappa)
{
    return specaaFilterIsotropicMaxEigenvalue(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicMaxEigenvalueFragment(SPECAA_T alpha2, SPECAA_T3 normalWS)
{
    return specaaFilterIsotropicMaxEigenvalueFragment(alpha2, normalWS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropicSumEigenvalues with derivatives of normalWS (as specaaFilterIsotropicFragment).
SPECAA_T specaaFilterIsotropicSumEigenvaluesFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T sigma2, SPECAA_T kappa)
{
    return specaaFilterIsotropicSumEigenvalues(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicSumEigenvaluesFragment(SPECAA_T alpha2, SPECAA_T3 normalWS)
{
    return specaaFilterIsotropicSumEigenvaluesFragment(alpha2, normalWS, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterIsotropicNormalMapped with derivatives of normalWS (as specaaFilterIsotropicFragment)
// and averageNormalLength, the length of the filtered normal fetched from the mipmapped map.
SPECAA_T specaaFilterIsotropicNormalMappedFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T averageNormalLength, SPECAA_T sigma2,
                                                   SPECAA_T kappa)
{
    return specaaFilterIsotropicNormalMapped(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), averageNormalLength, sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicNormalMappedFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T averageNormalLength)
{
    return specaaFilterIsotropicNormalMappedFragment(alpha2, normalWS, averageNormalLength, SPECAA_T(SPECAA_DEFAULT_SIGMA2),
                                                     SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterAnisotropicNormalMapped with projected-space derivatives of halfvectorTS (unit, per
// pixel) and mapAlpha2Matrix from specaaNormalMapCovarianceAlpha2.
SPECAA_T2X2 specaaFilterAnisotropicNormalMappedFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T2X2 mapAlpha2Matrix, SPECAA_T sigma2)
{
    SPECAA_T2 halfvector2D = specaaProjectedHalfvector(halfvectorTS);
    return specaaFilterAnisotropicNormalMapped(alpha2XY, SPECAA_DDX(halfvector2D), SPECAA_DDY(halfvector2D), mapAlpha2Matrix, sigma2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
SPECAA_T2X2 specaaFilterAnisotropicNormalMappedFragment(SPECAA_T2 alpha2XY, SPECAA_T3 halfvectorTS, SPECAA_T2X2 mapAlpha2Matrix)
{
    return specaaFilterAnisotropicNormalMappedFragment(alpha2XY, halfvectorTS, mapAlpha2Matrix, SPECAA_T(SPECAA_DEFAULT_SIGMA2));
}

// Kaplanyan 2016 deferred filter (the "12 lines" the I3D 2019 slides replace by 4), for comparison.
// In:  normalWS the shading normal; tangentWS, bitangentWS, frameNormalWS the tangent frame
//      (rows of the world-to-tangent matrix); fragCoord the window position (GLSL gl_FragCoord.xy,
//      HLSL SV_Position.xy; pixel centres at .5; the quad parity is taken from floor(fragCoord)).
//      Needs fine derivatives: SPECAA_DDX must difference within the 2x2 quad for the quad average
//      to be right.
// Out: alpha2' in [alpha2, 1]. A quad-averaged normal with z = 0 in tangent space is out of contract.
SPECAA_T specaaFilterKaplanyan2016DeferredFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T3 tangentWS, SPECAA_T3 bitangentWS,
                                                   SPECAA_T3 frameNormalWS, SPECAA_T2 fragCoord, SPECAA_T sigma2, SPECAA_T kappa)
{
    // +1/2 on even pixels, -1/2 on odd ones, as in the I3D 2019 slides. With fine differences each pixel
    // gets the mean of its horizontal and vertical quad neighbours, not the mean of all four.
    SPECAA_T2 towardQuadCentre = 0.5 - 2.0 * SPECAA_FRACT(floor(fragCoord) * 0.5);
    SPECAA_T3 quadAverageNormalWS = normalWS + SPECAA_DDX(normalWS) * towardQuadCentre.x + SPECAA_DDY(normalWS) * towardQuadCentre.y;
    SPECAA_T3 quadAverageNormalTS = SPECAA_T3(dot(tangentWS, quadAverageNormalWS), dot(bitangentWS, quadAverageNormalWS), dot(frameNormalWS, quadAverageNormalWS));
    SPECAA_T2 quadAverageNormalSlope = quadAverageNormalTS.xy / abs(quadAverageNormalTS.z);
    return specaaFilterKaplanyan2016Deferred(alpha2, SPECAA_DDX(quadAverageNormalSlope), SPECAA_DDY(quadAverageNormalSlope), sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterKaplanyan2016DeferredFragment(SPECAA_T alpha2, SPECAA_T3 normalWS, SPECAA_T3 tangentWS, SPECAA_T3 bitangentWS, SPECAA_T3 frameNormalWS, SPECAA_T2 fragCoord)
{
    return specaaFilterKaplanyan2016DeferredFragment(alpha2, normalWS, tangentWS, bitangentWS, frameNormalWS, fragCoord,
                                                     SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

