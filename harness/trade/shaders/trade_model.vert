#version 450
// specaa trade: a mesh scene's vertices (harness/trade/model.cpp: a glTF asset, already in world
// space) through the scene's pinhole camera, the CAMERA_* constants the analytic scenes' rays use,
// with the camera moved by the frame's sub-pixel offset as tradeSurfaceAt moves its rays: the
// pixel at fragCoord shows what the unmoved camera sees at fragCoord + pixelOffset.
layout(location = 0) in vec3 positionWS;
layout(location = 1) in vec3 normalWS;
layout(location = 2) in vec4 tangentWS;
layout(location = 3) in vec2 uv;
layout(location = 4) in uint material;

layout(push_constant) uniform Frame {
    vec2 pixelOffset;   // pixels
    vec2 resolution;    // pixels
    uint halfIndex;
} frame;

layout(location = 0) out vec3 outPositionWS;
layout(location = 1) out vec3 outNormalWS;
layout(location = 2) out vec4 outTangentWS;
layout(location = 3) out vec2 outUV;
layout(location = 4) flat out uint outMaterial;

void main()
{
    vec3 fromCamera = positionWS - CAMERA_POSITION;
    float depth = dot(fromCamera, CAMERA_FORWARD);
    float aspect = frame.resolution.x / frame.resolution.y;
    // Clip space: x right, y down (Vulkan's framebuffer), w the distance along the view axis;
    // depth maps [CAMERA_NEAR, CAMERA_FAR] to [0, 1].
    vec2 clipXY = vec2(dot(fromCamera, CAMERA_RIGHT) / (CAMERA_TAN_HALF_FOV_Y * aspect), -dot(fromCamera, CAMERA_UP) / CAMERA_TAN_HALF_FOV_Y);
    clipXY -= 2.0 * frame.pixelOffset / frame.resolution * depth;
    float clipZ = CAMERA_FAR / (CAMERA_FAR - CAMERA_NEAR) * (depth - CAMERA_NEAR);
    gl_Position = vec4(clipXY, clipZ, depth);
    outPositionWS = positionWS;
    outNormalWS = normalWS;
    outTangentWS = tangentWS;
    outUV = uv;
    outMaterial = material;
}
