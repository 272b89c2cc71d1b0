// harness/web's shaders: one analytic scene (camera ray, plane or sphere, height perturbation,
// normal map, tangent frame), one shading (the matrix GGX of the paste: D at the filtered matrix,
// masking-shadowing at the material's own) and one function per variant, in GLSL ES 3.00 (after
// the WebGL 2 paste) and WGSL (after wgsl/specaa.wgsl and wgsl/specaa_fragment.wgsl).
//
// Every variant runs on every pixel and the split view picks its result afterwards: derivatives
// are only defined in uniform control flow (and Tint rejects them elsewhere).

// The variants. group: 'shipped' (specaa's functions), 'peer' (engines' formulas from
// docs/trade.md's peer table, written here from their published descriptions; never part of the
// shipped files) or 'none'. Each body returns the alpha2 matrix the pixel is shaded with, from
// the material's alpha2XY, the surface s, halfvectorTS, sigma2 and kappa.
export const variants = [
  {
    id: 'none', group: 'none', label: 'unfiltered',
    glsl: 'return diagonal(alpha2XY);',
    wgsl: 'return diagonal(alpha2XY);',
  },
  {
    id: 'isotropic', group: 'shipped', label: 'specaaFilterIsotropicFragment',
    glsl: 'return diagonal(vec2(specaaFilterIsotropicFragment(alpha2XY.x, s.normal, sigma2, kappa), specaaFilterIsotropicFragment(alpha2XY.y, s.normal, sigma2, kappa)));',
    wgsl: 'return diagonal(vec2f(specaaFilterIsotropicFragment(alpha2XY.x, s.normal, sigma2, kappa), specaaFilterIsotropicFragment(alpha2XY.y, s.normal, sigma2, kappa)));',
  },
  {
    id: 'isotropic-normal-mapped', group: 'shipped', label: 'specaaFilterIsotropicNormalMappedFragment',
    glsl: 'return diagonal(vec2(specaaFilterIsotropicNormalMappedFragment(alpha2XY.x, s.normal, s.mapLength, sigma2, kappa), specaaFilterIsotropicNormalMappedFragment(alpha2XY.y, s.normal, s.mapLength, sigma2, kappa)));',
    wgsl: 'return diagonal(vec2f(specaaFilterIsotropicNormalMappedFragment(alpha2XY.x, s.normal, s.mapLength, sigma2, kappa), specaaFilterIsotropicNormalMappedFragment(alpha2XY.y, s.normal, s.mapLength, sigma2, kappa)));',
  },
  {
    id: 'axis-aligned', group: 'shipped', label: 'specaaFilterAxisAlignedFragment',
    glsl: 'return diagonal(specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS, sigma2, kappa));',
    wgsl: 'return diagonal(specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS, sigma2, kappa));',
  },
  {
    id: 'axis-aligned-stable', group: 'shipped', label: 'specaaFilterAxisAlignedStableFragment',
    glsl: 'return diagonal(specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS, sigma2, kappa));',
    wgsl: 'return diagonal(specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS, sigma2, kappa));',
  },
  {
    id: 'anisotropic', group: 'shipped', label: 'specaaFilterAnisotropicFragment',
    glsl: 'return specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS, sigma2);',
    wgsl: 'return specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS, sigma2);',
  },
  {
    id: 'anisotropic-stable', group: 'shipped', label: 'specaaFilterAnisotropicStableFragment',
    glsl: 'return specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS, sigma2);',
    wgsl: 'return specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS, sigma2);',
  },
  {
    id: 'peer-unity-hdrp', group: 'peer', label: 'Unity HDRP NormalFiltering (vertex normal)',
    glsl: 'return engineSplit(alpha2XY, peerUnityHdrp(engineAlpha2(alpha2XY), s.vertexNormal, s.mapLength));',
    wgsl: 'return engineSplit(alpha2XY, peerUnityHdrp(engineAlpha2(alpha2XY), s.vertexNormal, s.mapLength));',
  },
  {
    id: 'peer-filament', group: 'peer', label: 'Filament specular AA (vertex normal)',
    glsl: 'return engineSplit(alpha2XY, peerFilament(engineAlpha2(alpha2XY), s.vertexNormal, s.mapLength));',
    wgsl: 'return engineSplit(alpha2XY, peerFilament(engineAlpha2(alpha2XY), s.vertexNormal, s.mapLength));',
  },
  {
    id: 'peer-godot4', group: 'peer', label: 'Godot 4 roughness limiter (mapped normal, kernel on alpha)',
    glsl: 'return engineSplit(alpha2XY, peerGodot4(engineAlpha2(alpha2XY), s.normal));',
    wgsl: 'return engineSplit(alpha2XY, peerGodot4(engineAlpha2(alpha2XY), s.normal));',
  },
  {
    id: 'peer-o3de', group: 'peer', label: 'O3DE SpecularAA (mapped normal)',
    glsl: 'return engineSplit(alpha2XY, peerO3de(engineAlpha2(alpha2XY), s.normal));',
    wgsl: 'return engineSplit(alpha2XY, peerO3de(engineAlpha2(alpha2XY), s.normal));',
  },
  {
    id: 'peer-unreal', group: 'peer', label: 'Unreal NormalCurvatureToRoughness (vertex normal)',
    glsl: 'return engineSplit(alpha2XY, peerUnreal(engineAlpha2(alpha2XY), s.vertexNormal));',
    wgsl: 'return engineSplit(alpha2XY, peerUnreal(engineAlpha2(alpha2XY), s.vertexNormal));',
  },
];

