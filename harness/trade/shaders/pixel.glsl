// specaa trade: one pixel of every mode (TRADE_MODE, described in trade.frag), shared by the
// fragment pass (trade.frag: hardware derivatives) and the compute pass (trade.comp: the same
// derivative calls answered by quad differences), so that both passes shade the same pixels.
#ifndef TRADE_PIXEL_GLSL
#define TRADE_PIXEL_GLSL 1

#ifndef TRADE_SHADE
#define TRADE_SHADE tradeShade
#endif
// Called with each surface point whose derivatives follow: the compute pass records what the
// lane shades (its quad differences are taken within one surface); nothing in the fragment pass.
#ifndef TRADE_BEGIN_SURFACE
#define TRADE_BEGIN_SURFACE(p)
#endif

#ifndef TRADE_SYNTHETIC_MAP
#define TRADE_SYNTHETIC_MAP 0
#endif
#ifndef TRADE_PER_LIGHT_VARIANT
#define TRADE_PER_LIGHT_VARIANT 0
#endif

// Samples are spread over [-3 sigma, 3 sigma]^2 pixels (the Gaussian beyond that square weighs 0.5%).
float tradeWindowRadius() { return 3.0 * sqrt(SIGMA2); }
float tradePixelFilter(vec2 offset) { return exp(-dot(offset, offset) / (2.0 * SIGMA2)); }

#if TRADE_SYNTHETIC_MAP
// The benchmark's stand-in for a filtered normal-map sample on a scene without maps (specaa bench):
// a smooth function of uv with slope variance s in [0, 0.1] per axis, an average normal of length
// 1 - s and baked roughness to match, so that the map-aware filters run their arithmetic without
// texture fetches. The shading normal is left as it is.
MapSample tradeSyntheticMap(SurfacePoint p)
{
    float s = 0.05 * (1.0 + sin(7.0 * p.mapUV.x) * cos(5.0 * p.mapUV.y));
    float alpha = MATERIAL_ALPHA_X[p.material];
    return MapSample(vec4(0.0, 0.0, 1.0 - s, 0.0), vec4(0.0, 0.0, s, s), vec4(sqrt(alpha), sqrt(sqrt(alpha * alpha + s)), 0.0, 0.0));
}
#endif

#if TRADE_MODE == 0
// Mode 0's radiance at p with roughness TRADE_VARIANT. With TRADE_LIGHT_COUNT lights (the
// forward-shading benchmark, specaa bench) the light is replaced by that many on a cone around
// TRADE_LIGHT_AXIS_WS (unit, TRADE_LIGHT_U_WS and TRADE_LIGHT_V_WS completing its frame), at
// azimuths stepped by a rotation of TRADE_LIGHT_STEP (cos, sin) so that no array is indexed, each
// with an equal share of the scene's irradiance. The variant runs once per pixel, or once per
// light where TRADE_PER_LIGHT_VARIANT is 1 (a half-vector filter: its derivatives are of each
// light's half vector).
vec3 tradeShadeVariant(SurfacePoint p, vec2 fragCoord)
{
#ifndef TRADE_LIGHT_COUNT
    return TRADE_SHADE(p, TRADE_VARIANT(p, fragCoord));
#else
    vec3 sum = vec3(0.0);
#if !TRADE_PER_LIGHT_VARIANT
    mat2 A = TRADE_VARIANT(p, fragCoord);
#endif
    vec2 azimuth = vec2(1.0, 0.0);
    for (int light = 0; light < TRADE_LIGHT_COUNT; ++light) {
        tradeLightDirectionWS = normalize(TRADE_LIGHT_AXIS_WS + azimuth.x * TRADE_LIGHT_U_WS + azimuth.y * TRADE_LIGHT_V_WS);
        azimuth = vec2(azimuth.x * TRADE_LIGHT_STEP.x - azimuth.y * TRADE_LIGHT_STEP.y, azimuth.x * TRADE_LIGHT_STEP.y + azimuth.y * TRADE_LIGHT_STEP.x);
#if TRADE_PER_LIGHT_VARIANT
        mat2 A = TRADE_VARIANT(p, fragCoord);
#endif
        sum += TRADE_SHADE(p, A);
    }
    return sum / float(TRADE_LIGHT_COUNT);
#endif
}
#endif

