// specaa trade: the analytic scene (camera ray, surface, exact normal, tangent frame).
// Study code, never part of glsl/ or hlsl/. Scene constants (SCENE_*, CAMERA_*, LIGHT_*, MATERIAL_*)
// are #defined by the harness from the scene file (harness/trade/scene.cpp).
#ifndef TRADE_SCENE_GLSL
#define TRADE_SCENE_GLSL 1

const float kTradePi = 3.14159265358979;

// What a normal-mapped material's textures give at one point (harness/trade/maps.cpp writes them,
// one mip chain each): the filtered, unnormalised average normal in tangent space (xyz) and the
// LEAN cross moment E[bx by] (w); LEAN's mean slopes E[bx], E[by] and E[bx^2], E[by^2]; the
// material's perceptual roughness (x, from its roughness map or its alpha) and that roughness with
// the map's variance baked in per mip (y). Slopes b = n.xy / n.z.
struct MapSample {
    vec4 normalAndCross;
    vec4 meanSlopeAndSquares;
    vec4 roughness;
};

// What shading needs at one sub-pixel position. Misses keep a valid frame (hit = 0) so that the
// filters' derivatives run in uniform control flow on every pixel.
struct SurfacePoint {
    float hit;          // 1 where the ray meets the surface, 0 on the black background
    int material;       // index into the MATERIAL_* arrays (stripes of MATERIAL_STRIPE_WIDTH along u)
    vec3 positionWS;
    vec3 vertexNormalWS; // the surface's own normal, what an engine interpolates from the vertices
    vec3 baseNormalWS;  // with the analytic perturbation: what a normal map is applied on
    vec3 baseTangentWS; // the map's tangent (+u) around baseNormalWS; its bitangent, bitangentSign cross(baseNormalWS, baseTangentWS), is image-up
    float bitangentSign; // 1 on the analytic surfaces; a mesh vertex's tangent w (turned over on back faces)
    vec3 normalWS;      // the shading normal: perturbation and normal map included
    vec3 tangentWS;     // tangent frame around normalWS (Gram-Schmidt of the surface's tangent)
    vec3 bitangentWS;
    vec3 viewWS;        // unit, towards the eye
    vec2 mapUV;         // normal-map texture coordinates (u, v) x tiles, v flipped to the image's rows
    float frameAngle;   // the tangent's turn from +u (tangent.angleDegrees, plus the broken frame's)
    MapSample map;      // the material's map textures here (all 0 but the normal (0, 0, 1) without a map)
    vec2 pixelXY;       // where it was found: tradeSurfaceAt's arguments
    vec2 resolution;
};

// Integer hash (PCG-like) to [0, 1): per-cell tangent angles and the reference's jitter.
uint tradeHash(uint x)
{
    x ^= x >> 16; x *= 0x7feb352dU; x ^= x >> 15; x *= 0x846ca68bU; x ^= x >> 16;
    return x;
}
float tradeHash01(uvec3 key)
{
    return float(tradeHash(key.x ^ tradeHash(key.y ^ tradeHash(key.z))) >> 8) * (1.0 / 16777216.0);
}

// Gradient of the height perturbation h(u, v) over surface coordinates (world units).
//   bumps:  two octaves of sin(f u) sin(f v) (isotropic, high frequency: sparkle)
//   ridges: sin(f v) (one direction: grooves along u)
vec2 tradeHeightGradient(vec2 uv)
{
#if SCENE_PERTURBATION == 1
    const float f = SCENE_FREQUENCY, a = SCENE_AMPLITUDE;
    vec2 p1 = f * uv, p2 = f * vec2(2.13, 1.87) * uv + vec2(1.1, 0.4);
    vec2 g1 = a * f * vec2(cos(p1.x) * sin(p1.y), sin(p1.x) * cos(p1.y));
    vec2 g2 = 0.5 * a * f * vec2(2.13 * cos(p2.x) * sin(p2.y), 1.87 * sin(p2.x) * cos(p2.y));
    return g1 + g2;
#elif SCENE_PERTURBATION == 2
    return vec2(0.0, SCENE_AMPLITUDE * SCENE_FREQUENCY * cos(SCENE_FREQUENCY * uv.y));
#else
    return vec2(0.0);
#endif
}

void tradeFinishFrame(inout SurfacePoint p);