// ---------------------------------------------------------------------------------------------
// GLSL ES 3.00
// ---------------------------------------------------------------------------------------------

const glslScene = `
struct Params {
  vec4 cameraPosition; // xyz; w: tan(fovY / 2)
  vec4 cameraForward;  // xyz; w: width / height
  vec4 cameraRight;    // xyz; w: exposure
  vec4 cameraUp;       // xyz; w: split line x in pixels (< 0: no split)
  vec4 light;          // xyz: unit, towards the light; w: irradiance
  vec4 surface;        // x: 0 plane, 1 sphere; y: plane height; z: sphere radius; w: 0 flat, 1 bumps, 2 ridges
  vec4 sphereCentre;   // xyz; w: normal-map tiles per unit (0: no map)
  vec4 perturbation;   // x: amplitude; y: frequency; z: sigma2; w: kappa
  vec4 material;       // x, y: alpha2 along tangent and bitangent; z: f0; w: diffuse albedo
  vec4 resolution;     // xy: pixels
};
uniform Params params;
uniform sampler2D normalMap; // rgba16f: the unnormalised average tangent-space normal per mip
out vec4 colour;

struct Surface {
  float hit;         // 1 where the ray meets the surface, 0 on the background
  vec3 vertexNormal; // the surface's own normal: what an engine interpolates from the vertices
  vec3 normal;       // the shading normal: perturbation and normal map included
  vec3 tangent;      // orthonormal frame around normal
  vec3 bitangent;
  vec3 view;         // unit, towards the eye
  float mapLength;   // length of the filtered average map normal (1 without a map)
};

// Gradient of the height perturbation over the surface's (u, v), in world units.
vec2 heightGradient(vec2 uv) {
  float a = params.perturbation.x, f = params.perturbation.y;
  if (params.surface.w == 1.0) { // bumps: two octaves of sin(f u) sin(f v)
    vec2 p1 = f * uv, p2 = f * vec2(2.13, 1.87) * uv + vec2(1.1, 0.4);
    return a * f * vec2(cos(p1.x) * sin(p1.y), sin(p1.x) * cos(p1.y))
         + 0.5 * a * f * vec2(2.13 * cos(p2.x) * sin(p2.y), 1.87 * sin(p2.x) * cos(p2.y));
  }
  if (params.surface.w == 2.0) return vec2(0.0, a * f * cos(f * uv.y)); // ridges: grooves along u
  return vec2(0.0);
}

// The scene at a pixel (origin top left, y down). Misses keep a valid frame so that every pixel
// takes the same derivatives.
Surface sceneSurface(vec2 pixel) {
  vec2 ndc = 2.0 * pixel / params.resolution.xy - 1.0;
  float tanHalfFov = params.cameraPosition.w;
  vec3 ray = normalize(params.cameraForward.xyz + (ndc.x * tanHalfFov * params.cameraForward.w) * params.cameraRight.xyz
                       - (ndc.y * tanHalfFov) * params.cameraUp.xyz);
  vec3 origin = params.cameraPosition.xyz;
  Surface s;
  s.view = -ray;
  vec3 geometricNormal, tangent;
  vec2 uv;
  if (params.surface.x == 0.0) {
    float distance = (params.surface.y - origin.z) / ray.z;
    s.hit = (ray.z < 0.0 && distance > 0.0) ? 1.0 : 0.0;
    vec3 position = origin + max(distance, 0.0) * ray;
    geometricNormal = vec3(0.0, 0.0, 1.0);
    tangent = vec3(1.0, 0.0, 0.0);
    uv = position.xy;
  } else {
    vec3 offset = origin - params.sphereCentre.xyz;
    float radius = params.surface.z;
    float b = dot(offset, ray), c = dot(offset, offset) - radius * radius;
    float discriminant = b * b - c;
    float distance = -b - sqrt(max(discriminant, 0.0));
    s.hit = (discriminant > 0.0 && distance > 0.0) ? 1.0 : 0.0;
    vec3 position = origin + max(distance, 0.0) * ray;
    geometricNormal = s.hit > 0.0 ? normalize(position - params.sphereCentre.xyz) : vec3(0.0, -1.0, 0.0);
    // u along longitude, v along latitude, world units at the equator
    tangent = normalize(cross(vec3(0.0, 0.0, 1.0), geometricNormal) + vec3(1e-7, 0.0, 0.0));
    uv = radius * vec2(atan(geometricNormal.y, geometricNormal.x), asin(clamp(geometricNormal.z, -1.0, 1.0)));
  }
  vec3 bitangent = cross(geometricNormal, tangent);
  vec2 gradient = heightGradient(uv);
  vec3 baseNormal = normalize(geometricNormal - gradient.x * tangent - gradient.y * bitangent);
  vec3 baseTangent = normalize(tangent - baseNormal * dot(baseNormal, tangent));
  vec3 baseBitangent = cross(baseNormal, baseTangent);
  // Every pixel fetches the map (implicit derivatives, uniform control flow); without one it is ignored.
  vec3 average = texture(normalMap, uv * params.sphereCentre.w).xyz;
  float useMap = params.sphereCentre.w > 0.0 ? 1.0 : 0.0;
  s.mapLength = mix(1.0, length(average), useMap);
  vec3 mapNormalTS = mix(vec3(0.0, 0.0, 1.0), average / max(length(average), 1e-6), useMap);
  s.vertexNormal = geometricNormal;
  s.normal = normalize(mapNormalTS.x * baseTangent + mapNormalTS.y * baseBitangent + mapNormalTS.z * baseNormal);
  s.tangent = normalize(baseTangent - s.normal * dot(s.normal, baseTangent));
  s.bitangent = cross(s.normal, s.tangent);
  return s;
}

mat2 diagonal(vec2 alpha2XY) { return mat2(alpha2XY.x, 0.0, 0.0, alpha2XY.y); }

vec3 surfaceHalfvectorTS(Surface s) {
  return specaaHalfvectorTS(s.tangent, s.bitangent, s.normal, s.view, params.light.xyz);
}

// Peers. WebGL 2 has only plain dFdx/dFdy, the derivative every engine but O3DE calls.
float normalVariance(vec3 n) {
  vec3 dndx = dFdx(n), dndy = dFdy(n);
  return dot(dndx, dndx) + dot(dndy, dndy);
}
// 1 / kappa of the von Mises-Fisher fit to an average normal of length r; 0 for r >= 1.
float inverseVmfKappa(float r) { return r < 1.0 ? (1.0 - r * r) / (3.0 * r - r * r * r) : 0.0; }
// Engines filter one alpha (the mean of the two axes) and split it by the anisotropy again.
float engineAlpha2(vec2 alpha2XY) {
  float alpha = 0.5 * (sqrt(alpha2XY.x) + sqrt(alpha2XY.y));
  return alpha * alpha;
}
mat2 engineSplit(vec2 alpha2XY, float filteredAlpha2) {
  vec2 alphaXY = sqrt(alpha2XY);
  float anisotropy = (alphaXY.x - alphaXY.y) / (alphaXY.x + alphaXY.y);
  vec2 split = sqrt(filteredAlpha2) * vec2(1.0 + anisotropy, 1.0 - anisotropy);
  return diagonal(split * split);
}
float peerUnityHdrp(float alpha2, vec3 vertexNormal, float mapLength) {
  float variance = 0.1 * normalVariance(vertexNormal) + 0.25 * inverseVmfKappa(mapLength);
  return clamp(alpha2 + min(2.0 * variance, 0.2 * 0.2), 0.0, 1.0);
}
float peerFilament(float alpha2, vec3 vertexNormal, float mapLength) {
  float alpha = clamp(sqrt(alpha2) + min(0.5 * inverseVmfKappa(mapLength), 0.04), 0.0, 1.0); // roughness-prefilter
  return clamp(alpha * alpha + min(2.0 * 0.15 * normalVariance(vertexNormal), 0.04), 0.0, 1.0);
}
float peerGodot4(float alpha2, vec3 normal) {
  float alpha = clamp(sqrt(alpha2) + min(2.0 * 0.25 * normalVariance(normal), 0.18), 0.0, 1.0);
  return alpha * alpha;
}
float peerO3de(float alpha2, vec3 normal) {
  return clamp(alpha2 + min(2.0 * 0.25 * normalVariance(normal), 0.18), 0.0, 1.0);
}
float peerUnreal(float alpha2, vec3 vertexNormal) {
  vec3 dndx = dFdx(vertexNormal), dndy = dFdy(vertexNormal);
  float curvature = pow(max(dot(dndx, dndx), dot(dndy, dndy)), 1.0 / 3.0);
  float roughness = max(sqrt(sqrt(alpha2)), clamp(curvature, 0.0, 1.0));
  return roughness * roughness * roughness * roughness;
}
`;

