#version 450
// specaa conform, the fragment-form pass (harness/conform/fragment_check.cpp): every fragment form
// called with hardware derivatives over an analytic surface, each pixel's inputs and results stored.
//
// The surface: a height field z = A sin(kx x) sin(ky y) over pixel coordinates, seen from above, lit
// from a fixed direction, so that curvature varies in strength and orientation across the image.
//
// The pass defines the upper-case constants after the #version line (withConstants in
// harness/conform/form_pass.hpp), and a zero macro per skipped form. The values array's marker is
// replaced by the stored values in the order of fragment_check.cpp's value list, which the model
// reads too.
#extension GL_GOOGLE_include_directive : require
#include "specaa_fragment.glsl"
layout(std430, set = 0, binding = 0) writeonly buffer SpecaaPixels { float specaaPixels[]; };
void main()
{
    vec2 fragCoord = gl_FragCoord.xy;
    const vec2 frequency = vec2(0.29, 0.19);
    const float amplitude = 2.5;
    vec2 phase = fragCoord * frequency;
    vec2 slope = amplitude * frequency * vec2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    vec3 normalWS = normalize(vec3(-slope, 1.0));
    vec3 tangentWS = normalize(vec3(1.0, 0.0, slope.x));
    vec3 bitangentWS = cross(normalWS, tangentWS);
    vec3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3(0.0, 0.0, 1.0), normalize(vec3(0.3, 0.2, 1.0)));
    mat2 anisotropic = specaaFilterAnisotropicFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    vec2 axisAligned = specaaFilterAxisAlignedFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    mat2 anisotropicStable = specaaFilterAnisotropicStableFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    vec2 axisAlignedStable = specaaFilterAxisAlignedStableFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS);
    vec2 kaplanyan = specaaFilterKaplanyan2016Fragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float isotropic = specaaFilterIsotropicFragment(ALPHA2, normalWS);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedFragment(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    mat2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, mat2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    float values[STRIDE] = float[STRIDE](SPECAA_PASS_VALUES);
    uint base = (uint(fragCoord.y) * SIZE + uint(fragCoord.x)) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
