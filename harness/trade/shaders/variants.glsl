// specaa trade: one function per variant, each returning the slope-space roughness matrix A that
// the pixel is shaded with. Selected by the harness's variant table (harness/trade/variants.cpp),
// which names the function; adding a variant is one row there and one function here.
// SIGMA2 and KAPPA are the scene's pixel filter (the reference's) and the clamp. The four isotropic
// kernels of the I3D 2019 slides (average, max and sum of eigenvalues, Kaplanyan 2016 deferred) are
// compared at the slides' sigma2 = 0.25, as the slides compare them; the average one also at 1/(2 pi).
#ifndef TRADE_VARIANTS_GLSL
#define TRADE_VARIANTS_GLSL 1

mat2 tradeDiagonal(vec2 alpha2XY) { return mat2(alpha2XY.x, 0.0, 0.0, alpha2XY.y); }
vec3 tradeHalfvectorTS(SurfacePoint p)
{
    return specaaHalfvectorTS(p.tangentWS, p.bitangentWS, p.normalWS, p.viewWS, tradeLightDirectionWS);
}

mat2 variantNone(SurfacePoint p, vec2 fragCoord) { return tradeMaterialA(p); }

// Shipped isotropic kernels: one alpha2 per axis (an anisotropic material widens both).
mat2 variantIsotropicJcgt(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicFragment(a2.x, p.normalWS, SPECAA_SIGMA2_JCGT2021, KAPPA),
                              specaaFilterIsotropicFragment(a2.y, p.normalWS, SPECAA_SIGMA2_JCGT2021, KAPPA)));
}
mat2 variantIsotropicI3d(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantMaxEigenvalue(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicMaxEigenvalueFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicMaxEigenvalueFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantSumEigenvalues(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicSumEigenvaluesFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicSumEigenvaluesFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantKaplanyan2016Deferred(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(
        specaaFilterKaplanyan2016DeferredFragment(a2.x, p.normalWS, p.tangentWS, p.bitangentWS, p.normalWS, fragCoord, SPECAA_SIGMA2_I3D2019, KAPPA),
        specaaFilterKaplanyan2016DeferredFragment(a2.y, p.normalWS, p.tangentWS, p.bitangentWS, p.normalWS, fragCoord, SPECAA_SIGMA2_I3D2019, KAPPA)));
}

// Shipped forward (half-vector) filters: they need the tangent frame.
mat2 variantKaplanyan2016Forward(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterKaplanyan2016Fragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
mat2 variantAxisAligned(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterAxisAlignedFragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
mat2 variantAnisotropicPractical(SurfacePoint p, vec2 fragCoord)
{
    return specaaFilterAnisotropicFragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), SIGMA2);
}
// The stable (JCGT 2021) forms: the kernel added in projected space, A' = P (I + P)^-1.
mat2 variantAnisotropicStable(SurfacePoint p, vec2 fragCoord)
{
    return specaaFilterAnisotropicStableFragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), SIGMA2);
}
mat2 variantAxisAlignedStable(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterAxisAlignedStableFragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
// The I3D 2019 slides' comparison: the non-axis-aligned filter fed slope-space instead of projected
// derivatives (the shipped core function; only its input differs).
mat2 variantAnisotropicSlope(SurfacePoint p, vec2 fragCoord)
{
    vec2 slope = specaaSlopeHalfvector(tradeHalfvectorTS(p));
    return specaaFilterAnisotropic(tradeMaterialAlpha2XY(p), dFdxFine(slope), dFdyFine(slope), SIGMA2);
}

// Comparison, what stands in the way of the quad's differences: the shipped core isotropic filter
// fed the exact change of the scene's normal per pixel (central differences of +-1/64 pixel of the
// analytic surface, no quad), as a renderer with exact derivatives would. Not a shader an engine
// can run as it is: it finds the surface at four more points.
#if SCENE_SHAPE != 2
mat2 variantIsotropicExactDerivatives(SurfacePoint p, vec2 fragCoord)
{
    const float h = 1.0 / 64.0;
    vec3 dndx = (tradeSurfaceAt(p.pixelXY + vec2(h, 0.0), p.resolution).normalWS - tradeSurfaceAt(p.pixelXY - vec2(h, 0.0), p.resolution).normalWS) / (2.0 * h);
    vec3 dndy = (tradeSurfaceAt(p.pixelXY + vec2(0.0, h), p.resolution).normalWS - tradeSurfaceAt(p.pixelXY - vec2(0.0, h), p.resolution).normalWS) / (2.0 * h);
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropic(a2.x, dndx, dndy, SPECAA_SIGMA2_JCGT2021, KAPPA),
                              specaaFilterIsotropic(a2.y, dndx, dndy, SPECAA_SIGMA2_JCGT2021, KAPPA)));
}
#endif

