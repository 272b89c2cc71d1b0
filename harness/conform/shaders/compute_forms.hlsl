// specaa conform, the compute-form pass in HLSL: compute_forms.comp's surfaces and calls (its
// comment says what the pass defines and what the values array's marker stands for).
#include "specaa_compute.hlsl"
[[vk::binding(0, 0)]] RWStructuredBuffer<float> specaaPixels;
[numthreads(64, 1, 1)] void main(uint3 group : SV_GroupID, uint tileIndex : SV_GroupIndex)
{
    uint2 pixel = uint2(group.x % TILES_X, group.x / TILES_X) * 8u + specaaQuadTilePixel(tileIndex);
    float2 centre = float2(pixel) + 0.5;
    uint surfaceId;
    if (pixel.y < SIZE / 2u) {
        surfaceId = uint(floor((centre.x * 0.61 + centre.y * 0.37) / 6.0)) + 16u * uint(floor((centre.y * 0.83 - centre.x * 0.29 + 64.0) / 7.0));
    } else {
        uint hash = (pixel.x * 73856093u) ^ (pixel.y * 19349663u);
        surfaceId = (hash >> 13u) % 9u == 0u ? BACKGROUND : 1000u + (hash >> 7u) % 3u;
    }
    const float2 frequency = float2(0.29, 0.19);
    const float amplitude = 2.5;
    float2 phase = centre * frequency;
    float2 tilt = 0.15 * float2(float(surfaceId % 3u) - 1.0, float((surfaceId / 3u) % 3u) - 1.0);
    float2 slope = amplitude * frequency * float2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y)) + tilt;
    float3 normalWS = surfaceId == BACKGROUND ? asfloat(uint3(0x7fc00000u, 0x7fc00000u, 0x7fc00000u)) : normalize(float3(-slope, 1.0));
    float3 tangentWS = normalize(float3(1.0, 0.0, slope.x));
    float3 bitangentWS = cross(normalWS, tangentWS);
    float3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, float3(0.0, 0.0, 1.0), normalize(float3(0.3, 0.2, 1.0)));
    float2x2 anisotropic = specaaFilterAnisotropicCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    float2 axisAligned = specaaFilterAxisAlignedCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2, KAPPA);
    float2x2 anisotropicStable = specaaFilterAnisotropicStableCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    float2 axisAlignedStable = specaaFilterAxisAlignedStableCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float2 kaplanyan = specaaFilterKaplanyan2016Compute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float isotropic = specaaFilterIsotropicCompute(ALPHA2, normalWS, surfaceId);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredCompute(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, surfaceId, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedCompute(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH, surfaceId);
    float2x2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, float2x2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), surfaceId, SIGMA2);
    float3 deltaX = specaaQuadDeltaX(normalWS, surfaceId);
    float3 deltaY = specaaQuadDeltaY(normalWS, surfaceId);
    float values[STRIDE] = {SPECAA_PASS_VALUES};
    uint base = (pixel.y * SIZE + pixel.x) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