const glslMain = `
void main() {
  vec2 pixel = vec2(gl_FragCoord.x, params.resolution.y - gl_FragCoord.y);
  Surface s = sceneSurface(pixel);
  vec2 alpha2XY = clamp(params.material.xy, vec2(1.0 / 65536.0), vec2(1.0)); // the matrix GGX's contract
  mat2 materialAlpha2 = diagonal(alpha2XY);
  mat2 filtered = variantAlpha2(s, alpha2XY);
  mat2 alpha2Matrix = pixel.x < params.cameraUp.w ? materialAlpha2 : filtered; // split view: unfiltered on the left
  vec3 light = params.light.xyz;
  vec3 viewTS = vec3(dot(s.tangent, s.view), dot(s.bitangent, s.view), dot(s.normal, s.view));
  vec3 lightTS = vec3(dot(s.tangent, light), dot(s.bitangent, light), dot(s.normal, light));
  float specular = specaaGgxMatrixSpecularFiltered(alpha2Matrix, materialAlpha2, viewTS, lightTS);
  float vDotH = clamp(dot(s.view, normalize(s.view + light)), 0.0, 1.0);
  float fresnel = params.material.z + (1.0 - params.material.z) * pow(1.0 - vDotH, 5.0);
  float lit = params.light.w * max(lightTS.z, 0.0);
  vec3 radiance = lit * (fresnel * specular + params.material.w / 3.14159265 * vec3(0.9, 0.75, 0.6));
  vec3 exposed = params.cameraRight.w * radiance;
  vec3 rgb = s.hit > 0.0 ? pow(exposed / (1.0 + exposed), vec3(1.0 / 2.2)) : vec3(0.07, 0.08, 0.1);
  if (abs(pixel.x - params.cameraUp.w) < 1.0) rgb = vec3(1.0, 0.8, 0.2); // the split line
  colour = vec4(rgb, 1.0);
}
`;

