#version 450
// specaa trade: the compute pass, one thread per pixel, shading what trade.frag shades (TRADE_MODE
// and the scene's constants as there; pixel.glsl is the shared pixel). No hardware derivatives:
// every dFdx / dFdy / dFdxFine / dFdyFine of the shared code, the fragment header's included, is
// answered by specaaQuadDeltaX / specaaQuadDeltaY across 2x2 quads of subgroup lanes (the compute
// forms of glsl/specaa_compute.glsl, differences within one surface). Workgroups of 64 lanes are
// 8x8 tiles laid out by specaaQuadTilePixel. Writes TRADE_TARGET_FORMAT (rgba32f read back,
// rgba16f timed, as the fragment pass's targets).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#include "specaa_compute.glsl"

// What this lane shades, for the quad differences: the analytic surface is one surface (its
// material stripes too, as one triangle would be in the fragment pass); background lanes each get
// an ID of their own, so that no difference crosses the silhouette.
uint tradeQuadSurfaceId = 0u;
#define TRADE_BEGIN_SURFACE(p) tradeQuadSurfaceId = (p).hit > 0.0 ? 0u : 0x80000000u | gl_LocalInvocationIndex
#define dFdx(value) specaaQuadDeltaX(value, tradeQuadSurfaceId)
#define dFdy(value) specaaQuadDeltaY(value, tradeQuadSurfaceId)
#define dFdxFine(value) specaaQuadDeltaX(value, tradeQuadSurfaceId)
#define dFdyFine(value) specaaQuadDeltaY(value, tradeQuadSurfaceId)

#include "specaa_fragment.glsl"
#include "scene.glsl"
#include "shading.glsl"
#include "peers.glsl"
#include "variants.glsl"
#include "pixel.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform Frame {
    vec2 pixelOffset; // sub-pixel camera motion, pixels
    vec2 resolution;  // target size, pixels
    uint halfIndex;   // reference: which half of the strata (0 or 1)
} frame;

layout(set = 1, binding = 0, TRADE_TARGET_FORMAT) uniform writeonly image2D target;

void main()
{
    uvec2 pixel = gl_WorkGroupID.xy * 8u + specaaQuadTilePixel(gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID);
    // Lanes past the image's edge shade too (their quads' differences need them) and store nothing.
    vec4 colour = tradePixel(vec2(pixel) + 0.5, frame.pixelOffset, frame.resolution, frame.halfIndex);
    if (all(lessThan(vec2(pixel), frame.resolution))) imageStore(target, ivec2(pixel), colour);
}
