// specaa trade: the formulas engines ship, written from their published descriptions
// (/work/shared/design/MATH.md, "Peer formulas"). PEERS, labelled as such in every report;
// never part of the shipped headers. Each takes one axis' alpha2 and the world-space shading
// normal, and returns that axis' widened alpha2 (an anisotropic material calls it per axis).
#ifndef TRADE_PEERS_GLSL
#define TRADE_PEERS_GLSL 1

float tradeNormalVariance(vec3 normalWS)
{
    vec3 dndx = dFdxFine(normalWS), dndy = dFdyFine(normalWS);
    return dot(dndx, dndx) + dot(dndy, dndy);
}

// Unity HDRP / SRP Core NormalFiltering: screen-space variance 0.1, threshold t = 0.2 applied
// as t^2 to alpha2 (the material stores smoothness; alpha2 is the same quantity).
float peerUnityHdrp(float alpha2, vec3 normalWS)
{
    float variance = 0.1 * tradeNormalVariance(normalWS);
    return clamp(alpha2 + min(2.0 * variance, 0.2 * 0.2), 0.0, 1.0);
}

// Filament: specularAntiAliasingVariance 0.15, threshold 0.2 squared on the CPU to 0.04.
float peerFilament(float alpha2, vec3 normalWS)
{
    float variance = 0.15 * tradeNormalVariance(normalWS);
    return clamp(alpha2 + min(2.0 * variance, 0.04), 0.0, 1.0);
}

// Godot 4 roughness limiter: amount 0.25, limit 0.18, kernel added to alpha (= r^2), not alpha2:
// r' = sqrt(alpha + k), so alpha' = alpha + k.
float peerGodot4(float alpha2, vec3 normalWS)
{
    float kernel = min(2.0 * 0.25 * tradeNormalVariance(normalWS), 0.18);
    float alpha = clamp(sqrt(alpha2) + kernel, 0.0, 1.0);
    return alpha * alpha;
}

// O3DE: the I3D 2019 isotropic kernel with 2 x 0.25 and kappa = 0.18 on alpha2.
float peerO3de(float alpha2, vec3 normalWS)
{
    return clamp(alpha2 + min(2.0 * 0.25 * tradeNormalVariance(normalWS), 0.18), 0.0, 1.0);
}

// Unreal NormalCurvatureToRoughness (another heuristic, not NDF filtering; defaults as in MATH.md,
// marked "verify" there): r' = max(r, saturate(scale * max(|ddx n|^2, |ddy n|^2)^e + bias)) with
// scale 1, bias 0, e = 1/3, on perceptual roughness r = sqrt(alpha).
float peerUnreal(float alpha2, vec3 normalWS)
{
    vec3 dndx = dFdxFine(normalWS), dndy = dFdyFine(normalWS);
    float curvature = pow(max(dot(dndx, dndx), dot(dndy, dndy)), 1.0 / 3.0);
    float roughness = max(sqrt(sqrt(alpha2)), clamp(curvature, 0.0, 1.0));
    float alpha = roughness * roughness;
    return alpha * alpha;
}

#endif // TRADE_PEERS_GLSL
