#version 450
// specaa conform, the compute-form pass (harness/conform/quad_check.cpp): every compute form and
// quad helper called with subgroup quad differences, each pixel's inputs and results stored.
//
// The surface: fragment_forms.frag's height field, cut into surfaces. In the top half, slanted
// bands (triangle edges at two angles, meeting in every shape a quad can straddle); in the bottom
// half, a hash of the pixel over three surfaces and the background (every mix of IDs in a quad,
// diagonals included). Each surface tilts the normal its own way, so a difference across two
// surfaces is far from one within a surface. The IDs stay below 2^16 so that they travel exactly
// as floats. One workgroup of 64 lanes per 8x8 tile, laid out by specaaQuadTilePixel.
//
// The pass defines, after the #version line: fragment_forms.frag's constants, TILES_X (tiles per
// row) and BACKGROUND (the background's ID, whose attributes are NaN and must reach no neighbour).
// The values array's marker is replaced by the stored values in quad_check.cpp's value-list order.
#extension GL_GOOGLE_include_directive : require
#include "specaa_compute.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) writeonly buffer SpecaaPixels { float specaaPixels[]; };
void main()
{
    uint tileIndex = gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID;
    uvec2 pixel = uvec2(gl_WorkGroupID.x % TILES_X, gl_WorkGroupID.x / TILES_X) * 8u + specaaQuadTilePixel(tileIndex);
    vec2 centre = vec2(pixel) + 0.5;
    uint surfaceId;
    if (pixel.y < SIZE / 2u) {
        surfaceId = uint(floor((centre.x * 0.61 + centre.y * 0.37) / 6.0)) + 16u * uint(floor((centre.y * 0.83 - centre.x * 0.29 + 64.0) / 7.0));
    } else {
        uint hash = (pixel.x * 73856093u) ^ (pixel.y * 19349663u);
        surfaceId = (hash >> 13u) % 9u == 0u ? BACKGROUND : 1000u + (hash >> 7u) % 3u;
    }
    const vec2 frequency = vec2(0.29, 0.19);
    const float amplitude = 2.5;
    vec2 phase = centre * frequency;
    vec2 tilt = 0.15 * vec2(float(surfaceId % 3u) - 1.0, float((surfaceId / 3u) % 3u) - 1.0);
    vec2 slope = amplitude * frequency * vec2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y)) + tilt;
    vec3 normalWS = surfaceId == BACKGROUND ? vec3(uintBitsToFloat(0x7fc00000u)) : normalize(vec3(-slope, 1.0));
    vec3 tangentWS = normalize(vec3(1.0, 0.0, slope.x));
    vec3 bitangentWS = cross(normalWS, tangentWS);
    vec3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3(0.0, 0.0, 1.0), normalize(vec3(0.3, 0.2, 1.0)));
    mat2 anisotropic = specaaFilterAnisotropicCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    vec2 axisAligned = specaaFilterAxisAlignedCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2, KAPPA);
    mat2 anisotropicStable = specaaFilterAnisotropicStableCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    vec2 axisAlignedStable = specaaFilterAxisAlignedStableCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    vec2 kaplanyan = specaaFilterKaplanyan2016Compute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float isotropic = specaaFilterIsotropicCompute(ALPHA2, normalWS, surfaceId);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredCompute(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, surfaceId, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedCompute(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH, surfaceId);
    mat2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, mat2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), surfaceId, SIGMA2);
    vec3 deltaX = specaaQuadDeltaX(normalWS, surfaceId);
    vec3 deltaY = specaaQuadDeltaY(normalWS, surfaceId);
    float values[STRIDE] = float[STRIDE](SPECAA_PASS_VALUES);
    uint base = (pixel.y * SIZE + pixel.x) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
