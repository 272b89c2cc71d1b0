// specaa function bodies, written over SPECAA_T / SPECAA_T2 / SPECAA_T3 / SPECAA_T2X2.
// SPDX-License-Identifier: MIT
// Do not include directly: specaa.hlsl includes it once per precision (no include guard on purpose).
// Intrinsic results are cast back to SPECAA_T: glslang's HLSL front end returns float from
// intrinsics on half, and cannot convert implicitly; for float (and for DXC) the casts are no-ops.
// Every function here has a twin of the same name and contract in glsl/specaa_body.glsl and an
// op-for-op model in include/specaa/model.hpp; change all three together.

// ---------------------------------------------------------------------------------------------
// Roughness domains. alpha (GGX/Beckmann roughness) = perceptualRoughness^2; alpha2 = alpha^2;
// perceptualRoughness = 1 - smoothness. Negative inputs to the root-taking helpers return 0.
// ---------------------------------------------------------------------------------------------

// perceptualRoughness in [0, 1] -> alpha in [0, 1].
SPECAA_T specaaAlphaFromPerceptualRoughness(SPECAA_T perceptualRoughness)
{
    return perceptualRoughness * perceptualRoughness;
}

// alpha in [0, 1] -> perceptualRoughness in [0, 1]; alpha < 0 gives 0.
SPECAA_T specaaPerceptualRoughnessFromAlpha(SPECAA_T alpha)
{
    return SPECAA_T(sqrt(max(alpha, SPECAA_T(0.0))));
}

// alpha in [0, 1] -> alpha2 in [0, 1].
SPECAA_T specaaAlpha2FromAlpha(SPECAA_T alpha)
{
    return alpha * alpha;
}

// alpha2 in [0, 1] -> alpha in [0, 1]; alpha2 < 0 gives 0.
SPECAA_T specaaAlphaFromAlpha2(SPECAA_T alpha2)
{
    return SPECAA_T(sqrt(max(alpha2, SPECAA_T(0.0))));
}

// perceptualRoughness in [0, 1] -> alpha2 = perceptualRoughness^4 in [0, 1].
SPECAA_T specaaAlpha2FromPerceptualRoughness(SPECAA_T perceptualRoughness)
{
    SPECAA_T alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}

// alpha2 in [0, 1] -> perceptualRoughness = alpha2^(1/4) in [0, 1]; alpha2 < 0 gives 0.
SPECAA_T specaaPerceptualRoughnessFromAlpha2(SPECAA_T alpha2)
{
    return SPECAA_T(sqrt(sqrt(max(alpha2, SPECAA_T(0.0)))));
}

// smoothness in [0, 1] (Unity) -> alpha2 = (1 - smoothness)^4 in [0, 1].
SPECAA_T specaaAlpha2FromSmoothness(SPECAA_T smoothness)
{
    SPECAA_T perceptualRoughness = SPECAA_T(1.0) - smoothness;
    SPECAA_T alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}

// alpha2 in [0, 1] -> smoothness = 1 - alpha2^(1/4) in [0, 1]; alpha2 < 0 gives 1.
SPECAA_T specaaSmoothnessFromAlpha2(SPECAA_T alpha2)
{
    return SPECAA_T(1.0) - SPECAA_T(sqrt(sqrt(max(alpha2, SPECAA_T(0.0)))));
}

// ---------------------------------------------------------------------------------------------
// Half-vector parameterisations whose ddx/ddy feed the forward filters.
// ---------------------------------------------------------------------------------------------

// Projected space (I3D 2019): the orthographic projection hTS.xy of the unit tangent-space half
// vector onto the unit disk. Bounded (|result| <= 1) at every angle, so its differences stay
// bounded at grazing half vectors. Input: unit halfvectorTS; any z, including 0 and negative.
SPECAA_T2 specaaProjectedHalfvector(SPECAA_T3 halfvectorTS)
{
    return halfvectorTS.xy;
}