// Calibration (specaa trade --calibrate): the isotropic kernel with its sigma2 at
// TRADE_CALIBRATION_SIGMA2_SCALE times the scene's pixel filter and kappa TRADE_CALIBRATION_KAPPA.
#ifdef TRADE_CALIBRATION_SIGMA2_SCALE
mat2 variantIsotropicCalibrated(SurfacePoint p, vec2 fragCoord)
{
    const float sigma2 = TRADE_CALIBRATION_SIGMA2_SCALE * SIGMA2;
    vec2 a2 = tradeMaterialAlpha2XY(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicFragment(a2.x, p.normalWS, sigma2, TRADE_CALIBRATION_KAPPA),
                              specaaFilterIsotropicFragment(a2.y, p.normalWS, sigma2, TRADE_CALIBRATION_KAPPA)));
}
#endif

// Normal maps: the map's own variance, from the length of the filtered average normal (vMF) or
// from LEAN's moments (specaaNormalMapVarianceAlpha2, specaaNormalMapCovarianceAlpha2), with or
// without the geometric kernel; and the roughness mips with that variance baked in.
float tradeMapLength(SurfacePoint p) { return length(p.map.normalAndCross.xyz); }

// The LEAN term in the shading frame: the moments are in the map's (u, v) frame and the shading
// tangent is turned by frameAngle from +u, so the matrix is R^T M R with R's columns the shading
// tangent and bitangent in (u, v). Where the map's v runs against the right-handed bitangent
// (bitangentSign -1, a mirrored UV layout) the cross moment changes sign.
mat2 tradeLeanAlpha2(SurfacePoint p)
{
    vec4 slopes = p.map.meanSlopeAndSquares;
    mat2 mapAlpha2 = specaaNormalMapCovarianceAlpha2(slopes.xy * vec2(1.0, p.bitangentSign), vec3(slopes.z, p.bitangentSign * p.map.normalAndCross.w, slopes.w));
    float c = cos(p.frameAngle), s = sin(p.frameAngle);
    mat2 turn = mat2(c, s, -s, c);
    return transpose(turn) * mapAlpha2 * turn;
}

mat2 variantMapVariance(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p) + specaaNormalMapVarianceAlpha2(tradeMapLength(p));
    return tradeDiagonal(clamp(a2, 0.0, 1.0));
}
mat2 variantMapAndGeometric(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY(p);
    float r = tradeMapLength(p);
    return tradeDiagonal(vec2(specaaFilterIsotropicNormalMappedFragment(a2.x, p.normalWS, r, SPECAA_SIGMA2_JCGT2021, KAPPA),
                              specaaFilterIsotropicNormalMappedFragment(a2.y, p.normalWS, r, SPECAA_SIGMA2_JCGT2021, KAPPA)));
}
mat2 variantLeanAnisotropic(SurfacePoint p, vec2 fragCoord)
{
    return specaaFilterAnisotropicNormalMappedFragment(tradeMaterialAlpha2XY(p), tradeHalfvectorTS(p), tradeLeanAlpha2(p), SIGMA2);
}

