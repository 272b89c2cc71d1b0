// Scenes of harness/web: a few of specaa trade's analytic scenes (harness/trade/scenes/*.json,
// same camera, light, surface and material) and a plane under a procedural normal map, and the
// uniform block both backends read (Params in shaders.js).

export const scenes = [
  {
    id: 'sparkle', label: 'sparkle: glossy plane, bumps a few pixels across',
    camera: { position: [0, -4, 3], target: [0, 0, 0], up: [0, 0, 1], fovYDegrees: 40 },
    light: [0, 0.8, 0.6], shape: 'plane', perturbation: { kind: 'bumps', amplitude: 0.006, frequency: 40 },
    material: { alphaX: 0.03, f0: 0.04, diffuse: 0.1 }, exposure: 0.5,
  },
  {
    id: 'brushed', label: 'brushed: anisotropic sphere, fine grooves along its tangent',
    camera: { position: [0, -4, 0.8], target: [0, 0, 0], up: [0, 0, 1], fovYDegrees: 35 },
    light: [0.6, -0.5, 0.7], shape: 'sphere', radius: 1, centre: [0, 0, 0],
    perturbation: { kind: 'ridges', amplitude: 0.0012, frequency: 250 },
    material: { alphaX: 0.02, alphaY: 0.15, f0: 0.6, diffuse: 0.02 }, exposure: 1,
  },
  {
    id: 'horizon', label: 'horizon: wavy floor to the horizon, low light',
    camera: { position: [0, 0, 0.6], target: [0, 10, 0.1], up: [0, 0, 1], fovYDegrees: 50 },
    light: [0, 1, 0.1], shape: 'plane', perturbation: { kind: 'bumps', amplitude: 0.004, frequency: 30 },
    material: { alphaX: 0.01, f0: 0.04, diffuse: 0.1 }, exposure: 1,
  },
  {
    id: 'distant-curvature', label: 'distant curvature: bumps a pixel across, seen from afar',
    camera: { position: [0, -30, 14], target: [0, 0, 0], up: [0, 0, 1], fovYDegrees: 20 },
    light: [0.2, 0.9, 0.45], shape: 'plane', perturbation: { kind: 'bumps', amplitude: 0.004, frequency: 50 },
    material: { alphaX: 0.05, f0: 0.04, diffuse: 0.1 }, exposure: 0.5,
  },
  {
    id: 'normal-mapped', label: 'normal-mapped plane: procedural hammered map, mipmapped',
    camera: { position: [0, -3, 1.6], target: [0, 0.5, 0], up: [0, 0, 1], fovYDegrees: 45 },
    light: [0, 0.8, 0.6], shape: 'plane', perturbation: { kind: 'none', amplitude: 0, frequency: 0 },
    material: { alphaX: 0.08, f0: 0.04, diffuse: 0.1 }, exposure: 0.5, mapTilesPerUnit: 0.5,
  },
];

const perturbationKinds = { none: 0, bumps: 1, ridges: 2 };

const subtract = (a, b) => a.map((v, i) => v - b[i]);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => {
  const length = Math.hypot(...a);
  return a.map((v) => v / length);
};

// The Params block, ten vec4 in this order (shaders.js declares the same in GLSL and WGSL).
export const paramNames = ['cameraPosition', 'cameraForward', 'cameraRight', 'cameraUp', 'light',
  'surface', 'sphereCentre', 'perturbation', 'material', 'resolution'];

// settings: { perceptualRoughness, sigma2, kappa, split (0..1 or null), time }.
export function packParams(scene, settings, width, height) {
  const { camera } = scene;
  // A slow sub-pixel orbit when animating: the flicker that specular antialiasing removes.
  const wobble = 0.002 * Math.sin(settings.time * 1.3);
  const position = camera.position.map((v, i) => v + (i === 0 ? wobble * Math.hypot(...camera.position) : 0));
  const forward = normalize(subtract(camera.target, position));
  const right = normalize(cross(forward, camera.up));
  const up = cross(right, forward);
  const tanHalfFov = Math.tan((camera.fovYDegrees * Math.PI) / 360);
  const alphaRatio = (scene.material.alphaY ?? scene.material.alphaX) / scene.material.alphaX;
  const alphaX = settings.perceptualRoughness * settings.perceptualRoughness;
  const alphaY = Math.min(alphaX * alphaRatio, 1);
  const splitX = settings.split === null ? -1 : settings.split * width;
  const p = scene.perturbation;
  const values = [
    ...position, tanHalfFov,
    ...forward, width / height,
    ...right, scene.exposure,
    ...up, splitX,
    ...normalize(scene.light), 1,
    scene.shape === 'sphere' ? 1 : 0, 0, scene.radius ?? 1, perturbationKinds[p.kind],
    ...(scene.centre ?? [0, 0, 0]), scene.mapTilesPerUnit ?? 0,
    p.amplitude, p.frequency, settings.sigma2, settings.kappa,
    alphaX * alphaX, alphaY * alphaY, scene.material.f0, scene.material.diffuse,
    width, height, 0, 0,
  ];
  return new Float32Array(values);
}