// Slope space (Kaplanyan 2016): hTS.xy / |hTS.z|. Kept for comparison: its differences grow like
// 1/cos^3 of the half-vector angle and blow up at grazing angles. Input: unit halfvectorTS with
// z != 0; z = +-0 returns +-Inf (or NaN for a zero xy component).
SPECAA_T2 specaaSlopeHalfvector(SPECAA_T3 halfvectorTS)
{
    return halfvectorTS.xy / SPECAA_T(abs(halfvectorTS.z));
}

// Tangent-space half vector from world-space vectors.
// In:  tangentWS, bitangentWS, normalWS an orthonormal frame; viewWS, lightWS unit vectors from
//      the shading point towards the eye and the light, with |viewWS + lightWS| >= 1/16 (at most
//      ~176 degrees apart; nearer to opposite the half vector is undefined, and NaN at viewWS == -lightWS).
// Out: unit half vector in tangent space.
SPECAA_T3 specaaHalfvectorTS(SPECAA_T3 tangentWS, SPECAA_T3 bitangentWS, SPECAA_T3 normalWS, SPECAA_T3 viewWS, SPECAA_T3 lightWS)
{
    SPECAA_T3 halfvectorWS = SPECAA_T3(normalize(viewWS + lightWS));
    return SPECAA_T3(SPECAA_T(dot(tangentWS, halfvectorWS)), SPECAA_T(dot(bitangentWS, halfvectorWS)), SPECAA_T(dot(normalWS, halfvectorWS)));
}

// ---------------------------------------------------------------------------------------------
// Forward filters (per light): derivatives of the half vector.
// ---------------------------------------------------------------------------------------------

// Non-axis-aligned (anisotropic) filter, I3D 2019: A' = diag(alpha2XY) + 2 sigma2 (dU dU^T + dV dV^T).
// In:  alpha2XY  (alphaX^2, alphaY^2), each in [0, 1];
//      deltaU, deltaV  ddx and ddy of specaaProjectedHalfvector(hTS), finite, per pixel;
//      sigma2  pixel-filter variance > 0 in pixels^2.
//      Derivatives within the contract limit (see the header banner: |d| <= 4.6e18 in fp32, 64 in
//      fp16) keep every entry finite; beyond it entries may be +Inf, and the off-diagonal NaN.
// Out: the symmetric 2x2 slope-space roughness matrix A' (A'[0][1] == A'[1][0] exactly), positive
//      semidefinite up to rounding; no clamp, so entries may exceed 1.
// The entries are written out one by one on purpose: the seed's float2x2 delta = { deltaU, deltaV }
// with mul(transpose(delta), delta) is right in HLSL (rows), but the same code ported to GLSL's
// column-major mat2 computes D D^T; one explicit form serves both languages.
SPECAA_T2X2 specaaFilterAnisotropic(SPECAA_T2 alpha2XY, SPECAA_T2 deltaU, SPECAA_T2 deltaV, SPECAA_T sigma2)
{
    SPECAA_T twoSigma2 = SPECAA_T(2.0) * sigma2;
    SPECAA_T alpha2XX = alpha2XY.x + twoSigma2 * (deltaU.x * deltaU.x + deltaV.x * deltaV.x);
    SPECAA_T alpha2XYOff = twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y);
    SPECAA_T alpha2YY = alpha2XY.y + twoSigma2 * (deltaU.y * deltaU.y + deltaV.y * deltaV.y);
    return SPECAA_T2X2(alpha2XX, alpha2XYOff, alpha2XYOff, alpha2YY);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
SPECAA_T2X2 specaaFilterAnisotropic(SPECAA_T2 alpha2XY, SPECAA_T2 deltaU, SPECAA_T2 deltaV)
{
    return specaaFilterAnisotropic(alpha2XY, deltaU, deltaV, SPECAA_T(SPECAA_DEFAULT_SIGMA2));
}

