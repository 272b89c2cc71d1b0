// specaa conform, the fragment-form pass in HLSL: fragment_forms.frag's surface and calls (its
// comment says what the pass defines and what the values array's marker stands for).
#include "specaa_fragment.hlsl"
[[vk::binding(0, 0)]] RWStructuredBuffer<float> specaaPixels;
void main(float4 position : SV_Position)
{
    float2 fragCoord = position.xy;
    const float2 frequency = float2(0.29, 0.19);
    const float amplitude = 2.5;
    float2 phase = fragCoord * frequency;
    float2 slope = amplitude * frequency * float2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    float3 normalWS = normalize(float3(-slope, 1.0));
    float3 tangentWS = normalize(float3(1.0, 0.0, slope.x));
    float3 bitangentWS = cross(normalWS, tangentWS);
    float3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, float3(0.0, 0.0, 1.0), normalize(float3(0.3, 0.2, 1.0)));
    float2x2 anisotropic = specaaFilterAnisotropicFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    float2 axisAligned = specaaFilterAxisAlignedFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    float2x2 anisotropicStable = specaaFilterAnisotropicStableFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    float2 axisAlignedStable = specaaFilterAxisAlignedStableFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float2 kaplanyan = specaaFilterKaplanyan2016Fragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float isotropic = specaaFilterIsotropicFragment(ALPHA2, normalWS);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedFragment(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    float2x2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, float2x2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    float values[STRIDE] = {SPECAA_PASS_VALUES};
    uint base = (uint(fragCoord.y) * SIZE + uint(fragCoord.x)) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