export function glslFragment(paste, variant) {
  return `#version 300 es
precision highp float;
${paste}
${glslScene}
mat2 variantAlpha2(Surface s, vec2 alpha2XY) {
  float sigma2 = params.perturbation.z;
  float kappa = params.perturbation.w;
  vec3 halfvectorTS = surfaceHalfvectorTS(s);
  ${variant.glsl}
}
${glslMain}`;
}

export const glslVertex = `#version 300 es
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}`;

// dFdx of x*y is the pixel's own row y with fine derivatives, one row per 2x2 quad with coarse.
export const glslProbe = `#version 300 es
precision highp float;
out vec4 derivatives;
void main() {
  float f = gl_FragCoord.x * gl_FragCoord.y;
  derivatives = vec4(dFdx(f), dFdy(f), 0.0, 1.0);
}`;

// ---------------------------------------------------------------------------------------------
// WGSL
// ---------------------------------------------------------------------------------------------

const wgslScene = `
struct Params {
  cameraPosition: vec4f, // xyz; w: tan(fovY / 2)
  cameraForward: vec4f,  // xyz; w: width / height
  cameraRight: vec4f,    // xyz; w: exposure
  cameraUp: vec4f,       // xyz; w: split line x in pixels (< 0: no split)
  light: vec4f,          // xyz: unit, towards the light; w: irradiance
  surface: vec4f,        // x: 0 plane, 1 sphere; y: plane height; z: sphere radius; w: 0 flat, 1 bumps, 2 ridges
  sphereCentre: vec4f,   // xyz; w: normal-map tiles per unit (0: no map)
  perturbation: vec4f,   // x: amplitude; y: frequency; z: sigma2; w: kappa
  material: vec4f,       // x, y: alpha2 along tangent and bitangent; z: f0; w: diffuse albedo
  resolution: vec4f,     // xy: pixels
}
@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var normalMap: texture_2d<f32>; // rgba16float: the unnormalised average normal per mip
@group(0) @binding(2) var normalSampler: sampler;

struct Surface {
  hit: f32,
  vertexNormal: vec3f,
  normal: vec3f,
  tangent: vec3f,
  bitangent: vec3f,
  view: vec3f,
  mapLength: f32,
}

fn heightGradient(uv: vec2f) -> vec2f {
  let a = params.perturbation.x;
  let f = params.perturbation.y;
  if (params.surface.w == 1.0) {
    let p1 = f * uv;
    let p2 = f * vec2f(2.13, 1.87) * uv + vec2f(1.1, 0.4);
    return a * f * vec2f(cos(p1.x) * sin(p1.y), sin(p1.x) * cos(p1.y))
         + 0.5 * a * f * vec2f(2.13 * cos(p2.x) * sin(p2.y), 1.87 * sin(p2.x) * cos(p2.y));
  }
  if (params.surface.w == 2.0) {
    return vec2f(0.0, a * f * cos(f * uv.y));
  }
  return vec2f(0.0);
}

fn sceneSurface(pixel: vec2f) -> Surface {
  let ndc = 2.0 * pixel / params.resolution.xy - 1.0;
  let tanHalfFov = params.cameraPosition.w;
  let ray = normalize(params.cameraForward.xyz + (ndc.x * tanHalfFov * params.cameraForward.w) * params.cameraRight.xyz
                      - (ndc.y * tanHalfFov) * params.cameraUp.xyz);
  let origin = params.cameraPosition.xyz;
  var s: Surface;
  s.view = -ray;
  var geometricNormal = vec3f(0.0, 0.0, 1.0);
  var tangent = vec3f(1.0, 0.0, 0.0);
  var uv: vec2f;
  if (params.surface.x == 0.0) {
    let distance = (params.surface.y - origin.z) / ray.z;
    s.hit = select(0.0, 1.0, ray.z < 0.0 && distance > 0.0);
    uv = (origin + max(distance, 0.0) * ray).xy;
  } else {
    let offset = origin - params.sphereCentre.xyz;
    let radius = params.surface.z;
    let b = dot(offset, ray);
    let c = dot(offset, offset) - radius * radius;
    let discriminant = b * b - c;
    let distance = -b - sqrt(max(discriminant, 0.0));
    s.hit = select(0.0, 1.0, discriminant > 0.0 && distance > 0.0);
    let position = origin + max(distance, 0.0) * ray;
    geometricNormal = select(vec3f(0.0, -1.0, 0.0), normalize(position - params.sphereCentre.xyz), s.hit > 0.0);
    tangent = normalize(cross(vec3f(0.0, 0.0, 1.0), geometricNormal) + vec3f(1e-7, 0.0, 0.0));
    uv = radius * vec2f(atan2(geometricNormal.y, geometricNormal.x), asin(clamp(geometricNormal.z, -1.0, 1.0)));
  }
  let bitangent = cross(geometricNormal, tangent);
  let gradient = heightGradient(uv);
  let baseNormal = normalize(geometricNormal - gradient.x * tangent - gradient.y * bitangent);
  let baseTangent = normalize(tangent - baseNormal * dot(baseNormal, tangent));
  let baseBitangent = cross(baseNormal, baseTangent);
  let average = textureSample(normalMap, normalSampler, uv * params.sphereCentre.w).xyz;
  let useMap = select(0.0, 1.0, params.sphereCentre.w > 0.0);
  s.mapLength = mix(1.0, length(average), useMap);
  let mapNormalTS = mix(vec3f(0.0, 0.0, 1.0), average / max(length(average), 1e-6), useMap);
  s.vertexNormal = geometricNormal;
  s.normal = normalize(mapNormalTS.x * baseTangent + mapNormalTS.y * baseBitangent + mapNormalTS.z * baseNormal);
  s.tangent = normalize(baseTangent - s.normal * dot(s.normal, baseTangent));
  s.bitangent = cross(s.normal, s.tangent);
  return s;
}

fn diagonal(alpha2XY: vec2f) -> mat2x2f { return mat2x2f(alpha2XY.x, 0.0, 0.0, alpha2XY.y); }

fn surfaceHalfvectorTS(s: Surface) -> vec3f {
  return specaaHalfvectorTS(s.tangent, s.bitangent, s.normal, s.view, params.light.xyz);
}

// Peers, with the derivative each engine calls: plain (the implementation's choice) but O3DE's fine.
fn normalVariance(n: vec3f) -> f32 {
  let dndx = dpdx(n);
  let dndy = dpdy(n);
  return dot(dndx, dndx) + dot(dndy, dndy);
}
fn normalVarianceFine(n: vec3f) -> f32 {
  let dndx = dpdxFine(n);
  let dndy = dpdyFine(n);
  return dot(dndx, dndx) + dot(dndy, dndy);
}
fn inverseVmfKappa(r: f32) -> f32 { return select(0.0, (1.0 - r * r) / (3.0 * r - r * r * r), r < 1.0); }
fn engineAlpha2(alpha2XY: vec2f) -> f32 {
  let alpha = 0.5 * (sqrt(alpha2XY.x) + sqrt(alpha2XY.y));
  return alpha * alpha;
}
fn engineSplit(alpha2XY: vec2f, filteredAlpha2: f32) -> mat2x2f {
  let alphaXY = sqrt(alpha2XY);
  let anisotropy = (alphaXY.x - alphaXY.y) / (alphaXY.x + alphaXY.y);
  let split = sqrt(filteredAlpha2) * vec2f(1.0 + anisotropy, 1.0 - anisotropy);
  return diagonal(split * split);
}
fn peerUnityHdrp(alpha2: f32, vertexNormal: vec3f, mapLength: f32) -> f32 {
  let variance = 0.1 * normalVariance(vertexNormal) + 0.25 * inverseVmfKappa(mapLength);
  return clamp(alpha2 + min(2.0 * variance, 0.2 * 0.2), 0.0, 1.0);
}
fn peerFilament(alpha2: f32, vertexNormal: vec3f, mapLength: f32) -> f32 {
  let alpha = clamp(sqrt(alpha2) + min(0.5 * inverseVmfKappa(mapLength), 0.04), 0.0, 1.0);
  return clamp(alpha * alpha + min(2.0 * 0.15 * normalVariance(vertexNormal), 0.04), 0.0, 1.0);
}
fn peerGodot4(alpha2: f32, normal: vec3f) -> f32 {
  let alpha = clamp(sqrt(alpha2) + min(2.0 * 0.25 * normalVariance(normal), 0.18), 0.0, 1.0);
  return alpha * alpha;
}
fn peerO3de(alpha2: f32, normal: vec3f) -> f32 {
  return clamp(alpha2 + min(2.0 * 0.25 * normalVarianceFine(normal), 0.18), 0.0, 1.0);
}
fn peerUnreal(alpha2: f32, vertexNormal: vec3f) -> f32 {
  let dndx = dpdx(vertexNormal);
  let dndy = dpdy(vertexNormal);
  let curvature = pow(max(dot(dndx, dndx), dot(dndy, dndy)), 1.0 / 3.0);
  let roughness = max(sqrt(sqrt(alpha2)), clamp(curvature, 0.0, 1.0));
  return roughness * roughness * roughness * roughness;
}

@vertex fn vertexMain(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
  let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
  return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}
`;