#if SCENE_SHAPE == 2
#if SCENE_COATED
// The clear-coat layering of glTF's KHR_materials_clearcoat: under a coat of weight w
// (MATERIAL_COAT_FACTOR of the base material), base (1 - w F) + w F coatSpecular, with F Schlick's
// Fresnel at IOR 1.5 (F0 = 0.04) for the coat's shading normal and the view (the extension's
// fresnel_coat). coatSpecular is the coat lobe's radiance, shaded without Fresnel (its material has
// f0 1 and no diffuse term).
vec3 tradeCoated(vec3 baseRadiance, int baseMaterial, SurfacePoint coat, vec3 coatSpecular)
{
    float weight = MATERIAL_COAT_FACTOR[baseMaterial];
    float fresnel = 0.04 + 0.96 * pow(1.0 - clamp(abs(dot(coat.normalWS, coat.viewWS)), 0.0, 1.0), 5.0);
    return baseRadiance * (1.0 - weight * fresnel) + weight * fresnel * coatSpecular;
}
#endif

// A mesh scene's fragment at surface point p, with its coat lobe's surface point coat (the same
// fragment seen by the coat's material, MATERIAL_COAT_LAYER: its own normal map and roughness, the
// vertex normal without one; equal to p and unused in a scene without coats): one shading per pass.
// Mode 0 runs the variant on both lobes, each with its own derivatives. The renderer accumulates
// the supersampling (mode 1) and reference (mode 2) passes, each with the camera moved by one
// sample's offset, and weights them itself; mode 1 fetches maps with the gradients divided by
// TRADE_SUPERSAMPLE (as at k times the resolution), mode 2 at the finest level, bilinear.
vec4 tradeMeshPixel(SurfacePoint p, SurfacePoint coat, vec2 fragCoord)
{
#if TRADE_MODE == 0
#if SCENE_NORMAL_MAPPED
    tradeApplyMap(p, tradeSampleMaps(p.material, p.mapUV, dFdx(p.mapUV), dFdy(p.mapUV)));
#if SCENE_COATED
    tradeApplyMap(coat, tradeSampleMaps(coat.material, coat.mapUV, dFdx(coat.mapUV), dFdy(coat.mapUV)));
#endif
#endif
    vec3 radiance = tradeShadeVariant(p, fragCoord);
#if SCENE_COATED
    radiance = tradeCoated(radiance, p.material, coat, tradeShadeVariant(coat, fragCoord));
#endif
    return vec4(radiance, float(p.material));
#else
#if SCENE_NORMAL_MAPPED
#if TRADE_MODE == 1
    tradeApplyMap(p, tradeSampleMaps(p.material, p.mapUV, dFdx(p.mapUV) / float(TRADE_SUPERSAMPLE), dFdy(p.mapUV) / float(TRADE_SUPERSAMPLE)));
#if SCENE_COATED
    tradeApplyMap(coat, tradeSampleMaps(coat.material, coat.mapUV, dFdx(coat.mapUV) / float(TRADE_SUPERSAMPLE), dFdy(coat.mapUV) / float(TRADE_SUPERSAMPLE)));
#endif
#else
    tradeApplyMap(p, tradeSampleMapsFinest(p.material, p.mapUV));
#if SCENE_COATED
    tradeApplyMap(coat, tradeSampleMapsFinest(coat.material, coat.mapUV));
#endif
#endif
#endif
    vec3 radiance = tradeShade(p, tradeMaterialA(p));
#if SCENE_COATED
    radiance = tradeCoated(radiance, p.material, coat, tradeShade(coat, tradeMaterialA(coat)));
#endif
    return vec4(radiance, 1.0);
#endif
}
#else
// The pixel whose centre is fragCoord (pixels, origin top left), the camera moved by pixelOffset:
// RGB radiance and, per mode, alpha (trade.frag says what it holds).
vec4 tradePixel(vec2 fragCoord, vec2 pixelOffset, vec2 resolution, uint halfIndex)
{
    vec2 pixelXY = fragCoord + pixelOffset;
#if TRADE_MODE == 0
    SurfacePoint p = tradeSurfaceAt(pixelXY, resolution);
    TRADE_BEGIN_SURFACE(p);
#if TRADE_SYNTHETIC_MAP
    p.map = tradeSyntheticMap(p);
#endif
#if SCENE_NORMAL_MAPPED
    tradeApplyMap(p, tradeSampleMaps(p.material, p.mapUV, dFdx(p.mapUV), dFdy(p.mapUV)));
#endif
    return vec4(tradeShadeVariant(p, fragCoord), p.hit > 0.0 ? float(p.material) : -1.0);
#elif TRADE_MODE == 1
    // Each offset is the midpoint, in probability, of one of k equal-weight strata of the
    // Gaussian along an axis: equal weights, and the k x k grid integrates the same filter as the
    // reference (a grid over +-3 sigma would weight its outer samples by exp(-2.25) and leave 2x2
    // at the four corners of a wide box).
    const float offsets[TRADE_SUPERSAMPLE] = TRADE_SS_OFFSETS;
#if SCENE_NORMAL_MAPPED
    SurfacePoint centre = tradeSurfaceAt(pixelXY, resolution);
    TRADE_BEGIN_SURFACE(centre);
    vec2 uvDx = dFdx(centre.mapUV) / float(TRADE_SUPERSAMPLE), uvDy = dFdy(centre.mapUV) / float(TRADE_SUPERSAMPLE);
#endif
    vec3 sum = vec3(0.0);
    for (int j = 0; j < TRADE_SUPERSAMPLE; ++j) {
        for (int i = 0; i < TRADE_SUPERSAMPLE; ++i) {
            SurfacePoint p = tradeSurfaceAt(pixelXY + vec2(offsets[i], offsets[j]), resolution);
#if SCENE_NORMAL_MAPPED
            tradeApplyMap(p, tradeSampleMaps(p.material, p.mapUV, uvDx, uvDy));
#endif
            sum += tradeShade(p, tradeMaterialA(p));
        }
    }
    return vec4(sum / float(TRADE_SUPERSAMPLE * TRADE_SUPERSAMPLE), 1.0);
#else
    vec3 sum = vec3(0.0);
    float weightSum = 0.0;
    uvec2 pixel = uvec2(fragCoord);
    for (int j = 0; j < TRADE_STRATA; ++j) {
        for (int i = (j + int(halfIndex)) & 1; i < TRADE_STRATA; i += 2) {
            uint stratum = uint(j * TRADE_STRATA + i);
            vec2 jitter = vec2(tradeHash01(uvec3(pixel, 2u * stratum)), tradeHash01(uvec3(pixel, 2u * stratum + 1u)));
            vec2 offset = tradeWindowRadius() * ((vec2(i, j) + jitter) * (2.0 / float(TRADE_STRATA)) - 1.0);
            SurfacePoint p = tradeSurfaceAt(pixelXY + offset, resolution);
#if SCENE_NORMAL_MAPPED
            tradeApplyMap(p, tradeSampleMapsFinest(p.material, p.mapUV));
#endif
            float weight = tradePixelFilter(offset);
            sum += weight * tradeShade(p, tradeMaterialA(p));
            weightSum += weight;
        }
    }
    return vec4(sum / weightSum, weightSum);
#endif
}
#endif // SCENE_SHAPE

#endif // TRADE_PIXEL_GLSL
