// specaa trade: one directional light, a GGX specular lobe with a general 2x2 slope-space
// roughness matrix (the header's specaaGgxMatrixSpecular), Schlick Fresnel and an optional
// Lambert term. Study code.
#ifndef TRADE_SHADING_GLSL
#define TRADE_SHADING_GLSL 1

// The light being shaded (towards the light, unit): the scene's one light, or in the
// forward-shading benchmark each of its lights in turn (pixel.glsl, tradeShadeVariant).
vec3 tradeLightDirectionWS = normalize(LIGHT_DIRECTION);

// Outgoing radiance towards the eye for roughness matrix A; 0 on the background and where the
// shading normal faces away from the eye or the light.
vec3 tradeShade(SurfacePoint p, mat2 A)
{
    vec3 lightWS = tradeLightDirectionWS;
    mat3 toTangent = transpose(mat3(p.tangentWS, p.bitangentWS, p.normalWS));
    vec3 viewTS = toTangent * p.viewWS;
    vec3 lightTS = toTangent * lightWS;
    vec3 halfTS = normalize(viewTS + lightTS);
    float f0 = MATERIAL_F0[p.material];
    float fresnel = f0 + (1.0 - f0) * pow(1.0 - clamp(dot(viewTS, halfTS), 0.0, 1.0), 5.0);
    float visible = (viewTS.z > 0.0 && lightTS.z > 0.0) ? p.hit : 0.0;
    // The header's matrix GGX: f = D G2 / (4 n.v n.l), times Fresnel and n.l E.
    float specular = specaaGgxMatrixSpecular(A, viewTS, lightTS) * fresnel * max(lightTS.z, 0.0);
    float diffuse = MATERIAL_DIFFUSE[p.material] / kTradePi * max(lightTS.z, 0.0);
    return visible * (specular + diffuse) * LIGHT_IRRADIANCE;
}

// As tradeShade, through an engine's axis-aligned GGX: A is split into eigenvalues along a frame
// turned by theta (specaaEigenSplitAlpha2), and the pixel is shaded with the diagonal matrix in
// that frame. Equal to tradeShade up to rounding; it measures what the split costs.
vec3 tradeShadeEigenSplit(SurfacePoint p, mat2 A)
{
    vec4 split = specaaEigenSplitAlpha2(A);
    SurfacePoint turned = p;
    turned.tangentWS = specaaRotatedTangent(p.tangentWS, p.bitangentWS, split.zw);
    turned.bitangentWS = specaaRotatedBitangent(p.tangentWS, p.bitangentWS, split.zw);
    return tradeShade(turned, mat2(split.x, 0.0, 0.0, split.y));
}

// The material's own alpha2 along the tangent and the bitangent: from its roughness map where it
// has one (perceptual roughness r, alpha = r^2, as fetched: filtered with the map at the pixel,
// mip 0 in the reference), else from its alphaX, alphaY.
vec2 tradeMaterialAlpha2XY(SurfacePoint p)
{
    if (MATERIAL_HAS_ROUGHNESS_MAP[p.material] != 0.0) {
        float alpha = p.map.roughness.x * p.map.roughness.x;
        return vec2(alpha * alpha);
    }
    float alphaX = MATERIAL_ALPHA_X[p.material], alphaY = MATERIAL_ALPHA_Y[p.material];
    return vec2(alphaX * alphaX, alphaY * alphaY);
}

// The material's own (unfiltered) roughness matrix.
mat2 tradeMaterialA(SurfacePoint p)
{
    vec2 alpha2XY = tradeMaterialAlpha2XY(p);
    return mat2(alpha2XY.x, 0.0, 0.0, alpha2XY.y);
}

#endif // TRADE_SHADING_GLSL