#if SCENE_SHAPE != 2
// The scene at pixel position pixelXY (pixels, origin top left, y down; centres at .5).
SurfacePoint tradeSurfaceAt(vec2 pixelXY, vec2 resolution)
{
    vec2 ndc = 2.0 * pixelXY / resolution - 1.0;
    float tanHalfFov = CAMERA_TAN_HALF_FOV_Y;
    vec3 rayWS = normalize(CAMERA_FORWARD + (ndc.x * tanHalfFov * resolution.x / resolution.y) * CAMERA_RIGHT
                           - (ndc.y * tanHalfFov) * CAMERA_UP);
    SurfacePoint p;
    p.pixelXY = pixelXY;
    p.resolution = resolution;
    p.viewWS = -rayWS;
    vec3 geometricNormalWS, surfaceTangentWS, surfaceBitangentWS;
    vec2 uv;
#if SCENE_SHAPE == 0
    // Plane z = SCENE_HEIGHT, normal +z, (u, v) = (x, y).
    float distance = (SCENE_HEIGHT - CAMERA_POSITION.z) / rayWS.z;
    p.hit = (rayWS.z < 0.0 && distance > 0.0) ? 1.0 : 0.0;
    p.positionWS = CAMERA_POSITION + max(distance, 0.0) * rayWS;
    geometricNormalWS = vec3(0.0, 0.0, 1.0);
    surfaceTangentWS = vec3(1.0, 0.0, 0.0);
    surfaceBitangentWS = vec3(0.0, 1.0, 0.0);
    uv = p.positionWS.xy;
#else
    // Sphere around SCENE_CENTER; u along longitude (east), v along latitude (north), both in
    // world units at the equator; the poles (|z| = 1) are out of contract.
    vec3 offset = CAMERA_POSITION - SCENE_CENTER;
    float b = dot(offset, rayWS);
    float c = dot(offset, offset) - SCENE_RADIUS * SCENE_RADIUS;
    float discriminant = b * b - c;
    p.hit = (discriminant > 0.0 && -b - sqrt(max(discriminant, 0.0)) > 0.0) ? 1.0 : 0.0;
    float distance = -b - sqrt(max(discriminant, 0.0));
    p.positionWS = CAMERA_POSITION + max(distance, 0.0) * rayWS;
    geometricNormalWS = p.hit > 0.0 ? normalize(p.positionWS - SCENE_CENTER) : vec3(0.0, -1.0, 0.0);
    surfaceTangentWS = normalize(cross(vec3(0.0, 0.0, 1.0), geometricNormalWS) + vec3(1e-7, 0.0, 0.0));
    surfaceBitangentWS = cross(geometricNormalWS, surfaceTangentWS);
    uv = SCENE_RADIUS * vec2(atan(geometricNormalWS.y, geometricNormalWS.x), asin(clamp(geometricNormalWS.z, -1.0, 1.0)));
#endif
    vec2 gradient = tradeHeightGradient(uv);
    p.vertexNormalWS = geometricNormalWS;
    p.baseNormalWS = normalize(geometricNormalWS - gradient.x * surfaceTangentWS - gradient.y * surfaceBitangentWS);
    p.baseTangentWS = normalize(surfaceTangentWS - p.baseNormalWS * dot(p.baseNormalWS, surfaceTangentWS));
    p.normalWS = p.baseNormalWS;
    p.bitangentSign = 1.0;
    // Material stripes along u; the modulo keeps negative u in range.
    p.material = int(mod(floor(uv.x / MATERIAL_STRIPE_WIDTH), float(MATERIAL_COUNT)));
    p.mapUV = vec2(uv.x, -uv.y) * MATERIAL_TILES_PER_UNIT[p.material];
    p.map = MapSample(vec4(0.0, 0.0, 1.0, 0.0), vec4(0.0), vec4(0.0));

    // Tangent frame: the surface tangent turned by SCENE_TANGENT_ANGLE, and with a broken frame
    // by a random angle per cell (a discontinuity that frame-based filters see and shading does not).
    float angle = SCENE_TANGENT_ANGLE;
#if SCENE_TANGENT_BROKEN
    uvec2 cell = uvec2(ivec2(floor(uv * SCENE_TANGENT_CELLS)) + ivec2(1 << 20));
    angle += 2.0 * kTradePi * tradeHash01(uvec3(cell, 7u));
#endif
    p.frameAngle = angle;
    tradeFinishFrame(p);
    return p;
}
#else
// A mesh scene's fragment (trade_model.vert's outputs, interpolated): the vertex normal, the map's
// tangent frame from the vertex tangent, the material's UV transform. A back face (a double-sided
// surface seen from behind) turns its normal towards the eye and its bitangent with it.
SurfacePoint tradeMeshSurface(vec3 positionWS, vec3 normalWS, vec4 tangentWS, vec2 uv, int material, bool frontFacing, vec2 pixelXY, vec2 resolution)
{
    SurfacePoint p;
    p.pixelXY = pixelXY;
    p.resolution = resolution;
    p.hit = 1.0;
    p.material = material;
    p.positionWS = positionWS;
    p.viewWS = normalize(CAMERA_POSITION - positionWS);
    float side = frontFacing ? 1.0 : -1.0;
    vec3 n = side * normalize(normalWS);
    p.vertexNormalWS = n;
    p.baseNormalWS = n;
    p.baseTangentWS = normalize(tangentWS.xyz - n * dot(n, tangentWS.xyz));
    p.bitangentSign = side * tangentWS.w;
    p.normalWS = n;
    vec3 uv1 = vec3(uv, 1.0);
    p.mapUV = vec2(dot(MATERIAL_UV_ROW0[material], uv1), dot(MATERIAL_UV_ROW1[material], uv1));
    p.map = MapSample(vec4(0.0, 0.0, 1.0, 0.0), vec4(0.0), vec4(0.0));
    p.frameAngle = 0.0;
    tradeFinishFrame(p);
    return p;
}
#endif