// Engines keep one roughness and an anisotropy, alphaT = alpha (1 + a), alphaB = alpha (1 - a)
// (Filament's and Unity HDRP's split), and filter the one alpha before splitting it. These give
// that alpha2 for the material and split a filtered one.
float tradeEngineAlpha2(SurfacePoint p)
{
    if (MATERIAL_HAS_ROUGHNESS_MAP[p.material] != 0.0) return tradeMaterialAlpha2XY(p).x;
    float alpha = 0.5 * (MATERIAL_ALPHA_X[p.material] + MATERIAL_ALPHA_Y[p.material]);
    return alpha * alpha;
}
mat2 tradeEngineSplit(SurfacePoint p, float filteredAlpha2)
{
    float alphaX = MATERIAL_ALPHA_X[p.material], alphaY = MATERIAL_ALPHA_Y[p.material];
    float anisotropy = (alphaX - alphaY) / (alphaX + alphaY);
    float alpha = sqrt(filteredAlpha2);
    vec2 split = alpha * vec2(1.0 + anisotropy, 1.0 - anisotropy);
    return tradeDiagonal(split * split);
}
// The baked roughness mips (perceptual, p.map.roughness.y; alpha2 of the engine's one alpha plus
// the map's vMF term, per mip), split in the engines' order.
float tradeBakedAlpha2(SurfacePoint p)
{
    float alpha = p.map.roughness.y * p.map.roughness.y;
    return MATERIAL_HAS_NORMAL_MAP[p.material] != 0.0 ? alpha * alpha : tradeEngineAlpha2(p);
}
mat2 variantBakedRoughness(SurfacePoint p, vec2 fragCoord) { return tradeEngineSplit(p, tradeBakedAlpha2(p)); }

// Peers (peers.glsl): one alpha filtered, then split, with the normal each engine differentiates:
// the interpolated vertex normal (Unity HDRP, Filament, Unreal 5) or the normal-mapped one
// (Godot 4, O3DE).
mat2 variantPeerUnityHdrp(SurfacePoint p, vec2 fragCoord)
{
    return tradeEngineSplit(p, peerUnityHdrp(tradeEngineAlpha2(p), p.vertexNormalWS, tradeMapLength(p)));
}
mat2 variantPeerFilament(SurfacePoint p, vec2 fragCoord)
{
    return tradeEngineSplit(p, peerFilament(peerFilamentPrefilteredAlpha2(tradeEngineAlpha2(p), tradeMapLength(p)), p.vertexNormalWS));
}
mat2 variantPeerGodot4(SurfacePoint p, vec2 fragCoord) { return tradeEngineSplit(p, peerGodot4(tradeEngineAlpha2(p), p.normalWS)); }
mat2 variantPeerO3de(SurfacePoint p, vec2 fragCoord) { return tradeEngineSplit(p, peerO3de(tradeEngineAlpha2(p), p.normalWS)); }
mat2 variantPeerUnreal(SurfacePoint p, vec2 fragCoord) { return tradeEngineSplit(p, peerUnreal(tradeEngineAlpha2(p), p.vertexNormalWS)); }

// The benchmark's fp16 twins (specaa bench, with SPECAA_ENABLE_FLOAT16): the core filters in
// float16_t fed fp32 derivatives converted, as the header's fragment notes advise; the widened
// alpha2 returns to fp32 for shading.
#ifdef SPECAA_ENABLE_FLOAT16
mat2 variantIsotropicJcgtHalf(SurfacePoint p, vec2 fragCoord)
{
    f16vec2 a2 = f16vec2(tradeMaterialAlpha2XY(p));
    f16vec3 dndx = f16vec3(dFdxFine(p.normalWS)), dndy = f16vec3(dFdyFine(p.normalWS));
    const float16_t sigma2 = float16_t(SPECAA_SIGMA2_JCGT2021), kappa = float16_t(KAPPA);
    return tradeDiagonal(vec2(specaaFilterIsotropic(a2.x, dndx, dndy, sigma2, kappa), specaaFilterIsotropic(a2.y, dndx, dndy, sigma2, kappa)));
}
mat2 variantAnisotropicPracticalHalf(SurfacePoint p, vec2 fragCoord)
{
    vec2 halfvector2D = specaaProjectedHalfvector(tradeHalfvectorTS(p));
    return mat2(specaaFilterAnisotropic(f16vec2(tradeMaterialAlpha2XY(p)), f16vec2(dFdxFine(halfvector2D)), f16vec2(dFdyFine(halfvector2D)),
                                        float16_t(SIGMA2)));
}
#endif

#endif // TRADE_VARIANTS_GLSL
