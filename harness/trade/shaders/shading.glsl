// specaa trade: one directional light, a GGX specular lobe with a general 2x2 slope-space
// roughness matrix, Schlick Fresnel and an optional Lambert term. Study code.
#ifndef TRADE_SHADING_GLSL
#define TRADE_SHADING_GLSL 1

// STUDY-LOCAL matrix GGX (MATH.md, "GGX with a general 2x2 roughness matrix"). To be replaced by
// the header's specaaGgx... functions once issue 7 is merged; until then it is the only copy.
// A: symmetric positive definite slope-space roughness matrix in the tangent frame
// (diag(alphaX^2, alphaY^2) is ordinary anisotropic GGX). m, w: unit tangent-space vectors.
float tradeGgxD(mat2 A, vec3 mTS)
{
    float det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    float quadratic = (mTS.x * mTS.x * A[1][1] - 2.0 * mTS.x * mTS.y * A[0][1] + mTS.y * mTS.y * A[0][0]) / det;
    float denominator = quadratic + mTS.z * mTS.z;
    return mTS.z > 0.0 ? 1.0 / (kTradePi * sqrt(det) * denominator * denominator) : 0.0;
}
float tradeGgxLambda(mat2 A, vec3 wTS)
{
    vec2 w = wTS.xy;
    float projected = dot(w, A * w) / (wTS.z * wTS.z);
    return 0.5 * (sqrt(1.0 + projected) - 1.0);
}

// Outgoing radiance towards the eye for roughness matrix A; 0 on the background and where the
// shading normal faces away from the eye or the light.
vec3 tradeShade(SurfacePoint p, mat2 A)
{
    vec3 lightWS = normalize(LIGHT_DIRECTION);
    mat3 toTangent = transpose(mat3(p.tangentWS, p.bitangentWS, p.normalWS));
    vec3 viewTS = toTangent * p.viewWS;
    vec3 lightTS = toTangent * lightWS;
    vec3 halfTS = normalize(viewTS + lightTS);
    float fresnel = MATERIAL_F0 + (1.0 - MATERIAL_F0) * pow(1.0 - clamp(dot(viewTS, halfTS), 0.0, 1.0), 5.0);
    float visible = (viewTS.z > 0.0 && lightTS.z > 0.0) ? p.hit : 0.0;
    float g2 = 1.0 / (1.0 + tradeGgxLambda(A, viewTS) + tradeGgxLambda(A, lightTS));
    // f n.l E with f = D G F / (4 n.v n.l): the n.l cancels.
    float specular = tradeGgxD(A, halfTS) * g2 * fresnel / (4.0 * max(viewTS.z, 1e-6));
    float diffuse = MATERIAL_DIFFUSE / kTradePi * max(lightTS.z, 0.0);
    return visible * (specular + diffuse) * LIGHT_IRRADIANCE;
}

// The material's own (unfiltered) roughness matrix.
mat2 tradeMaterialA()
{
    return mat2(MATERIAL_ALPHA_X * MATERIAL_ALPHA_X, 0.0, 0.0, MATERIAL_ALPHA_Y * MATERIAL_ALPHA_Y);
}

#endif // TRADE_SHADING_GLSL
