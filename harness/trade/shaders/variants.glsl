// specaa trade: one function per variant, each returning the slope-space roughness matrix A that
// the pixel is shaded with. Selected by the harness's variant table (harness/trade/variants.cpp),
// which names the function; adding a variant is one row there and one function here.
// SIGMA2 and KAPPA are the scene's pixel filter (the reference's) and the clamp. The four isotropic
// kernels of the I3D 2019 slides (average, max and sum of eigenvalues, Kaplanyan 2016 deferred) are
// compared at the slides' sigma2 = 0.25, as the slides compare them; the average one also at 1/(2 pi).
#ifndef TRADE_VARIANTS_GLSL
#define TRADE_VARIANTS_GLSL 1

mat2 tradeDiagonal(vec2 alpha2XY) { return mat2(alpha2XY.x, 0.0, 0.0, alpha2XY.y); }
vec2 tradeMaterialAlpha2XY() { return vec2(MATERIAL_ALPHA_X * MATERIAL_ALPHA_X, MATERIAL_ALPHA_Y * MATERIAL_ALPHA_Y); }
vec3 tradeHalfvectorTS(SurfacePoint p)
{
    return specaaHalfvectorTS(p.tangentWS, p.bitangentWS, p.normalWS, p.viewWS, normalize(LIGHT_DIRECTION));
}

mat2 variantNone(SurfacePoint p, vec2 fragCoord) { return tradeMaterialA(); }

// Shipped isotropic kernels: one alpha2 per axis (an anisotropic material widens both).
mat2 variantIsotropicJcgt(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(specaaFilterIsotropicFragment(a2.x, p.normalWS, SPECAA_SIGMA2_JCGT2021, KAPPA),
                              specaaFilterIsotropicFragment(a2.y, p.normalWS, SPECAA_SIGMA2_JCGT2021, KAPPA)));
}
mat2 variantIsotropicI3d(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(specaaFilterIsotropicFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantMaxEigenvalue(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(specaaFilterIsotropicMaxEigenvalueFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicMaxEigenvalueFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantSumEigenvalues(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(specaaFilterIsotropicSumEigenvaluesFragment(a2.x, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA),
                              specaaFilterIsotropicSumEigenvaluesFragment(a2.y, p.normalWS, SPECAA_SIGMA2_I3D2019, KAPPA)));
}
mat2 variantKaplanyan2016Deferred(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(
        specaaFilterKaplanyan2016DeferredFragment(a2.x, p.normalWS, p.tangentWS, p.bitangentWS, p.normalWS, fragCoord, SPECAA_SIGMA2_I3D2019, KAPPA),
        specaaFilterKaplanyan2016DeferredFragment(a2.y, p.normalWS, p.tangentWS, p.bitangentWS, p.normalWS, fragCoord, SPECAA_SIGMA2_I3D2019, KAPPA)));
}

// Shipped forward (half-vector) filters: they need the tangent frame.
mat2 variantKaplanyan2016Forward(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterKaplanyan2016Fragment(tradeMaterialAlpha2XY(), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
mat2 variantAxisAligned(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterAxisAlignedFragment(tradeMaterialAlpha2XY(), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
mat2 variantAnisotropicPractical(SurfacePoint p, vec2 fragCoord)
{
    return specaaFilterAnisotropicFragment(tradeMaterialAlpha2XY(), tradeHalfvectorTS(p), SIGMA2);
}
// The stable (JCGT 2021) forms: the kernel added in projected space, A' = P (I + P)^-1.
mat2 variantAnisotropicStable(SurfacePoint p, vec2 fragCoord)
{
    return specaaFilterAnisotropicStableFragment(tradeMaterialAlpha2XY(), tradeHalfvectorTS(p), SIGMA2);
}
mat2 variantAxisAlignedStable(SurfacePoint p, vec2 fragCoord)
{
    return tradeDiagonal(specaaFilterAxisAlignedStableFragment(tradeMaterialAlpha2XY(), tradeHalfvectorTS(p), SIGMA2, KAPPA));
}
// The I3D 2019 slides' comparison: the non-axis-aligned filter fed slope-space instead of projected
// derivatives (the shipped core function; only its input differs).
mat2 variantAnisotropicSlope(SurfacePoint p, vec2 fragCoord)
{
    vec2 slope = specaaSlopeHalfvector(tradeHalfvectorTS(p));
    return specaaFilterAnisotropic(tradeMaterialAlpha2XY(), dFdxFine(slope), dFdyFine(slope), SIGMA2);
}

// Peers (peers.glsl), per axis.
mat2 variantPeerUnityHdrp(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(peerUnityHdrp(a2.x, p.normalWS), peerUnityHdrp(a2.y, p.normalWS)));
}
mat2 variantPeerFilament(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(peerFilament(a2.x, p.normalWS), peerFilament(a2.y, p.normalWS)));
}
mat2 variantPeerGodot4(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(peerGodot4(a2.x, p.normalWS), peerGodot4(a2.y, p.normalWS)));
}
mat2 variantPeerO3de(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(peerO3de(a2.x, p.normalWS), peerO3de(a2.y, p.normalWS)));
}
mat2 variantPeerUnreal(SurfacePoint p, vec2 fragCoord)
{
    vec2 a2 = tradeMaterialAlpha2XY();
    return tradeDiagonal(vec2(peerUnreal(a2.x, p.normalWS), peerUnreal(a2.y, p.normalWS)));
}

#endif // TRADE_VARIANTS_GLSL
