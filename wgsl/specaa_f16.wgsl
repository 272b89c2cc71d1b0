// specaa: the f16 forms of specaa.wgsl (GLSL's SPECAA_ENABLE_FLOAT16 overloads, HLSL's half set).
// Generated from specaa.wgsl by cmake/wgsl_f16.py: edit specaa.wgsl, or the f16-only text there.
// SPDX-License-Identifier: MIT
//
// Every function of specaa.wgsl for f16 / vec2h / vec3h / vec4h / mat2x2h, named with the suffix
// F16 (specaaFilterIsotropicF16, specaaFilterIsotropicDefaultF16), with the same arguments,
// contracts and formulas; the contract limits are those the contracts state for fp16. The
// error-free products (specaaDifferenceOfProductsF16) run in f32, as in GLSL and HLSL.
//
// USE
//   Needs the device feature "shader-f16" (WebGPU's GPUFeatureName; wgpu's Features::SHADER_F16)
//   and the directive `enable f16;` at the very top of your module: directives must come before
//   every declaration, so this file does not carry it. Paste specaa.wgsl (the constants and
//   specaaDifferenceOfProducts), then this file. Where the adapter lacks shader-f16, use the f32
//   forms: WGSL has no relaxed precision.

// ---------------------------------------------------------------------------------------------
// Roughness domains. alpha (GGX/Beckmann roughness) = perceptualRoughness^2; alpha2 = alpha^2;
// perceptualRoughness = 1 - smoothness. Negative inputs to the root-taking helpers return 0.
// ---------------------------------------------------------------------------------------------

// perceptualRoughness in [0, 1] -> alpha in [0, 1].
fn specaaAlphaFromPerceptualRoughnessF16(perceptualRoughness: f16) -> f16 {
    return perceptualRoughness * perceptualRoughness;
}

// alpha in [0, 1] -> perceptualRoughness in [0, 1]; alpha < 0 gives 0.
fn specaaPerceptualRoughnessFromAlphaF16(alpha: f16) -> f16 {
    let nonNegative = max(alpha, 0.0);
    return sqrt(nonNegative);
}

// alpha in [0, 1] -> alpha2 in [0, 1].
fn specaaAlpha2FromAlphaF16(alpha: f16) -> f16 {
    return alpha * alpha;
}

// alpha2 in [0, 1] -> alpha in [0, 1]; alpha2 < 0 gives 0.
fn specaaAlphaFromAlpha2F16(alpha2: f16) -> f16 {
    let nonNegative = max(alpha2, 0.0);
    return sqrt(nonNegative);
}

// perceptualRoughness in [0, 1] -> alpha2 = perceptualRoughness^4 in [0, 1].
fn specaaAlpha2FromPerceptualRoughnessF16(perceptualRoughness: f16) -> f16 {
    let alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}

// alpha2 in [0, 1] -> perceptualRoughness = alpha2^(1/4) in [0, 1]; alpha2 < 0 gives 0.
fn specaaPerceptualRoughnessFromAlpha2F16(alpha2: f16) -> f16 {
    let nonNegative = max(alpha2, 0.0);
    return sqrt(sqrt(nonNegative));
}

// smoothness in [0, 1] (Unity) -> alpha2 = (1 - smoothness)^4 in [0, 1].
fn specaaAlpha2FromSmoothnessF16(smoothness: f16) -> f16 {
    let perceptualRoughness = 1.0 - smoothness;
    let alpha = perceptualRoughness * perceptualRoughness;
    return alpha * alpha;
}

// alpha2 in [0, 1] -> smoothness = 1 - alpha2^(1/4) in [0, 1]; alpha2 < 0 gives 1.
fn specaaSmoothnessFromAlpha2F16(alpha2: f16) -> f16 {
    let nonNegative = max(alpha2, 0.0);
    return 1.0 - sqrt(sqrt(nonNegative));
}

// ---------------------------------------------------------------------------------------------
// Half-vector parameterisations whose dpdx/dpdy feed the forward filters.
// ---------------------------------------------------------------------------------------------

// Projected space (I3D 2019): the orthographic projection hTS.xy of the unit tangent-space half
// vector onto the unit disk. Bounded (|result| <= 1) at every angle, so its differences stay
// bounded at grazing half vectors. Input: unit halfvectorTS; any z, including 0 and negative.
fn specaaProjectedHalfvectorF16(halfvectorTS: vec3h) -> vec2h {
    return halfvectorTS.xy;
}

// Slope space (Kaplanyan 2016): hTS.xy / |hTS.z|. Kept for comparison: its differences grow like
// 1/cos^3 of the half-vector angle and blow up at grazing angles. Input: unit halfvectorTS with
// z != 0; z = +-0 returns +-Inf (or NaN for a zero xy component).
fn specaaSlopeHalfvectorF16(halfvectorTS: vec3h) -> vec2h {
    return halfvectorTS.xy / abs(halfvectorTS.z);
}

// Tangent-space half vector from world-space vectors.
// In:  tangentWS, bitangentWS, normalWS an orthonormal frame; viewWS, lightWS unit vectors from
//      the shading point towards the eye and the light, with |viewWS + lightWS| >= 1/16 (at most
//      ~176 degrees apart; nearer to opposite the half vector is undefined, and NaN at viewWS == -lightWS).
// Out: unit half vector in tangent space.
fn specaaHalfvectorTSF16(tangentWS: vec3h, bitangentWS: vec3h, normalWS: vec3h, viewWS: vec3h, lightWS: vec3h) -> vec3h {
    let halfvectorWS = normalize(viewWS + lightWS);
    return vec3h(dot(tangentWS, halfvectorWS), dot(bitangentWS, halfvectorWS), dot(normalWS, halfvectorWS));
}

// ---------------------------------------------------------------------------------------------
// Forward filters (per light): derivatives of the half vector.
// ---------------------------------------------------------------------------------------------

// Non-axis-aligned (anisotropic) filter, I3D 2019: A' = diag(alpha2XY) + 2 sigma2 (dU dU^T + dV dV^T).
// In:  alpha2XY  (alphaX^2, alphaY^2), each in [0, 1];
//      deltaU, deltaV  dpdx and dpdy of specaaProjectedHalfvector(hTS), finite, per pixel;
//      sigma2  pixel-filter variance > 0 in pixels^2.
//      Derivatives within the contract limit (see the header banner: |d| <= 4.6e18 in fp32, 64 in
//      fp16) keep every entry finite; beyond it entries may be +Inf, and the off-diagonal NaN.
// Out: the symmetric 2x2 slope-space roughness matrix A' (A'[0][1] == A'[1][0] exactly), positive
//      semidefinite up to rounding; no clamp, so entries may exceed 1.
// The entries are written out one by one on purpose: the I3D 2019 slides' float2x2 delta =
// { deltaU, deltaV } with mul(transpose(delta), delta) is right in HLSL (rows), but the same code
// ported to GLSL's column-major mat2 computes D D^T; one explicit form serves both languages.
fn specaaFilterAnisotropicF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, sigma2: f16) -> mat2x2h {
    let twoSigma2 = 2.0 * sigma2;
    let alpha2XX = alpha2XY.x + twoSigma2 * (deltaU.x * deltaU.x + deltaV.x * deltaV.x);
    let alpha2XYOff = twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y);
    let alpha2YY = alpha2XY.y + twoSigma2 * (deltaU.y * deltaU.y + deltaV.y * deltaV.y);
    return mat2x2h(alpha2XX, alpha2XYOff, alpha2XYOff, alpha2YY);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