// Biased axis-aligned filter, I3D 2019: the footprint's bounding rectangle r = |dU| + |dV| gives
// alpha2' = saturate(alpha2 + min(2 sigma2 r^2, kappa)) per axis. Over-filters rotated footprints.
// In:  alpha2XY in [0, 1]^2; deltaU, deltaV ddx/ddy of specaaProjectedHalfvector(hTS), finite
//      (an overflowing r^2 saturates to kappa); sigma2 > 0; kappa in [0, 1].
// Out: (alphaX'^2, alphaY'^2) in [alpha2XY, 1]^2.
SPECAA_T2 specaaFilterAxisAligned(SPECAA_T2 alpha2XY, SPECAA_T2 deltaU, SPECAA_T2 deltaV, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T2 boundingRectangle = SPECAA_T2(abs(deltaU)) + SPECAA_T2(abs(deltaV));
    SPECAA_T2 kernelAlpha2 = SPECAA_T2(min((SPECAA_T(2.0) * sigma2) * (boundingRectangle * boundingRectangle), SPECAA_T2(kappa, kappa)));
    return SPECAA_T2(saturate(alpha2XY + kernelAlpha2));
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T2 specaaFilterAxisAligned(SPECAA_T2 alpha2XY, SPECAA_T2 deltaU, SPECAA_T2 deltaV)
{
    return specaaFilterAxisAligned(alpha2XY, deltaU, deltaV, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// Kaplanyan 2016 forward filter, for comparison: the same bounding-rectangle kernel as
// specaaFilterAxisAligned, but fed slope-space derivatives.
// In:  deltaUSlope, deltaVSlope ddx/ddy of specaaSlopeHalfvector(hTS); otherwise as
//      specaaFilterAxisAligned. Out: as specaaFilterAxisAligned.
SPECAA_T2 specaaFilterKaplanyan2016(SPECAA_T2 alpha2XY, SPECAA_T2 deltaUSlope, SPECAA_T2 deltaVSlope, SPECAA_T sigma2, SPECAA_T kappa)
{
    return specaaFilterAxisAligned(alpha2XY, deltaUSlope, deltaVSlope, sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T2 specaaFilterKaplanyan2016(SPECAA_T2 alpha2XY, SPECAA_T2 deltaUSlope, SPECAA_T2 deltaVSlope)
{
    return specaaFilterAxisAligned(alpha2XY, deltaUSlope, deltaVSlope, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// ---------------------------------------------------------------------------------------------
// Isotropic normal-based filters (deferred, or forward at one cost for any number of lights).
// In (all three): alpha2 in [0, 1]; dndx, dndy ddx/ddy of the world-space shading normal
// (unnormalised differences are fine; world space stands in for tangent space, so no tangent frame
// is needed), within the contract limit; sigma2 in [1/256, 1]; kappa in [0, 1].
// Out (all three): alpha2' in [alpha2, 1]. With SignedZeroInfNanPreserve, an infinite derivative
// saturates the kernel to kappa; a NaN argument gives NaN or a value in [0, 1] (min and clamp may
// return either operand for NaN).
// ---------------------------------------------------------------------------------------------

// Shared tail: alpha2' = saturate(alpha2 + min(kernelAlpha2, kappa)).
SPECAA_T specaaAddClampedKernel(SPECAA_T alpha2, SPECAA_T kernelAlpha2, SPECAA_T kappa)
{
    return SPECAA_T(saturate(alpha2 + SPECAA_T(min(kernelAlpha2, kappa))));
}

// Average-eigenvalue kernel (I3D 2019, recommended): k = sigma2 (|dndx|^2 + |dndy|^2), the trace
// of the normal-difference covariance (the factor 2 of the convolution and the 1/2 of the average
// cancel).
SPECAA_T specaaFilterIsotropic(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T variance = sigma2 * (SPECAA_T(dot(dndx, dndx)) + SPECAA_T(dot(dndy, dndy)));
    return specaaAddClampedKernel(alpha2, variance, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropic(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy)
{
    return specaaFilterIsotropic(alpha2, dndx, dndy, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// Max-eigenvalue kernel, for comparison: k = 2 sigma2 lambdaMax(G), G the 2x2 Gram matrix of
// dndx and dndy (its eigenvalues are the nonzero ones of dndx dndx^T + dndy dndy^T).
SPECAA_T specaaFilterIsotropicMaxEigenvalue(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T gramXX = SPECAA_T(dot(dndx, dndx));
    SPECAA_T gramYY = SPECAA_T(dot(dndy, dndy));
    SPECAA_T gramXY = SPECAA_T(dot(dndx, dndy));
    SPECAA_T trace = gramXX + gramYY;
    SPECAA_T halfDifference = SPECAA_T(0.5) * (gramXX - gramYY);
    SPECAA_T lambdaMax = SPECAA_T(0.5) * trace + SPECAA_T(sqrt(halfDifference * halfDifference + gramXY * gramXY));
    // lambdaMax >= trace / 2, so once sigma2 * trace reaches kappa the kernel is clamped anyway; the
    // select also keeps Inf - Inf (huge finite derivatives) from becoming NaN.
    SPECAA_T kernelAlpha2 = (sigma2 * trace >= kappa) ? kappa : (SPECAA_T(2.0) * sigma2) * lambdaMax;
    return specaaAddClampedKernel(alpha2, kernelAlpha2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicMaxEigenvalue(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy)
{
    return specaaFilterIsotropicMaxEigenvalue(alpha2, dndx, dndy, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// Sum-of-eigenvalues kernel, for comparison: k = 2 sigma2 (|dndx|^2 + |dndy|^2), twice the average.
SPECAA_T specaaFilterIsotropicSumEigenvalues(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T trace = SPECAA_T(dot(dndx, dndx)) + SPECAA_T(dot(dndy, dndy));
    return specaaAddClampedKernel(alpha2, (SPECAA_T(2.0) * sigma2) * trace, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterIsotropicSumEigenvalues(SPECAA_T alpha2, SPECAA_T3 dndx, SPECAA_T3 dndy)
{
    return specaaFilterIsotropicSumEigenvalues(alpha2, dndx, dndy, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}

// Previous deferred approximation (Kaplanyan 2016), for comparison: maxWidth of the bounding
// rectangle of the slope-space derivatives of the quad-averaged tangent-space normal gives
// k = 2 sigma2 maxWidth^2. Conservative (over-filters) and needs a tangent frame.
// In:  alpha2 in [0, 1]; deltaU, deltaV ddx/ddy of avgNormalTS.xy / |avgNormalTS.z| (see
//      specaaFilterKaplanyan2016DeferredFragment), finite; sigma2 > 0; kappa in [0, 1].
// Out: alpha2' in [alpha2, 1].
SPECAA_T specaaFilterKaplanyan2016Deferred(SPECAA_T alpha2, SPECAA_T2 deltaU, SPECAA_T2 deltaV, SPECAA_T sigma2, SPECAA_T kappa)
{
    SPECAA_T2 boundingRectangle = SPECAA_T2(abs(deltaU)) + SPECAA_T2(abs(deltaV));
    SPECAA_T maxWidth = SPECAA_T(max(boundingRectangle.x, boundingRectangle.y));
    SPECAA_T variance = sigma2 * (maxWidth * maxWidth);
    return specaaAddClampedKernel(alpha2, SPECAA_T(2.0) * variance, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
SPECAA_T specaaFilterKaplanyan2016Deferred(SPECAA_T alpha2, SPECAA_T2 deltaU, SPECAA_T2 deltaV)
{
    return specaaFilterKaplanyan2016Deferred(alpha2, deltaU, deltaV, SPECAA_T(SPECAA_DEFAULT_SIGMA2), SPECAA_T(SPECAA_DEFAULT_KAPPA));
}