const wgslMain = `
@fragment fn fragmentMain(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let pixel = position.xy;
  let s = sceneSurface(pixel);
  let alpha2XY = clamp(params.material.xy, vec2f(1.0 / 65536.0), vec2f(1.0));
  let materialAlpha2 = diagonal(alpha2XY);
  let filtered = variantAlpha2(s, alpha2XY);
  let left = pixel.x < params.cameraUp.w;
  let alpha2Matrix = mat2x2f(select(filtered[0], materialAlpha2[0], left), select(filtered[1], materialAlpha2[1], left));
  let light = params.light.xyz;
  let viewTS = vec3f(dot(s.tangent, s.view), dot(s.bitangent, s.view), dot(s.normal, s.view));
  let lightTS = vec3f(dot(s.tangent, light), dot(s.bitangent, light), dot(s.normal, light));
  let specular = specaaGgxMatrixSpecularFiltered(alpha2Matrix, materialAlpha2, viewTS, lightTS);
  let vDotH = clamp(dot(s.view, normalize(s.view + light)), 0.0, 1.0);
  let fresnel = params.material.z + (1.0 - params.material.z) * pow(1.0 - vDotH, 5.0);
  let lit = params.light.w * max(lightTS.z, 0.0);
  let radiance = lit * (fresnel * specular + params.material.w / 3.14159265 * vec3f(0.9, 0.75, 0.6));
  let exposed = params.cameraRight.w * radiance;
  var rgb = select(vec3f(0.07, 0.08, 0.1), pow(exposed / (1.0 + exposed), vec3f(1.0 / 2.2)), s.hit > 0.0);
  if (abs(pixel.x - params.cameraUp.w) < 1.0) {
    rgb = vec3f(1.0, 0.8, 0.2);
  }
  return vec4f(rgb, 1.0);
}
`;

