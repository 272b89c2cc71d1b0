#version 450
// specaa trade: one fragment shader for every variant, the supersampling baselines and the
// reference, chosen by TRADE_MODE (the harness #defines it with the scene's constants):
//   0  one shading per pixel with roughness TRADE_VARIANT(p, fragCoord) (hardware derivatives),
//      shaded by TRADE_SHADE (default tradeShade, the matrix GGX)
//   1  TRADE_SUPERSAMPLE^2 unfiltered shadings on a grid, weighted by the Gaussian pixel filter
//   2  the reference: TRADE_STRATA^2 / 2 jittered strata of the Gaussian window (half
//      frame.halfIndex of a checkerboard), each shading the exact normal unfiltered
#extension GL_GOOGLE_include_directive : require
#include "specaa_fragment.glsl"
#include "scene.glsl"
#include "shading.glsl"
#include "peers.glsl"
#include "variants.glsl"

#ifndef TRADE_SHADE
#define TRADE_SHADE tradeShade
#endif

layout(push_constant) uniform Frame {
    vec2 pixelOffset; // sub-pixel camera motion, pixels
    vec2 resolution;  // render target size, pixels
    uint halfIndex;   // reference: which half of the strata (0 or 1)
} frame;

layout(location = 0) out vec4 outColor;

// Samples are spread over [-3 sigma, 3 sigma]^2 pixels (the Gaussian beyond that square weighs 0.5%).
float tradeWindowRadius() { return 3.0 * sqrt(SIGMA2); }
float tradePixelFilter(vec2 offset) { return exp(-dot(offset, offset) / (2.0 * SIGMA2)); }

void main()
{
    vec2 pixelXY = gl_FragCoord.xy + frame.pixelOffset;
#if TRADE_MODE == 0
    SurfacePoint p = tradeSurfaceAt(pixelXY, frame.resolution);
    outColor = vec4(TRADE_SHADE(p, TRADE_VARIANT(p, gl_FragCoord.xy)), 1.0);
#elif TRADE_MODE == 1
    vec3 sum = vec3(0.0);
    float weightSum = 0.0;
    for (int j = 0; j < TRADE_SUPERSAMPLE; ++j) {
        for (int i = 0; i < TRADE_SUPERSAMPLE; ++i) {
            vec2 offset = tradeWindowRadius() * ((vec2(i, j) + 0.5) * (2.0 / float(TRADE_SUPERSAMPLE)) - 1.0);
            SurfacePoint p = tradeSurfaceAt(pixelXY + offset, frame.resolution);
            float weight = tradePixelFilter(offset);
            sum += weight * tradeShade(p, tradeMaterialA());
            weightSum += weight;
        }
    }
    outColor = vec4(sum / weightSum, 1.0);
#else
    vec3 sum = vec3(0.0);
    float weightSum = 0.0;
    uvec2 pixel = uvec2(gl_FragCoord.xy);
    for (int j = 0; j < TRADE_STRATA; ++j) {
        for (int i = (j + int(frame.halfIndex)) & 1; i < TRADE_STRATA; i += 2) {
            uint stratum = uint(j * TRADE_STRATA + i);
            vec2 jitter = vec2(tradeHash01(uvec3(pixel, 2u * stratum)), tradeHash01(uvec3(pixel, 2u * stratum + 1u)));
            vec2 offset = tradeWindowRadius() * ((vec2(i, j) + jitter) * (2.0 / float(TRADE_STRATA)) - 1.0);
            SurfacePoint p = tradeSurfaceAt(pixelXY + offset, frame.resolution);
            float weight = tradePixelFilter(offset);
            sum += weight * tradeShade(p, tradeMaterialA());
            weightSum += weight;
        }
    }
    outColor = vec4(sum / weightSum, weightSum);
#endif
}
