#version 450
// specaa trade: one fragment shader for every variant, the supersampling baselines and the
// reference, chosen by TRADE_MODE (the harness #defines it with the scene's constants):
//   0  one shading per pixel with roughness TRADE_VARIANT(p, fragCoord) (hardware derivatives),
//      shaded by TRADE_SHADE (default tradeShade, the matrix GGX); normal maps fetched with the
//      sampler's trilinear (and, where the device has it, anisotropic) filtering; alpha holds the
//      pixel's material index, -1 on the background (the per-material figures' masks)
//   1  TRADE_SUPERSAMPLE^2 unfiltered shadings at the Gaussian pixel filter's quantiles (one per
//      stratum of equal weight, TRADE_SS_OFFSETS), averaged; maps fetched with the pixel's
//      gradients divided by TRADE_SUPERSAMPLE, as at k times the resolution
//   2  the reference: TRADE_STRATA^2 / 2 jittered strata of the Gaussian window (half
//      frame.halfIndex of a checkerboard), each shading the exact normal unfiltered, with the
//      maps' finest level, bilinear
// A mesh scene (SCENE_SHAPE 2, a glTF asset) is rasterised instead (trade_model.vert): modes 1 and 2
// shade one sample per pass and the renderer accumulates the passes (pixel.glsl, tradeMeshPixel).
#extension GL_GOOGLE_include_directive : require
#include "specaa_fragment.glsl"
#include "scene.glsl"
#include "shading.glsl"
#include "peers.glsl"
#include "variants.glsl"
#include "pixel.glsl"

layout(push_constant) uniform Frame {
    vec2 pixelOffset;   // sub-pixel camera motion, pixels
    vec2 resolution;    // render target size, pixels
    uint halfIndex;     // reference: which half of the strata (0 or 1)
} frame;

layout(location = 0) out vec4 outColor;

#if SCENE_SHAPE == 2
// A mesh scene (trade_model.vert): the surface comes interpolated from the vertices.
layout(location = 0) in vec3 inPositionWS;
layout(location = 1) in vec3 inNormalWS;
layout(location = 2) in vec4 inTangentWS;
layout(location = 3) in vec2 inUV;
layout(location = 4) flat in uint inMaterial;

void main()
{
    SurfacePoint p = tradeMeshSurface(inPositionWS, inNormalWS, inTangentWS, inUV, int(inMaterial), gl_FrontFacing, gl_FragCoord.xy + frame.pixelOffset,
                                      frame.resolution);
#if SCENE_COATED
    SurfacePoint coat = tradeMeshSurface(inPositionWS, inNormalWS, inTangentWS, inUV, MATERIAL_COAT_LAYER[inMaterial], gl_FrontFacing,
                                         gl_FragCoord.xy + frame.pixelOffset, frame.resolution);
#else
    SurfacePoint coat = p;
#endif
    outColor = tradeMeshPixel(p, coat, gl_FragCoord.xy);
}
#else
void main() { outColor = tradePixel(gl_FragCoord.xy, frame.pixelOffset, frame.resolution, frame.halfIndex); }
#endif