// The tangent frame around p.normalWS: the map's tangent turned by p.frameAngle, Gram-Schmidt.
void tradeFinishFrame(inout SurfacePoint p)
{
    vec3 baseBitangentWS = p.bitangentSign * cross(p.baseNormalWS, p.baseTangentWS);
    vec3 tangentGuessWS = cos(p.frameAngle) * p.baseTangentWS + sin(p.frameAngle) * baseBitangentWS;
    p.tangentWS = normalize(tangentGuessWS - p.normalWS * dot(p.normalWS, tangentGuessWS));
    p.bitangentWS = cross(p.normalWS, p.tangentWS);
}

// Applies a material's map sample: the shading normal becomes the normalised average normal in
// the frame (baseTangent, baseBitangent, baseNormal), and the frame follows it.
void tradeApplyMap(inout SurfacePoint p, MapSample map)
{
    p.map = map;
    if (MATERIAL_HAS_NORMAL_MAP[p.material] == 0.0) return;
    vec3 normalTS = normalize(map.normalAndCross.xyz);
    vec3 baseBitangentWS = p.bitangentSign * cross(p.baseNormalWS, p.baseTangentWS);
    p.normalWS = normalize(normalTS.x * p.baseTangentWS + normalTS.y * baseBitangentWS + normalTS.z * p.baseNormalWS);
    tradeFinishFrame(p);
}

#if SCENE_NORMAL_MAPPED
// Three textures per map slot: normal and cross moment, slopes and squares, roughness (MapSample).
// The analytic scenes have a slot per material; a mesh scene's materials share slots
// (MATERIAL_MAP_SLOT, -1 for a material without maps).
#if SCENE_SHAPE == 2
#define TRADE_MAP_SLOT(material) MATERIAL_MAP_SLOT[material]
#else
#define TRADE_MAP_SLOT_COUNT MATERIAL_COUNT
#define TRADE_MAP_SLOT(material) (material)
#endif
layout(set = 0, binding = 0) uniform sampler2D tradeMaps[3 * TRADE_MAP_SLOT_COUNT];

// One material's maps at uv with explicit gradients (texels per pixel from uv's differences), so
// that the fetch may sit in non-uniform control flow. The loop index is dynamically uniform, as a
// sampler array index must be; the material need not be.
MapSample tradeSampleMaps(int material, vec2 uv, vec2 uvDx, vec2 uvDy)
{
    vec4 fetched[3] = vec4[3](vec4(0.0, 0.0, 1.0, 0.0), vec4(0.0), vec4(0.0));
    int slot = TRADE_MAP_SLOT(material);
    for (int m = 0; m < TRADE_MAP_SLOT_COUNT; ++m) {
        if (m == slot) {
            fetched[0] = textureGrad(tradeMaps[3 * m], uv, uvDx, uvDy);
            fetched[1] = textureGrad(tradeMaps[3 * m + 1], uv, uvDx, uvDy);
            fetched[2] = textureGrad(tradeMaps[3 * m + 2], uv, uvDx, uvDy);
        }
    }
    return MapSample(fetched[0], fetched[1], fetched[2]);
}
// The reference's fetch: mip 0, bilinear (the sampler's magnification filter).
MapSample tradeSampleMapsFinest(int material, vec2 uv)
{
    vec4 fetched[3] = vec4[3](vec4(0.0, 0.0, 1.0, 0.0), vec4(0.0), vec4(0.0));
    int slot = TRADE_MAP_SLOT(material);
    for (int m = 0; m < TRADE_MAP_SLOT_COUNT; ++m) {
        if (m == slot) {
            fetched[0] = textureLod(tradeMaps[3 * m], uv, 0.0);
            fetched[1] = textureLod(tradeMaps[3 * m + 1], uv, 0.0);
            fetched[2] = textureLod(tradeMaps[3 * m + 2], uv, 0.0);
        }
    }
    return MapSample(fetched[0], fetched[1], fetched[2]);
}
#endif

#endif // TRADE_SCENE_GLSL