fn specaaFilterAnisotropicDefaultF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h) -> mat2x2h {
    return specaaFilterAnisotropicF16(alpha2XY, deltaU, deltaV, f16(SPECAA_DEFAULT_SIGMA2));
}

// Biased axis-aligned filter, I3D 2019: the footprint's bounding rectangle r = |dU| + |dV| gives
// alpha2' = saturate(alpha2 + min(2 sigma2 r^2, kappa)) per axis. Over-filters rotated footprints.
// In:  alpha2XY in [0, 1]^2; deltaU, deltaV dpdx/dpdy of specaaProjectedHalfvector(hTS), finite
//      (an overflowing r^2 saturates to kappa); sigma2 > 0; kappa in [0, 1].
// Out: (alphaX'^2, alphaY'^2) in [alpha2XY, 1]^2.
fn specaaFilterAxisAlignedF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, sigma2: f16, kappa: f16) -> vec2h {
    let boundingRectangle = abs(deltaU) + abs(deltaV);
    let kernelAlpha2 = min((2.0 * sigma2) * (boundingRectangle * boundingRectangle), vec2h(kappa, kappa));
    return saturate(alpha2XY + kernelAlpha2);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterAxisAlignedDefaultF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h) -> vec2h {
    return specaaFilterAxisAlignedF16(alpha2XY, deltaU, deltaV, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// Kaplanyan 2016 forward filter, for comparison: the same bounding-rectangle kernel as
// specaaFilterAxisAligned, but fed slope-space derivatives.
// In:  deltaUSlope, deltaVSlope dpdx/dpdy of specaaSlopeHalfvector(hTS); otherwise as
//      specaaFilterAxisAligned. Out: as specaaFilterAxisAligned.
fn specaaFilterKaplanyan2016F16(alpha2XY: vec2h, deltaUSlope: vec2h, deltaVSlope: vec2h, sigma2: f16, kappa: f16) -> vec2h {
    return specaaFilterAxisAlignedF16(alpha2XY, deltaUSlope, deltaVSlope, sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterKaplanyan2016DefaultF16(alpha2XY: vec2h, deltaUSlope: vec2h, deltaVSlope: vec2h) -> vec2h {
    return specaaFilterAxisAlignedF16(alpha2XY, deltaUSlope, deltaVSlope, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// ---------------------------------------------------------------------------------------------
// Isotropic normal-based filters (deferred, or forward at one cost for any number of lights).
// In (all three): alpha2 in [0, 1]; dndx, dndy dpdx/dpdy of the world-space shading normal
// (unnormalised differences are fine; world space stands in for tangent space, so no tangent frame
// is needed), within the contract limit; sigma2 in [1/256, 1]; kappa in [0, 1].
// Out (all three): alpha2' in [alpha2, 1]. Where Inf and NaN follow IEEE (WGSL does not promise it), an infinite derivative
// saturates the kernel to kappa; a NaN argument gives NaN or a value in [0, 1] (min and clamp may
// return either operand for NaN).
// ---------------------------------------------------------------------------------------------

// Shared tail: alpha2' = saturate(alpha2 + min(kernelAlpha2, kappa)).
fn specaaAddClampedKernelF16(alpha2: f16, kernelAlpha2: f16, kappa: f16) -> f16 {
    return saturate(alpha2 + min(kernelAlpha2, kappa));
}

// Average-eigenvalue kernel (I3D 2019, recommended): k = sigma2 (|dndx|^2 + |dndy|^2), the trace
// of the normal-difference covariance (the factor 2 of the convolution and the 1/2 of the average
// cancel).
fn specaaFilterIsotropicF16(alpha2: f16, dndx: vec3h, dndy: vec3h, sigma2: f16, kappa: f16) -> f16 {
    let variance = sigma2 * (dot(dndx, dndx) + dot(dndy, dndy));
    return specaaAddClampedKernelF16(alpha2, variance, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterIsotropicDefaultF16(alpha2: f16, dndx: vec3h, dndy: vec3h) -> f16 {
    return specaaFilterIsotropicF16(alpha2, dndx, dndy, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// Max-eigenvalue kernel, for comparison: k = 2 sigma2 lambdaMax(G), G the 2x2 Gram matrix of
// dndx and dndy (its eigenvalues are the nonzero ones of dndx dndx^T + dndy dndy^T).
fn specaaFilterIsotropicMaxEigenvalueF16(alpha2: f16, dndx: vec3h, dndy: vec3h, sigma2: f16, kappa: f16) -> f16 {
    let gramXX = dot(dndx, dndx);
    let gramYY = dot(dndy, dndy);
    let gramXY = dot(dndx, dndy);
    let trace = gramXX + gramYY;
    let halfDifference = 0.5 * (gramXX - gramYY);
    let lambdaMax = 0.5 * trace + sqrt(halfDifference * halfDifference + gramXY * gramXY);
    // lambdaMax >= trace / 2, so once sigma2 * trace reaches kappa the kernel is clamped anyway; the
    // select also keeps Inf - Inf (huge finite derivatives) from becoming NaN.
    let kernelFromLambdaMax = (2.0 * sigma2) * lambdaMax;
    let kernelAlpha2 = select(kernelFromLambdaMax, kappa, sigma2 * trace >= kappa);
    return specaaAddClampedKernelF16(alpha2, kernelAlpha2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterIsotropicMaxEigenvalueDefaultF16(alpha2: f16, dndx: vec3h, dndy: vec3h) -> f16 {
    return specaaFilterIsotropicMaxEigenvalueF16(alpha2, dndx, dndy, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// Sum-of-eigenvalues kernel, for comparison: k = 2 sigma2 (|dndx|^2 + |dndy|^2), twice the average.
fn specaaFilterIsotropicSumEigenvaluesF16(alpha2: f16, dndx: vec3h, dndy: vec3h, sigma2: f16, kappa: f16) -> f16 {
    let trace = dot(dndx, dndx) + dot(dndy, dndy);
    return specaaAddClampedKernelF16(alpha2, (2.0 * sigma2) * trace, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterIsotropicSumEigenvaluesDefaultF16(alpha2: f16, dndx: vec3h, dndy: vec3h) -> f16 {
    return specaaFilterIsotropicSumEigenvaluesF16(alpha2, dndx, dndy, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// Previous deferred approximation (Kaplanyan 2016), for comparison: maxWidth of the bounding
// rectangle of the slope-space derivatives of the quad-averaged tangent-space normal gives
// k = 2 sigma2 maxWidth^2. Conservative (over-filters) and needs a tangent frame.
// In:  alpha2 in [0, 1]; deltaU, deltaV dpdx/dpdy of avgNormalTS.xy / |avgNormalTS.z| (see
//      specaaFilterKaplanyan2016DeferredFragment), finite; sigma2 > 0; kappa in [0, 1].
// Out: alpha2' in [alpha2, 1].
fn specaaFilterKaplanyan2016DeferredF16(alpha2: f16, deltaU: vec2h, deltaV: vec2h, sigma2: f16, kappa: f16) -> f16 {
    let boundingRectangle = abs(deltaU) + abs(deltaV);
    let maxWidth = max(boundingRectangle.x, boundingRectangle.y);
    let variance = sigma2 * (maxWidth * maxWidth);
    return specaaAddClampedKernelF16(alpha2, 2.0 * variance, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterKaplanyan2016DeferredDefaultF16(alpha2: f16, deltaU: vec2h, deltaV: vec2h) -> f16 {
    return specaaFilterKaplanyan2016DeferredF16(alpha2, deltaU, deltaV, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// ---------------------------------------------------------------------------------------------
// Normal maps: the spread of the normals inside a texel footprint, as alpha2. A mipmapped normal
// map averages unit normals; the average is shorter than 1 by as much as they spread (Toksvig 2005).
// Fitting a von Mises-Fisher lobe to the average (concentration kappaVmf ~ (3r - r^3) / (1 - r^2),
// Banerjee et al. 2005, as Han et al. 2007 do) gives a normal spread whose slopes have variance
// 1 / kappaVmf per axis; a Beckmann-like lobe of alpha2 has slope variance alpha2 / 2 per axis, and
// slope variances add, so the map adds 2 / kappaVmf to alpha2. To first order in 1 - r this is
// Toksvig's 2 (1 - r) / r. LEAN mapping (Olano and Baker 2010) keeps the full 2x2 slope covariance
// from first and second slope moments instead. Geometric kernel and map term add as variances;
// kappa clamps only the geometric kernel, which is an estimate from screen-space differences, not
// the map term, which the prefiltered mips measure.
// ---------------------------------------------------------------------------------------------

// The alpha2 a normal map's spread adds: 2 (1 - r^2) / (r (3 - r^2)), r the length of the
// filtered, unnormalised normal fetched from the mipmapped map (decoded to [-1, 1] per channel;
// from a two-channel map, a separate length or variance texture: a reconstructed z makes r 1).
// In:  averageNormalLength r, any value. r >= 1 (a flat map, or 8-bit or block-compression
//      rounding above 1) adds exactly 0. r is taken at least 1/2, where the term is 1.09 and any
//      alpha2 saturates anyway, so r -> 0 and r < 0 give 1.09, never a division by 0.
// Out: the term in [0, 1.0909]; add it to alpha2 and saturate (or use the NormalMapped filters).
//      NaN gives NaN or a value in that range (min and max may return either operand for NaN).
fn specaaNormalMapVarianceAlpha2F16(averageNormalLength: f16) -> f16 {
    let clampedLength = min(max(averageNormalLength, 0.5), 1.0);
    // (1 - r)(1 + r) rather than 1 - r^2: 1 - r is exact for r in [1/2, 1], so r near 1 keeps its digits.
    let oneMinusLength2 = (1.0 - clampedLength) * (1.0 + clampedLength);
    return (2.0 * oneMinusLength2) / (clampedLength * (3.0 - clampedLength * clampedLength));
}

// The alpha2 matrix of a LEAN map: 2 (E[b b^T] - E[b] E[b]^T), b = n.xy / n.z the slope of the
// map's normals in the tangent frame the shading uses, E[.] the mip's average.
// In:  meanSlope (E[bx], E[by]) and secondMoments (E[bx^2], E[bx by], E[by^2]) as fetched from
//      the moment textures (specaa prefilter writes them), finite, |components| within the
//      contract limit. Rounding of the stored moments can make a variance negative or the
//      covariance larger than the variances allow: variances are clamped at 0, and the covariance
//      to +-sqrt(varianceX varianceY), so the result is always positive semidefinite.
// Out: the symmetric 2x2 map term, to add to the anisotropic filter's matrix
//      (specaaFilterAnisotropicNormalMapped); a flat map (b constant) gives the zero matrix.
fn specaaNormalMapCovarianceAlpha2F16(meanSlope: vec2h, secondMoments: vec3h) -> mat2x2h {
    let varianceX = max(secondMoments.x - meanSlope.x * meanSlope.x, 0.0);
    let varianceY = max(secondMoments.z - meanSlope.y * meanSlope.y, 0.0);
    let covariance = secondMoments.y - meanSlope.x * meanSlope.y;
    let varianceProduct = varianceX * varianceY;
    let bound = sqrt(varianceProduct);
    let negativeBound = -bound;
    let covarianceClamped = min(max(covariance, negativeBound), bound);
    let alpha2XX = 2.0 * varianceX;
    let alpha2XYOff = 2.0 * covarianceClamped;
    let alpha2YY = 2.0 * varianceY;
    return mat2x2h(alpha2XX, alpha2XYOff, alpha2XYOff, alpha2YY);
}

// specaaFilterIsotropic with a normal map: alpha2' = saturate(alpha2 + mapTerm + min(k, kappa)),
// k the average-eigenvalue kernel of dndx, dndy and mapTerm = specaaNormalMapVarianceAlpha2(r).
// In:  as specaaFilterIsotropic, plus averageNormalLength as specaaNormalMapVarianceAlpha2 takes
//      it. dndx, dndy: dpdx/dpdy of the shading normal (the normal-mapped one also carries the map's
//      change from pixel to pixel when the map is magnified; the interpolated vertex normal, which
//      Unity HDRP, Filament and Unreal 5 differentiate, only the geometry's).
// Out: alpha2' in [alpha2, 1]; a flat map (r >= 1) gives exactly specaaFilterIsotropic's result.
fn specaaFilterIsotropicNormalMappedF16(alpha2: f16, dndx: vec3h, dndy: vec3h, averageNormalLength: f16, sigma2: f16, kappa: f16) -> f16 {
    let mapAlpha2 = specaaNormalMapVarianceAlpha2F16(averageNormalLength);
    return specaaFilterIsotropicF16(alpha2 + mapAlpha2, dndx, dndy, sigma2, kappa);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterIsotropicNormalMappedDefaultF16(alpha2: f16, dndx: vec3h, dndy: vec3h, averageNormalLength: f16) -> f16 {
    return specaaFilterIsotropicNormalMappedF16(alpha2, dndx, dndy, averageNormalLength, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// specaaFilterAnisotropic with a LEAN map: A' = diag(alpha2XY) + 2 sigma2 (dU dU^T + dV dV^T) + M,
// M = specaaNormalMapCovarianceAlpha2(...) in the same tangent frame as the half vector.
// In:  as specaaFilterAnisotropic, plus mapAlpha2Matrix symmetric positive semidefinite.
// Out: the symmetric 2x2 matrix A' for the matrix GGX (no clamp, as specaaFilterAnisotropic; keep
//      its eigenvalues within the matrix GGX's contract).
fn specaaFilterAnisotropicNormalMappedF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, mapAlpha2Matrix: mat2x2h, sigma2: f16) -> mat2x2h {
    let filtered = specaaFilterAnisotropicF16(alpha2XY, deltaU, deltaV, sigma2);
    let alpha2XX = filtered[0][0] + mapAlpha2Matrix[0][0];
    let alpha2XYOff = filtered[0][1] + mapAlpha2Matrix[0][1];
    let alpha2YY = filtered[1][1] + mapAlpha2Matrix[1][1];
    return mat2x2h(alpha2XX, alpha2XYOff, alpha2XYOff, alpha2YY);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
fn specaaFilterAnisotropicNormalMappedDefaultF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, mapAlpha2Matrix: mat2x2h) -> mat2x2h {
    return specaaFilterAnisotropicNormalMappedF16(alpha2XY, deltaU, deltaV, mapAlpha2Matrix, f16(SPECAA_DEFAULT_SIGMA2));
}

// ---------------------------------------------------------------------------------------------
// Stable forward filters (JCGT 2021): the kernel is added in projected space, where roughness is
// p = alpha2 / (1 - alpha2) per axis, and the sum is mapped back with alpha2' = p' / (1 + p').
// The round trip keeps alpha2' below 1 without a saturate, and alpha2 = 1 (p = Inf) stays exactly 1
// along its axis: every formula below is multiplied through by (1 - alpha2), so nothing divides by
// it. Compared with the practical filters (a plain sum, then saturate) the results agree to
// first order for small kernels and small alpha2 (|difference| <= k (2 alpha2 + k)), and differ
// where the practical sum would exceed 1 or rough inputs would saturate: prefer these for rough
// materials and large footprints, the practical ones where every instruction counts.
// ---------------------------------------------------------------------------------------------

// Stable non-axis-aligned filter: P = diag(alpha2 / (1 - alpha2)) + K with
// K = 2 sigma2 (dU dU^T + dV dV^T), and A' = P (I + P)^-1 = I - (I + P)^-1.
// In:  alpha2XY in [0, 1]^2; deltaU, deltaV dpdx/dpdy of specaaProjectedHalfvector(hTS), finite with
//      |d| <= (largest finite / 64)^(1/4) (1.5e9 in fp32, 5.6 in fp16, 4 relaxed: the determinant of
//      K is quartic in them); sigma2 in [1/256, 1].
// Out: the symmetric slope-space roughness matrix A' (A'[0][1] == A'[1][0] exactly), positive
//      semidefinite with eigenvalues p_i / (1 + p_i) in [min alpha2, 1]: below 1 unless an alpha2
//      is 1, which gives exactly 1 on that axis and 0 off the diagonal; the diagonal entries never
//      exceed 1, rounding included. Zero derivatives return diag(alpha2XY). Monotone: a larger
//      footprint never gives a smaller A'.
//      alpha2 outside [0, 1] is outside the contract (the denominator may reach 0).
fn specaaFilterAnisotropicStableF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, sigma2: f16) -> mat2x2h {
    let twoSigma2 = 2.0 * sigma2;
    let kernelXX = twoSigma2 * (deltaU.x * deltaU.x + deltaV.x * deltaV.x);
    let kernelXY = twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y);
    let kernelYY = twoSigma2 * (deltaU.y * deltaU.y + deltaV.y * deltaV.y);
    // det K = (2 sigma2)^2 (dU.x dV.y - dU.y dV.x)^2 (Cauchy-Binet): a square, so never negative,
    // where kernelXX * kernelYY - kernelXY^2 would cancel.
    let kernelCross = twoSigma2 * (deltaU.x * deltaV.y - deltaU.y * deltaV.x);
    let kernelDeterminant = kernelCross * kernelCross;
    // With e = 1 - alpha2 per axis, P (I + P)^-1 = [[Pxx + det P, Pxy], [Pxy, Pyy + det P]] / (1 + tr P + det P),
    // times ex ey above and below: every term is a product of non-negative factors. The
    // denominator, 1 + kxx ex + kyy ey + det K ex ey, is written as numeratorXX + ex (1 + kyy ey)
    // (and likewise for yy), so it is never below the numerator: the diagonal never exceeds 1,
    // even rounded, and is exactly 1 where e = 0.
    let oneMinusAlpha2X = 1.0 - alpha2XY.x;
    let oneMinusAlpha2Y = 1.0 - alpha2XY.y;
    let onePlusKernelXXScaled = 1.0 + kernelXX * oneMinusAlpha2X;
    let onePlusKernelYYScaled = 1.0 + kernelYY * oneMinusAlpha2Y;
    let numeratorXX = alpha2XY.x * onePlusKernelYYScaled + oneMinusAlpha2X * (kernelXX + kernelDeterminant * oneMinusAlpha2Y);
    let numeratorYY = alpha2XY.y * onePlusKernelXXScaled + oneMinusAlpha2Y * (kernelYY + kernelDeterminant * oneMinusAlpha2X);
    let denominatorXX = numeratorXX + oneMinusAlpha2X * onePlusKernelYYScaled;
    let denominatorYY = numeratorYY + oneMinusAlpha2Y * onePlusKernelXXScaled;
    let alpha2XYOff = (kernelXY * (oneMinusAlpha2X * oneMinusAlpha2Y)) / denominatorXX;
    return mat2x2h(numeratorXX / denominatorXX, alpha2XYOff, alpha2XYOff, numeratorYY / denominatorYY);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2.
fn specaaFilterAnisotropicStableDefaultF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h) -> mat2x2h {
    return specaaFilterAnisotropicStableF16(alpha2XY, deltaU, deltaV, f16(SPECAA_DEFAULT_SIGMA2));
}

// Stable axis-aligned filter: the bounding-rectangle kernel k = min(2 sigma2 r^2, kappa) of
// specaaFilterAxisAligned, added in projected space per axis: p' = alpha2 / (1 - alpha2) + k,
// alpha2' = p' / (1 + p') = (alpha2 + k (1 - alpha2)) / (1 + k (1 - alpha2)).
// kappa clamps the kernel where it is added (projected space), not the result: alpha2' still
// tends to 1, never past it, and a rough input never comes out smoother (Unity's variant clamps
// p' instead, which caps alpha2' at 0.5). The contribution to alpha2 is k (1 - alpha2)^2 /
// (1 + k (1 - alpha2)) <= k, so kappa bounds it as in the practical filter.
// In:  as specaaFilterAxisAligned (an overflowing r^2 saturates to kappa).
// Out: (alphaX'^2, alphaY'^2) in [alpha2XY, 1]^2; 1 exactly where alpha2 is 1; alpha2XY exactly
//      for zero derivatives or kappa = 0.
fn specaaFilterAxisAlignedStableF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h, sigma2: f16, kappa: f16) -> vec2h {
    let boundingRectangle = abs(deltaU) + abs(deltaV);
    let kernelProjected = min((2.0 * sigma2) * (boundingRectangle * boundingRectangle), vec2h(kappa, kappa));
    let kernelScaled = kernelProjected * (vec2h(1.0, 1.0) - alpha2XY);
    return (alpha2XY + kernelScaled) / (vec2h(1.0, 1.0) + kernelScaled);
}

// As above with sigma2 = SPECAA_DEFAULT_SIGMA2, kappa = SPECAA_DEFAULT_KAPPA.
fn specaaFilterAxisAlignedStableDefaultF16(alpha2XY: vec2h, deltaU: vec2h, deltaV: vec2h) -> vec2h {
    return specaaFilterAxisAlignedStableF16(alpha2XY, deltaU, deltaV, f16(SPECAA_DEFAULT_SIGMA2), f16(SPECAA_DEFAULT_KAPPA));
}

// ---------------------------------------------------------------------------------------------
// GGX with a 2x2 roughness matrix (Heitz 2014's anisotropic GGX with a general slope covariance).
// alpha2Matrix: the symmetric positive definite slope-space roughness matrix A that the
// anisotropic filters return; diag(alphaX^2, alphaY^2) is ordinary anisotropic GGX along the
// tangent frame, alpha2 * I isotropic GGX. Only [0][0], [0][1] and [1][1] are read, so the
// matrix means the same in GLSL (column-major) and HLSL (row-major).
// Vectors are tangent space (specaaHalfvectorTS's frame), unit length (within 1%), z along the
// normal.
// CONTRACT (checked by specaa conform): the eigenvalues of alpha2Matrix lie in [2^-16, 1] in fp32
// and [2^-6, 1] in fp16 and relaxed precision (alpha >= 0.0039 and 0.125: the determinant and the
// lobe must stay normal numbers; the practical filters can exceed 1, the stable ones cannot).
// As alpha2 -> 0 D becomes a delta at the normal: a singular matrix (det A = 0, e.g. alpha2 = 0)
// is outside the contract, where D returns 0 away from the normal and Inf or NaN at it, and the
// masking terms tend to a smooth surface's (G1 = 1 above the horizon). Where Inf and
// NaN follow IEEE (WGSL does not promise it) a NaN argument gives NaN, or 0 where the horizon select discards it
// (a NaN z compares false), or the other operand of a max.
// ACCURACY (against the exact function of the entries and vectors as passed, as
// tests/model/ggx_matrix_accuracy_test.cpp measures against Heitz 2014's forms in long double):
// u = 2^-24 (fp32) or 2^-11 (fp16), kappa = lambdaMax / lambdaMin of A. det A and the cross terms
// of the quadratic forms come from specaaDifferenceOfProducts (error-free products in fp32, in
// every precision) and the forms are sums of non-negative terms, so nothing cancels: in fp32,
// with round-to-nearest add, sub and mul and the error-free steps evaluated as written, the relative error
// is bounded by D 34 u, Lambda 16 u, G1 8 u, G2 22 u and the specular term 42 u + 4 sqrt(kappa) u
// (its half vector is rounded, and D's sensitivity to it grows as sqrt(kappa)) whatever kappa
// within the contract (plus the device's ULP allowances for division and inverse square root);
// measured D 14.2 u, Lambda 6.4 u over the contract's pool and D 12 u at kappa = 2^16 (the direct
// forms: 1.8e4 u and 8.7e4 u). f16: the f32 part rounds once to f16,
// then a few f16 operations: bounded by the same counts in f16's u. Where a compiler fuses or
// reassociates the error-free steps (WGSL has no `precise`) the direct forms' accuracy returns, whose
// error grows as u kappa (bounded by (10 kappa + 32) u for D, Lambda, G1 and G2). Entries far
// below the contract (under about 2^-60) underflow in the squares sooner than the direct forms.
// ---------------------------------------------------------------------------------------------

// specaaDifferenceOfProducts for f16 operands: the error-free products run in f32 (specaa.wgsl),
// then round once to f16.
fn specaaDifferenceOfProductsF16(x1Value: f16, y1Value: f16, x2Value: f16, y2Value: f16) -> f16 {
    return f16(specaaDifferenceOfProducts(f32(x1Value), f32(y1Value), f32(x2Value), f32(y2Value)));
}

// det A = a d - b^2, to a few ulp for any eigenvalue ratio (specaaDifferenceOfProducts).
fn specaaAlpha2DeterminantF16(alpha2Matrix: mat2x2h) -> f16 {
    return specaaDifferenceOfProductsF16(alpha2Matrix[0][0], alpha2Matrix[1][1], alpha2Matrix[0][1], alpha2Matrix[0][1]);
}

// w.xy^T A w.xy: the squared roughness along w's projection onto the tangent plane, scaled by
// |w.xy|^2 (for A = alpha2 I it is alpha2 (1 - w.z^2)). Shared by the masking functions.
// Written as ((a x + b y)^2 + det A y^2) / a, a sum of non-negative terms, with a x + b y from
// specaaDifferenceOfProducts: a few ulp where a x^2 + 2 b x y + d y^2 would cancel.
// In:  alpha2Matrix as in the contract above, alpha2Determinant = specaaAlpha2Determinant of it.
fn specaaAlpha2QuadraticFormWithDeterminantF16(alpha2Matrix: mat2x2h, alpha2Determinant: f16, directionXY: vec2h) -> f16 {
    let cross = specaaDifferenceOfProductsF16(alpha2Matrix[0][0], directionXY.x, -alpha2Matrix[0][1], directionXY.y);
    return (cross * cross + alpha2Determinant * (directionXY.y * directionXY.y)) / alpha2Matrix[0][0];
}

// As above, det A computed here.
fn specaaAlpha2QuadraticFormF16(alpha2Matrix: mat2x2h, directionXY: vec2h) -> f16 {
    let determinant = specaaAlpha2DeterminantF16(alpha2Matrix);
    return specaaAlpha2QuadraticFormWithDeterminantF16(alpha2Matrix, determinant, directionXY);
}

// Normal distribution D(m) = chi+(m.z) / (pi sqrt(det A) (m.xy^T A^-1 m.xy + m.z^2)^2), normalised:
// the integral of D(m) m.z over the hemisphere is 1. A^-1 = adj(A) / det(A), and
// m.xy^T adj(A) m.xy = d x^2 - 2 b x y + a y^2 = ((a y - b x)^2 + det A x^2) / a: non-negative
// terms, with det A and a y - b x from specaaDifferenceOfProducts.
// In:  alpha2Matrix as in the contract above; microNormalTS a unit micro-normal (half vector).
// Out: D >= 0 in 1/sr, at most 1 / (pi sqrt(det A)) (at the normal); 0 for m.z < 0 (-0 and 0
//      count as on the horizon, where D is small but not 0).
fn specaaGgxMatrixDF16(alpha2Matrix: mat2x2h, microNormalTS: vec3h) -> f16 {
    let determinant = specaaAlpha2DeterminantF16(alpha2Matrix);
    let m = microNormalTS.xy;
    let cross = specaaDifferenceOfProductsF16(alpha2Matrix[0][0], m.y, alpha2Matrix[0][1], m.x);
    let adjugateForm = (cross * cross + determinant * (m.x * m.x)) / alpha2Matrix[0][0];
    let lobe = 1.0 / (microNormalTS.z * microNormalTS.z + adjugateForm * (1.0 / determinant));
    let distribution = (inverseSqrt(determinant) * lobe) * (lobe * f16(SPECAA_INV_PI));
    return select(0.0, distribution, microNormalTS.z >= 0.0);
}

// Smith Lambda(w) = (sqrt(1 + w.xy^T A w.xy / w.z^2) - 1) / 2, evaluated as
// s / (2 w.z (w.z + sqrt(w.z^2 + s))) with s = w.xy^T A w.xy (no cancellation for smooth A).
// In:  alpha2Matrix as in the contract; directionTS a unit direction above the horizon with
//      w.z >= 2^-60 (fp32) or 2^-6 (fp16, relaxed), so that Lambda <= 1 / (4 w.z^2) stays finite.
// Out: Lambda >= 0; 0 for w along the normal. At and below the horizon (w.z <= 0) Lambda is +Inf
//      (NaN for w = (0, 0, -1)), the limit from above: use G1/G2 there, which return 0.
fn specaaGgxMatrixLambdaF16(alpha2Matrix: mat2x2h, directionTS: vec3h) -> f16 {
    let projectedAlpha2 = specaaAlpha2QuadraticFormF16(alpha2Matrix, directionTS.xy);
    let cosine = max(directionTS.z, 0.0);
    let root = sqrt(directionTS.z * directionTS.z + projectedAlpha2);
    return projectedAlpha2 / ((2.0 * cosine) * (cosine + root));
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) = 2 w.z / (w.z + sqrt(w.z^2 + w.xy^T A w.xy)).
// In:  alpha2Matrix as in the contract; directionTS any unit direction.
// Out: G1 in [0, 1]; 1 along the normal, 0 on and below the horizon (chi+), with no division
//      by w.z (sqrt(w.z^2 + s) >= sqrt(alpha2 min) for a unit w).
fn specaaGgxMatrixG1F16(alpha2Matrix: mat2x2h, directionTS: vec3h) -> f16 {
    let projectedAlpha2 = specaaAlpha2QuadraticFormF16(alpha2Matrix, directionTS.xy);
    let cosine = max(directionTS.z, 0.0);
    return (2.0 * cosine) / (cosine + sqrt(directionTS.z * directionTS.z + projectedAlpha2));
}

// Height-correlated masking-shadowing G2(v, l) = 1 / (1 + Lambda(v) + Lambda(l)), evaluated as
// 2 g h / (g + h) with g = v.z / sqrt(v.z^2 + s_v) and h likewise for l (each in [0, 1]).
// In:  alpha2Matrix as in the contract; viewTS, lightTS any unit directions.
// Out: G2 in [0, min(G1(v), G1(l))]; 0 when either direction is on or below the horizon. The sum
//      g + h is floored at 2^-14, which keeps 0 / 0 out in every precision: below it (both
//      directions within about 2^-14 of the horizon) the result 2 g h / 2^-14 is continuous with
//      the exact value and below it, and both are under 2^-13.
fn specaaGgxMatrixG2F16(alpha2Matrix: mat2x2h, viewTS: vec3h, lightTS: vec3h) -> f16 {
    let viewCosine = max(viewTS.z, 0.0);
    let lightCosine = max(lightTS.z, 0.0);
    let determinant = specaaAlpha2DeterminantF16(alpha2Matrix);
    let viewAlpha2 = specaaAlpha2QuadraticFormWithDeterminantF16(alpha2Matrix, determinant, viewTS.xy);
    let lightAlpha2 = specaaAlpha2QuadraticFormWithDeterminantF16(alpha2Matrix, determinant, lightTS.xy);
    let viewRatio = viewCosine / sqrt(viewTS.z * viewTS.z + viewAlpha2);
    let lightRatio = lightCosine / sqrt(lightTS.z * lightTS.z + lightAlpha2);
    return (2.0 * (viewRatio * lightRatio)) / max(viewRatio + lightRatio, f16(SPECAA_TINY));
}

// Specular microfacet term with the filter's widening in D alone:
// D(h; filteredAlpha2Matrix) G2(v, l; materialAlpha2Matrix) / (4 |n.v| |n.l|), h = normalize(v + l),
// written as D / (2 (l.z sqrt(v.z^2 + s_v) + v.z sqrt(l.z^2 + s_l))) with s_w = w.xy^T A w.xy of the
// material's matrix, so that v.z l.z cancels. NDF filtering (Kaplanyan et al. 2016) convolves the
// normal distribution with the pixel's spread of half vectors and treats Fresnel and
// masking-shadowing as constant over the footprint; feeding the widened matrix to G2 as well masks
// the widened lobe as if the surface were that rough, which darkens grazing pixels (specaa trade
// measures it: docs/results.md). Multiply by Fresnel, n.l and the light's radiance.
// In:  both matrices as in the contract; filteredAlpha2Matrix a filter's result
//      (specaaFilterAnisotropic and its kin, or alpha2' I of an isotropic filter),
//      materialAlpha2Matrix the surface's own, unfiltered matrix, what its microfacets mask with;
//      viewTS, lightTS as for specaaGgxMatrixSpecular.
// Out: the BRDF value in 1/sr, >= 0; 0 when either direction is on or below the horizon. With both
//      matrices equal it is specaaGgxMatrixSpecular bit for bit (that function is this one with one
//      matrix). For filteredAlpha2Matrix - materialAlpha2Matrix positive semidefinite it is never
//      below specaaGgxMatrixSpecular(filteredAlpha2Matrix, ...) in exact arithmetic: G2 only falls
//      as its matrix grows; along the normal (v = l = n) the two are equal bit for bit.
fn specaaGgxMatrixSpecularFilteredF16(filteredAlpha2Matrix: mat2x2h, materialAlpha2Matrix: mat2x2h, viewTS: vec3h, lightTS: vec3h) -> f16 {
    let distribution = specaaGgxMatrixDF16(filteredAlpha2Matrix, normalize(viewTS + lightTS));
    let viewCosine = max(viewTS.z, 0.0);
    let lightCosine = max(lightTS.z, 0.0);
    let determinant = specaaAlpha2DeterminantF16(materialAlpha2Matrix);
    let viewAlpha2 = specaaAlpha2QuadraticFormWithDeterminantF16(materialAlpha2Matrix, determinant, viewTS.xy);
    let lightAlpha2 = specaaAlpha2QuadraticFormWithDeterminantF16(materialAlpha2Matrix, determinant, lightTS.xy);
    let viewRoot = sqrt(viewTS.z * viewTS.z + viewAlpha2);
    let lightRoot = sqrt(lightTS.z * lightTS.z + lightAlpha2);
    let specular = distribution / (2.0 * (lightCosine * viewRoot + viewCosine * lightRoot));
    return select(specular, 0.0, min(viewTS.z, lightTS.z) <= 0.0);
}

// Specular microfacet term D(h) G2(v, l) / (4 |n.v| |n.l|) with h = normalize(v + l): the term above
// with one matrix. Multiply by Fresnel, n.l and the light's radiance. To shade with a filtered
// matrix, prefer specaaGgxMatrixSpecularFiltered (D widened, G2 the material's).
// In:  alpha2Matrix as in the contract; viewTS, lightTS unit directions, both with z >= 2^-60
//      (fp32) or 2^-6 (fp16, relaxed), and |viewTS + lightTS| >= 1/16.
// Out: the BRDF value in 1/sr, >= 0; 0 when either direction is on or below the horizon.
fn specaaGgxMatrixSpecularF16(alpha2Matrix: mat2x2h, viewTS: vec3h, lightTS: vec3h) -> f16 {
    return specaaGgxMatrixSpecularFilteredF16(alpha2Matrix, alpha2Matrix, viewTS, lightTS);
}

// The energy-keeping lobe's factor over GGX: w + (1 - w) ((1 + t) exp(-t / 2))^2 (specaaGgxMatrixMixtureD
// says why), with w = sqrt(det A / det A') (1 where det A >= det A') and t = m.xy^T A'^-1 m.xy / m.z^2.
// In:  the two matrices and microNormalTS as for specaaGgxMatrixMixtureD.
// Out: a factor in [w, 1.47] (the Beckmann part peaks at t = 1), exactly 1 where w = 1. m.z^2 is
//      floored at 1/64 (82.8 degrees from the normal): below it t >= 63 in the contract (eigenvalues
//      <= 1) and the Beckmann part is under 4096 exp(-63) = 2e-24 with or without the floor, while
//      t <= 4096 and the squared factor stay finite in fp16.
fn specaaImplGgxMatrixMixtureFactorF16(filteredAlpha2Matrix: mat2x2h, materialAlpha2Matrix: mat2x2h, microNormalTS: vec3h) -> f16 {
    let filteredDeterminant = specaaAlpha2DeterminantF16(filteredAlpha2Matrix);
    let materialDeterminant = specaaAlpha2DeterminantF16(materialAlpha2Matrix);
    let determinantRatio = materialDeterminant / filteredDeterminant;
    let ratioRoot = sqrt(determinantRatio);
    let tailWeight = select(ratioRoot, 1.0, materialDeterminant >= filteredDeterminant);
    let m = microNormalTS.xy;
    let cross = specaaDifferenceOfProductsF16(filteredAlpha2Matrix[0][0], m.y, filteredAlpha2Matrix[0][1], m.x);
    let adjugateForm = (cross * cross + filteredDeterminant * (m.x * m.x)) / filteredAlpha2Matrix[0][0];
    let cosine2 = max(microNormalTS.z * microNormalTS.z, f16(SPECAA_MIXTURE_MIN_COS2));
    let exponent = (adjugateForm * (1.0 / filteredDeterminant)) / cosine2;
    let halfNegativeExponent = -0.5 * exponent;
    let beckmannRoot = (1.0 + exponent) * exp(halfNegativeExponent);
    return tailWeight + (1.0 - tailWeight) * (beckmannRoot * beckmannRoot);
}

// The filtered lobe's normal distribution, keeping the material's energy: a two-lobe mixture
//   D = w D_GGX(m; A') + (1 - w) D_Beckmann(m; A'),  w = sqrt(det A / det A') (1 where det A >= det A'),
// A' = filteredAlpha2Matrix, A = materialAlpha2Matrix, D_Beckmann(m; A') = exp(-t) / (pi sqrt(det A')
// m.z^4) with t = m.xy^T A'^-1 m.xy / m.z^2 (the Gaussian slope distribution of covariance A' / 2).
// Why: a filter widens the material's GGX by the pixel's Gaussian spread of slopes. The convolution
// keeps GGX(A)'s heavy tail, whose mass outside a large circle is proportional to sqrt(det A) (the
// mean over directions e of 1 / (e^T A^-1 e)); a whole GGX at A' carries sqrt(det A' / det A) times
// that tail into slopes no pixel has, and the highlight dims (specaa trade measures 0.6 to 0.8 of
// the reference's mean in the analytic scenes). The mixture keeps exactly the material's tail mass
// in its GGX part and puts the rest in the Gaussian core of the same A' (the convolution's exact
// result for a Beckmann material, Kaplanyan et al. 2016), so the lobe still integrates to 1,
// without a table or a fit. Both parts peak at 1 / (pi sqrt(det A')), and D_Beckmann / D_GGX =
// (1 + t)^2 exp(-t), so D = D_GGX (w + (1 - w) (1 + t)^2 exp(-t)). Assumes the filter's kernel is a
// Gaussian spread of slopes (A' - A positive semidefinite).
// In:  both matrices in the matrix GGX's contract above, as for specaaGgxMatrixSpecularFiltered;
//      microNormalTS a unit micro-normal.
// Out: D >= 0 in 1/sr, normalised as specaaGgxMatrixD; 0 for m.z < 0. Bit for bit
//      specaaGgxMatrixD(filteredAlpha2Matrix, m) where det A >= det A' (no widening: w = 1).
fn specaaGgxMatrixMixtureDF16(filteredAlpha2Matrix: mat2x2h, materialAlpha2Matrix: mat2x2h, microNormalTS: vec3h) -> f16 {
    let ggx = specaaGgxMatrixDF16(filteredAlpha2Matrix, microNormalTS);
    return ggx * specaaImplGgxMatrixMixtureFactorF16(filteredAlpha2Matrix, materialAlpha2Matrix, microNormalTS);
}

// Specular microfacet term with the mixture lobe: specaaGgxMatrixMixtureD(A', A, h) G2(v, l; A) /
// (4 |n.v| |n.l|), h = normalize(v + l): specaaGgxMatrixSpecularFiltered with the energy-keeping
// distribution. Multiply by Fresnel, n.l and the light's radiance.
// In:  as specaaGgxMatrixSpecularFiltered.
// Out: the BRDF value in 1/sr, >= 0; 0 when either direction is on or below the horizon. With both
//      matrices equal it is specaaGgxMatrixSpecular bit for bit.
fn specaaGgxMatrixSpecularFilteredMixtureF16(filteredAlpha2Matrix: mat2x2h, materialAlpha2Matrix: mat2x2h, viewTS: vec3h, lightTS: vec3h) -> f16 {
    let specular = specaaGgxMatrixSpecularFilteredF16(filteredAlpha2Matrix, materialAlpha2Matrix, viewTS, lightTS);
    return specular * specaaImplGgxMatrixMixtureFactorF16(filteredAlpha2Matrix, materialAlpha2Matrix, normalize(viewTS + lightTS));
}

// ---------------------------------------------------------------------------------------------
// Eigen split, for engines whose GGX is axis-aligned only: A = R diag(alpha2X', alpha2Y') R^T with
// R the rotation by theta. Shade with alpha2X', alpha2Y' in the frame turned by theta
// (specaaRotatedTangent / specaaRotatedBitangent) and the result equals the matrix GGX.
// ---------------------------------------------------------------------------------------------

// In:  alpha2Matrix symmetric, positive semidefinite for a meaningful split; contract: entries 0
//      or normal numbers of at most largest finite / 4 in magnitude (denormal entries may be
//      flushed). Any finite entries give finite results; an indefinite matrix gives Rayleigh
//      quotients clamped at 0.
// Out: (alpha2X', alpha2Y', cos theta, sin theta): the eigenvalues (>= 0) along the rotated
//      tangent (cos, sin) and bitangent (-sin, cos). theta is the smaller turn, |theta| <= pi/4,
//      so a diagonal matrix keeps its frame (cos 1, sin 0) and the eigenvalues come in the frame's
//      order, not sorted: alpha2X' is the larger when a > d, the smaller when a < d. At a == d
//      (|theta| = pi/4, where both quarter turns are eigenbases) theta takes the sign of b, so
//      the larger eigenvalue a + |b| comes first, as for a > d, whatever the sign of b: the
//      choice is deterministic. Equal eigenvalues give cos 1, sin 0. The eigenvalues are Rayleigh
//      quotients along the returned axes, so they always lie between A's eigenvalues.
//      Accuracy is relative to scale = max(|a| + |d|, 2|b|, 2^-14): when the anisotropy
//      (|a - d|, 2|b|) is below 2^-14 of the scale the angle is not resolved and A is reproduced
//      to 2^-14 of the scale; above, to a few ulp of the scale (so the smaller eigenvalue of a
//      strongly anisotropic A is accurate to a few ulp of the larger one, not of itself). For a
//      tiny matrix (|a| + |d| and 2|b| below 2^-14 = 6.1e-5) the scale is 2^-14 itself and the
//      accuracy absolute: the angle is resolved above an anisotropy of 2^-28 and A reproduced to
//      2^-28 = 3.7e-9 below it, whatever the size of the entries.
fn specaaEigenSplitAlpha2F16(alpha2Matrix: mat2x2h) -> vec4h {
    let a = alpha2Matrix[0][0];
    let b = alpha2Matrix[0][1];
    let d = alpha2Matrix[1][1];
    // tan(2 theta) = 2b / (a - d). Both scaled into [-1, 1] by |a| + |d| (the trace, for a
    // positive semidefinite A), so that the guard below is relative; no 1 / scale, which would
    // overflow relaxed precision's range for a tiny matrix.
    let scale = max(max(abs(a) + abs(d), abs(b + b)), f16(SPECAA_TINY));
    let difference = (a - d) / scale;
    let offDiagonal = (b + b) / scale;
    // tan(theta) = sign(a - d) 2b / (|a - d| + hypot(a - d, 2b)), through the ratio of the smaller
    // to the larger of |a - d| and |2b|: no squares of entries (no overflow), no cancellation, and
    // a ratio in [0, 1] even for an isotropic matrix (0 / guard). The min with 1 changes no
    // value; it tells the interval model what the division cannot know.
    let differenceSize = abs(difference);
    let offDiagonalSize = abs(offDiagonal);
    let ratio = min(min(differenceSize, offDiagonalSize) / max(max(differenceSize, offDiagonalSize), f16(SPECAA_TINY)), 1.0);
    let root = sqrt(1.0 + ratio * ratio);
    // Both sides are computed and one is selected (no branch on data).
    let tanWhenDifferenceLarger = ratio / (1.0 + root);
    let tanWhenOffDiagonalLarger = 1.0 / (ratio + root);
    let tanSize = select(tanWhenOffDiagonalLarger, tanWhenDifferenceLarger, differenceSize >= offDiagonalSize);
    // theta takes the sign of b (a >= d) or of -b (a < d): at a == d, where +-pi/4 are both
    // eigenbases, that puts the larger eigenvalue first whatever the sign of b, as for a > d.
    let negativeOffDiagonal = -offDiagonal;
    let orientation = select(negativeOffDiagonal, offDiagonal, difference >= 0.0);
    let tanNegative = -tanSize;
    let tanTheta = select(tanNegative, tanSize, orientation >= 0.0);
    let cosTheta = inverseSqrt(1.0 + tanTheta * tanTheta);
    let sinTheta = tanTheta * cosTheta;
    let crossTerm = 2.0 * (b * (cosTheta * sinTheta));
    let alpha2X = (a * (cosTheta * cosTheta) + d * (sinTheta * sinTheta)) + crossTerm;
    let alpha2Y = (a * (sinTheta * sinTheta) + d * (cosTheta * cosTheta)) - crossTerm;
    return vec4h(max(alpha2X, 0.0), max(alpha2Y, 0.0), cosTheta, sinTheta);
}

// The tangent turned by theta within the tangent plane: cos t + sin b.
// In:  tangentWS, bitangentWS the frame's tangent and bitangent (any space, any lengths);
//      cosSin = specaaEigenSplitAlpha2(A).zw (unit).
// Out: the tangent along which alpha2X' applies; unit if the inputs are orthonormal.
fn specaaRotatedTangentF16(tangentWS: vec3h, bitangentWS: vec3h, cosSin: vec2h) -> vec3h {
    return cosSin.x * tangentWS + cosSin.y * bitangentWS;
}

// The bitangent turned by theta: cos b - sin t, along which alpha2Y' applies. In, Out: as
// specaaRotatedTangent; the handedness of (t, b, n) is kept.
fn specaaRotatedBitangentF16(tangentWS: vec3h, bitangentWS: vec3h, cosSin: vec2h) -> vec3h {
    return cosSin.x * bitangentWS - cosSin.y * tangentWS;
}

// ---------------------------------------------------------------------------------------------
// Ray tracing and compute: the differences the core forms take, without screen-space derivatives.
// A pixel's footprint is carried by the ray: a ray cone (spread angle per pixel, hit distance) or
// ray differentials (Igehy 1999). Its offsets are moved along the ray onto the surface's tangent
// plane, and turned into normal differences with the surface's curvature, or by differentiating
// the interpolated vertex normal with the barycentric differences (docs/adoption.md). The
// isotropic filters use only the lengths and the dot product of the two differences, so any two
// orthonormal axes perpendicular to the ray give the same filtered alpha2.
// ---------------------------------------------------------------------------------------------

// Ray-differential transfer: the one-pixel offset of a ray, moved along the ray onto the tangent
// plane of the hit point, offset - d (n . offset) / (n . d).
// In:  offsetWS the difference between the pixel's ray and its neighbour's at the hit distance
//      (a ray differential, or a ray cone's width along an axis perpendicular to the ray), finite,
//      |components| <= sqrt(largest finite) / 4; rayDirectionWS, normalWS unit (world space, any
//      orientation of the normal).
// Out: the position difference on the surface, world units per pixel. |n . d| is taken at least
//      SPECAA_MIN_COS_INCIDENCE with its sign, so at grazing incidence the result is bounded, and
//      at exactly n . d = 0 it is that of n . d = +1/64.
fn specaaRayDifferentialSurfaceDeltaF16(offsetWS: vec3h, rayDirectionWS: vec3h, normalWS: vec3h) -> vec3h {
    let cosIncidence = dot(normalWS, rayDirectionWS);
    // Divide by a magnitude kept away from 0 and apply the sign after: the quotient stays bounded
    // however rounding places cosIncidence around 0 (select: both sides computed, no branch).
    let safeCosMagnitude = max(abs(cosIncidence), f16(SPECAA_MIN_COS_INCIDENCE));
    let alongRayFront = dot(normalWS, offsetWS) / safeCosMagnitude;
    let alongRayBack = -alongRayFront;
    let alongRay = select(alongRayBack, alongRayFront, cosIncidence >= 0.0);
    return offsetWS - rayDirectionWS * alongRay;
}

// Ray cone (Akenine-Moeller et al. 2019): the cone's width at the hit, spreadAngle * hitDistance,
// along axisWS, moved onto the surface as specaaRayDifferentialSurfaceDelta does.
// In:  axisWS unit, perpendicular to the ray (call twice, with two orthonormal axes, for the two
//      differences); rayDirectionWS, normalWS unit; spreadAngle in [0, 1] radians, the angle one
//      pixel subtends (about 2 tan(fovY / 2) / heightInPixels for primary rays; add the surface
//      spread of earlier bounces); hitDistance finite, |hitDistance| <= sqrt(largest finite) / 4.
// Out: the position difference on the surface, world units per pixel.
fn specaaRayConeSurfaceDeltaF16(axisWS: vec3h, rayDirectionWS: vec3h, normalWS: vec3h, spreadAngle: f16, hitDistance: f16) -> vec3h {
    let coneWidth = spreadAngle * hitDistance;
    return specaaRayDifferentialSurfaceDeltaF16(axisWS * coneWidth, rayDirectionWS, normalWS);
}

// The change of the normal over a position difference on a surface of curvature `curvature`
// (1 / radius; the same in every direction, as on a sphere): curvature * (delta - n (n . delta)).
// Feed two of these to the isotropic filters (dndx, dndy) in place of screen-space derivatives.
// In:  positionDeltaWS from specaaRayConeSurfaceDelta or specaaRayDifferentialSurfaceDelta,
//      finite, |components| <= sqrt(largest finite) / 4; normalWS unit; curvature finite,
//      |curvature| <= sqrt(largest finite) / 4, world units^-1 (its sign does not matter to the filters).
// Out: the normal difference, per pixel.
fn specaaRayNormalDeltaF16(positionDeltaWS: vec3h, normalWS: vec3h, curvature: f16) -> vec3h {
    let tangentialDelta = positionDeltaWS - normalWS * dot(normalWS, positionDeltaWS);
    return tangentialDelta * curvature;
}