// The scene's own roughness as perceptual roughness (alpha = r^2), for the slider's start.
export const scenePerceptualRoughness = (scene) => Math.sqrt(scene.material.alphaX);

// A hammered normal map: dents of random size and depth on a periodic height field, normals by
// central differences, and a mip chain of the *unnormalised* average normal, whose length r < 1
// carries the spread the normal-mapped filters and the peers' vMF terms read.
export function makeNormalMap(size = 256) {
  let seed = 12345;
  const random = () => {
    seed = (seed * 1664525 + 1013904223) >>> 0;
    return seed / 4294967296;
  };
  const height = new Float32Array(size * size);
  for (let dent = 0; dent < 90; dent++) {
    const cx = random() * size, cy = random() * size;
    const radius = 6 + random() * 18, depth = (0.4 + random()) * radius * 0.25;
    for (let dy = -Math.ceil(radius); dy <= Math.ceil(radius); dy++) {
      for (let dx = -Math.ceil(radius); dx <= Math.ceil(radius); dx++) {
        const d2 = (dx * dx + dy * dy) / (radius * radius);
        if (d2 >= 1) continue;
        const x = (Math.floor(cx) + dx + size) % size, y = (Math.floor(cy) + dy + size) % size;
        height[y * size + x] -= depth * (1 - d2) * (1 - d2);
      }
    }
  }
  const at = (x, y) => height[((y + size) % size) * size + ((x + size) % size)];
  let level = new Float32Array(size * size * 4);
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const n = normalize([-(at(x + 1, y) - at(x - 1, y)) / 2, -(at(x, y + 1) - at(x, y - 1)) / 2, 1]);
      level.set([...n, 1], 4 * (y * size + x));
    }
  }
  const levels = [{ size, data: level }];
  for (let s = size / 2; s >= 1; s /= 2) {
    const previous = level, next = new Float32Array(s * s * 4);
    for (let y = 0; y < s; y++) {
      for (let x = 0; x < s; x++) {
        for (let c = 0; c < 4; c++) {
          const p = (yy, xx) => previous[4 * (yy * 2 * s + xx) + c];
          next[4 * (y * s + x) + c] = 0.25 * (p(2 * y, 2 * x) + p(2 * y, 2 * x + 1) + p(2 * y + 1, 2 * x) + p(2 * y + 1, 2 * x + 1));
        }
      }
    }
    levels.push({ size: s, data: next });
    level = next;
  }
  return levels;
}

// fp32 -> IEEE binary16 bits (round to nearest even), for the rgba16float map.
export function halfBits(value) {
  const f32 = new Float32Array(1), u32 = new Uint32Array(f32.buffer);
  f32[0] = value;
  const bits = u32[0], sign = (bits >>> 16) & 0x8000;
  let exponent = ((bits >>> 23) & 0xff) - 127 + 15, mantissa = bits & 0x7fffff;
  if (exponent <= 0) {
    if (exponent < -10) return sign;
    mantissa |= 0x800000;
    const shift = 14 - exponent;
    const rounded = (mantissa + (1 << (shift - 1)) - 1 + ((mantissa >> shift) & 1)) >> shift;
    return sign | rounded;
  }
  if (exponent >= 31) return sign | 0x7c00;
  const rounded = mantissa + 0xfff + ((mantissa >> 13) & 1);
  if (rounded & 0x800000) {
    exponent += 1;
    if (exponent >= 31) return sign | 0x7c00;
    return sign | (exponent << 10);
  }
  return sign | (exponent << 10) | (rounded >> 13);
}