export function wgslModule(core, fragment, variant) {
  return `${core}
${fragment}
${wgslScene}
fn variantAlpha2(s: Surface, alpha2XY: vec2f) -> mat2x2f {
  let sigma2 = params.perturbation.z;
  let kappa = params.perturbation.w;
  let halfvectorTS = surfaceHalfvectorTS(s);
  ${variant.wgsl}
}
${wgslMain}`;
}

// The WGSL probe: dpdx (the implementation's choice) and dpdxFine of x*y.
export const wgslProbe = `
@vertex fn vertexMain(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
  let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
  return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fragmentMain(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let f = position.x * position.y;
  return vec4f(dpdx(f), dpdy(f), dpdxFine(f), dpdyFine(f));
}`;

// Reads a probe readback (RGBA float, width x height): per axis, 'fine' when every pixel got
// its own row (column), 'coarse' when the four pixels of every quad agree.
export function derivativeMode(pixels, width, height, channel) {
  let fine = true, coarse = true;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const value = pixels[4 * (y * width + x) + channel];
      const own = (channel % 2 === 0 ? y : x) + 0.5;
      fine = fine && value === own;
      const quadFirst = pixels[4 * ((y & ~1) * width + (x & ~1)) + channel];
      coarse = coarse && value === quadFirst;
    }
  }
  return fine ? 'fine' : coarse ? 'coarse' : 'unexpected';
}
