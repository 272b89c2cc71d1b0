// The browser check's page: compiles and renders what the manifest lists, through WebGL 2 and
// WebGPU, and posts every log, readback and capture to run_browser_check.py, which judges them.
// Nothing here decides pass or fail: the page reports, the Python side compares with the model.

import { glslProbe, glslVertex } from '/harness/web/shaders.js';

const browser = new URLSearchParams(location.search).get('browser');
const post = (what, body) => fetch(`/__check/${what}/${browser}`, { method: 'POST', body });
const progress = (text) => post('progress', text);

const manifest = await (await fetch('/__check/manifest.json')).json();
const field = manifest.field;
const report = { userAgent: navigator.userAgent };

// Runs one part of the check; an exception becomes that part's report instead of ending the page.
async function step(name, run) {
  await progress(name);
  try {
    report[name] = await run();
  } catch (error) {
    report[name] = { exception: String(error && error.stack ? error.stack : error) };
  }
}

// GLSL and WGSL literals that parse back to the same fp32 value (the model uses f32(value)).
const literal = (value) => Number(value).toPrecision(17);

// ---------------------------------------------------------------------------------------------
// WebGL 2
// ---------------------------------------------------------------------------------------------

// The full-screen triangle and the WebGL 2 derivative probe are the page's own (harness/web), so
// the probe checked here is the one the page shows.
const fullScreenVertex = glslVertex;

// The analytic field of field_model.py, in the same operations (X, Y, q exact in fp32). highp
// even in the mediump render: the field is the model's input, the filter is what runs relaxed.
const glslField = `
highp vec3 fieldNormal(highp vec2 pixel) {
  highp vec2 p = (pixel - vec2(${literal(field.centre[0])}, ${literal(field.centre[1])})) / ${literal(field.scale)};
  highp float q = 1.0 + dot(p, p);
  return vec3(2.0 * p, 2.0 - q) / q;
}`;

function glslFilteredField(precision) {
  const alpha2XY = `vec2(${literal(field.alpha2XY[0])}, ${literal(field.alpha2XY[1])})`;
  return `#version 300 es
precision ${precision} float;
${manifest.paste}
${glslField}
out vec4 filtered;
void main() {
  vec3 n = fieldNormal(gl_FragCoord.xy);
  float isotropic = specaaFilterIsotropicFragment(${literal(field.alpha2)}, n, ${literal(field.sigma2)}, ${literal(field.kappa)});
  vec2 axisAligned = specaaFilterAxisAlignedFragment(${alpha2XY}, n, ${literal(field.sigma2)}, ${literal(field.kappa)});
  mat2 anisotropic = specaaFilterAnisotropicFragment(${alpha2XY}, n, ${literal(field.sigma2)});
  filtered = vec4(isotropic, axisAligned, anisotropic[0][1]);
}`;
}


function compileProgram(gl, vertexSource, fragmentSource) {
  const compile = (type, source) => {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    return shader;
  };
  const vertex = compile(gl.VERTEX_SHADER, vertexSource);
  const fragment = compile(gl.FRAGMENT_SHADER, fragmentSource);
  const result = {
    compiled: gl.getShaderParameter(fragment, gl.COMPILE_STATUS),
    log: gl.getShaderInfoLog(fragment),
    vertexCompiled: gl.getShaderParameter(vertex, gl.COMPILE_STATUS),
    vertexLog: gl.getShaderInfoLog(vertex),
    linked: false,
    linkLog: '',
  };
  let program = null;
  if (result.compiled && result.vertexCompiled) {
    program = gl.createProgram();
    gl.attachShader(program, vertex);
    gl.attachShader(program, fragment);
    gl.linkProgram(program);
    result.linked = gl.getProgramParameter(program, gl.LINK_STATUS);
    result.linkLog = gl.getProgramInfoLog(program);
  }
  return { result, program };
}

// Draws one full-screen triangle into an RGBA32F target and reads it back (row 0 = fragment y 0.5).
function renderFloat(gl, program, width, height) {
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, width, height);
  const framebuffer = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
  const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
  if (status !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`RGBA32F framebuffer incomplete (0x${status.toString(16)})`);
  gl.viewport(0, 0, width, height);
  gl.useProgram(program);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const pixels = new Float32Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, pixels);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.deleteFramebuffer(framebuffer);
  gl.deleteTexture(texture);
  return Array.from(pixels); // NaN and infinities become null in JSON
}

async function webgl2Steps() {
  const canvas = document.createElement('canvas');
  const gl = canvas.getContext('webgl2');
  if (!gl) {
    report.webgl2 = { available: false };
    return;
  }
  const debugInfo = gl.getExtension('WEBGL_debug_renderer_info');
  report.webgl2 = {
    available: true,
    renderer: debugInfo ? gl.getParameter(debugInfo.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
    version: gl.getParameter(gl.VERSION),
    shadingLanguage: gl.getParameter(gl.SHADING_LANGUAGE_VERSION),
    colorBufferFloat: !!gl.getExtension('EXT_color_buffer_float'),
  };

  await step('glslCompile', async () => manifest.glsl.map((job) => {
    const started = performance.now();
    const { result } = compileProgram(gl, job.vertex || fullScreenVertex, job.source);
    return { name: job.name, milliseconds: Math.round(performance.now() - started), ...result };
  }));

  await step('glslProbe', async () => {
    const { result, program } = compileProgram(gl, fullScreenVertex, glslProbe);
    if (!program || !result.linked) return { build: result };
    return { width: 8, height: 8, pixels: renderFloat(gl, program, 8, 8) };
  });

  for (const precision of ['highp', 'mediump']) {
    await step(`glslRender_${precision}`, async () => {
      const { result, program } = compileProgram(gl, fullScreenVertex, glslFilteredField(precision));
      if (!program || !result.linked) return { build: result };
      return { width: field.width, height: field.height, pixels: renderFloat(gl, program, field.width, field.height) };
    });
  }
}

// three.js ShaderMaterial: the paste in a material's fragment shader (three.js writes the
// `#version 300 es` and precision lines in front of it), on a sphere mesh, into a float target.
async function threeStep() {
  let THREE;
  try {
    THREE = await import(manifest.three);
  } catch (error) {
    return { missing: `${manifest.three}: ${error}` };
  }
  const size = 64;
  const canvas = document.getElementById('three');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
  const shaderErrors = [];
  renderer.debug.checkShaderErrors = true;
  renderer.debug.onShaderError = (gl, program, vertexShader, fragmentShader) => {
    shaderErrors.push(gl.getShaderInfoLog(fragmentShader) || gl.getProgramInfoLog(program) || 'link failed');
  };
  const alpha2 = field.alpha2;
  const material = new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    uniforms: { materialAlpha2: { value: alpha2 } },
    vertexShader: `
out vec3 normalWS;
void main() {
  normalWS = normalize(mat3(modelMatrix) * normal);
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}`,
    fragmentShader: `${manifest.paste}
uniform float materialAlpha2;
in vec3 normalWS;
out vec4 filtered;
void main() {
  float alpha2 = specaaFilterIsotropicFragment(materialAlpha2, normalize(normalWS));
  filtered = vec4(alpha2, alpha2 - materialAlpha2, 0.0, 1.0);
}`,
  });
  const radius = 1.0;
  const halfExtent = 1.25; // the sphere spans size * radius / halfExtent pixels across
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(new THREE.SphereGeometry(radius, 128, 96), material));
  const camera = new THREE.OrthographicCamera(-halfExtent, halfExtent, halfExtent, -halfExtent, 0.1, 10);
  camera.position.set(0, 0, 3);
  const target = new THREE.WebGLRenderTarget(size, size, { type: THREE.FloatType });
  renderer.setRenderTarget(target);
  renderer.setClearColor(0x000000, 0);
  renderer.render(scene, camera);
  const pixels = new Float32Array(size * size * 4);
  renderer.readRenderTargetPixels(target, 0, 0, size, size, pixels);
  renderer.setRenderTarget(null);
  return {
    revision: THREE.REVISION,
    shaderErrors,
    size,
    radiusPixels: (size / 2) * (radius / halfExtent),
    alpha2,
    pixels: Array.from(pixels),
  };
}

// ---------------------------------------------------------------------------------------------
// WebGPU
// ---------------------------------------------------------------------------------------------

const wgslVertex = `
@vertex fn checkVertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
  let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
  return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}`;

const wgslField = `
fn fieldNormal(pixel: vec2f) -> vec3f {
  let p = (pixel - vec2f(${literal(field.centre[0])}, ${literal(field.centre[1])})) / ${literal(field.scale)};
  let q = 1.0 + dot(p, p);
  return vec3f(2.0 * p, 2.0 - q) / q;
}`;

function wgslFilteredField() {
  const alpha2XY = `vec2f(${literal(field.alpha2XY[0])}, ${literal(field.alpha2XY[1])})`;
  return `${manifest.wgslCore}
${manifest.wgslFragment}
${wgslVertex}
${wgslField}
@fragment fn checkFragment(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let n = fieldNormal(position.xy);
  let isotropic = specaaFilterIsotropicFragment(${literal(field.alpha2)}, n, ${literal(field.sigma2)}, ${literal(field.kappa)});
  let axisAligned = specaaFilterAxisAlignedFragment(${alpha2XY}, n, ${literal(field.sigma2)}, ${literal(field.kappa)});
  let anisotropic = specaaFilterAnisotropicFragment(${alpha2XY}, n, ${literal(field.sigma2)});
  return vec4f(isotropic, axisAligned, anisotropic[0][1]);
}`;
}

// The f16 core forms fed f32 fine derivatives converted to f16 (WGSL derivatives are f32 only).
function wgslFilteredFieldF16() {
  const alpha2XY = `vec2h(${literal(field.alpha2XY[0])}, ${literal(field.alpha2XY[1])})`;
  return `enable f16;
${manifest.wgslCore}
${manifest.wgslF16}
${wgslVertex}
${wgslField}
@fragment fn checkFragment(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let n = fieldNormal(position.xy);
  let dndx = vec3h(dpdxFine(n));
  let dndy = vec3h(dpdyFine(n));
  let sigma2 = f16(${literal(field.sigma2)});
  let isotropic = specaaFilterIsotropicF16(f16(${literal(field.alpha2)}), dndx, dndy, sigma2, f16(${literal(field.kappa)}));
  let axisAligned = specaaFilterAxisAlignedF16(${alpha2XY}, dndx.xy, dndy.xy, sigma2, f16(${literal(field.kappa)}));
  let anisotropic = specaaFilterAnisotropicF16(${alpha2XY}, dndx.xy, dndy.xy, sigma2);
  return vec4f(f32(isotropic), vec2f(axisAligned), f32(anisotropic[0][1]));
}`;
}

// Three derivative flavours of the same probe (see glslProbe): dpdx (the implementation's
// choice), dpdxCoarse and dpdxFine, in two targets (WebGPU's default limit is 32 bytes per sample):
// (dpdx, dpdy, dpdxCoarse, dpdyCoarse) and (dpdxFine, dpdyFine, 0, 1).
const wgslProbe = `${wgslVertex}
struct Derivatives {
  @location(0) plainAndCoarse: vec4f,
  @location(1) fine: vec4f,
}
@fragment fn checkFragment(@builtin(position) position: vec4f) -> Derivatives {
  let f = position.x * position.y;
  return Derivatives(vec4f(dpdx(f), dpdy(f), dpdxCoarse(f), dpdyCoarse(f)), vec4f(dpdxFine(f), dpdyFine(f), 0.0, 1.0));
}`;

async function compileWgsl(device, code) {
  device.pushErrorScope('validation');
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  const scopeError = await device.popErrorScope();
  return {
    module,
    result: {
      messages: info.messages.map((m) => ({ type: m.type, text: m.message, line: m.lineNum, column: m.linePos })),
      error: scopeError ? scopeError.message : null,
    },
  };
}

// Renders checkFragment of `code` into `targetCount` rgba32float targets, reads each back
// (row 0 = the top row, fragment y 0.5).
async function renderWgsl(device, code, width, height, targetCount) {
  const { module, result } = await compileWgsl(device, code);
  if (result.error || result.messages.some((m) => m.type === 'error')) return { build: result };
  let pipeline;
  try {
    pipeline = await device.createRenderPipelineAsync({
      layout: 'auto',
      vertex: { module, entryPoint: 'checkVertex' },
      fragment: { module, entryPoint: 'checkFragment', targets: Array(targetCount).fill({ format: 'rgba32float' }) },
      primitive: { topology: 'triangle-list' },
    });
  } catch (error) {
    return { build: { ...result, pipelineError: String(error.message || error) } };
  }
  const textures = Array.from({ length: targetCount }, () => device.createTexture({
    size: [width, height], format: 'rgba32float', usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC,
  }));
  const bytesPerRow = Math.ceil((width * 16) / 256) * 256;
  const buffers = textures.map(() => device.createBuffer({
    size: bytesPerRow * height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ,
  }));
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginRenderPass({
    colorAttachments: textures.map((texture) => ({
      view: texture.createView(), loadOp: 'clear', storeOp: 'store', clearValue: [0, 0, 0, 0],
    })),
  });
  pass.setPipeline(pipeline);
  pass.draw(3);
  pass.end();
  textures.forEach((texture, i) => encoder.copyTextureToBuffer({ texture }, { buffer: buffers[i], bytesPerRow }, [width, height]));
  device.queue.submit([encoder.finish()]);
  const targets = [];
  for (const buffer of buffers) {
    await buffer.mapAsync(GPUMapMode.READ);
    const rows = new Float32Array(buffer.getMappedRange());
    const pixels = [];
    for (let row = 0; row < height; row++) {
      pixels.push(...rows.subarray((row * bytesPerRow) / 4, (row * bytesPerRow) / 4 + width * 4));
    }
    buffer.unmap();
    targets.push(pixels);
  }
  return { width, height, targets };
}

async function webgpuSteps() {
  if (!navigator.gpu) {
    report.webgpu = { available: false, reason: 'navigator.gpu is undefined' };
    return;
  }
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) {
    report.webgpu = { available: false, reason: 'requestAdapter() resolved to null' };
    return;
  }
  const hasF16 = adapter.features.has('shader-f16');
  report.webgpu = {
    available: true,
    adapter: adapter.info ? { vendor: adapter.info.vendor, architecture: adapter.info.architecture, description: adapter.info.description } : null,
    features: [...adapter.features].sort(),
  };
  if (!hasF16) {
    // The adapter says it lacks shader-f16; a device that asks for it must be refused.
    try {
      await adapter.requestDevice({ requiredFeatures: ['shader-f16'] });
      report.webgpu.f16Refusal = null;
    } catch (error) {
      report.webgpu.f16Refusal = `${error.name}: ${error.message}`;
    }
  }
  const deviceAdapter = hasF16 ? adapter : await navigator.gpu.requestAdapter();
  const device = await deviceAdapter.requestDevice({ requiredFeatures: hasF16 ? ['shader-f16'] : [] });
  const uncaptured = [];
  device.onuncapturederror = (event) => uncaptured.push(event.error.message);

  await step('wgslCompile', async () => {
    const results = [];
    for (const job of manifest.wgsl) {
      if (job.needsF16 && !hasF16) continue;
      const started = performance.now();
      const { result } = await compileWgsl(device, job.source);
      results.push({ name: job.name, milliseconds: Math.round(performance.now() - started), ...result });
    }
    return results;
  });
  await step('wgslProbe', async () => renderWgsl(device, wgslProbe, 8, 8, 2));
  await step('wgslRender', async () => renderWgsl(device, wgslFilteredField(), field.width, field.height, 1));
  if (hasF16) await step('wgslRenderF16', async () => renderWgsl(device, wgslFilteredFieldF16(), field.width, field.height, 1));
  report.webgpu.uncapturedErrors = uncaptured;
}

// ---------------------------------------------------------------------------------------------
// harness/web: drive its controls as a person would and capture the canvas per variant
// ---------------------------------------------------------------------------------------------

// The capture's mean luminance (0..255) over a grid of cells: small enough to post, fine enough
// to tell the split view's halves apart.
const cellColumns = 24;
const cellRows = 16;
function meanCells(rgba, width, height) {
  const sums = new Float64Array(cellColumns * cellRows);
  const counts = new Float64Array(cellColumns * cellRows);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const cell = Math.floor((y * cellRows) / height) * cellColumns + Math.floor((x * cellColumns) / width);
      const i = 4 * (y * width + x);
      sums[cell] += 0.2126 * rgba[i] + 0.7152 * rgba[i + 1] + 0.0722 * rgba[i + 2];
      counts[cell] += 1;
    }
  }
  return { columns: cellColumns, rows: cellRows, values: Array.from(sums, (sum, i) => sum / counts[i]) };
}

async function harnessStep() {
  const frame = document.getElementById('harness');
  await new Promise((resolve, reject) => {
    frame.onload = resolve;
    frame.onerror = reject;
    frame.src = manifest.harness;
  });
  const view = frame.contentWindow.specaaWeb;
  if (!view) return { exception: 'harness/web did not define window.specaaWeb' };
  const status = await view.ready;
  const captures = [];
  for (const backend of status.backends) {
    for (const variant of manifest.harnessVariants) {
      for (const split of [false, true]) {
        const capture = await view.capture({ backend, variant, split, scene: manifest.harnessScene });
        const name = `harness-${backend}-${variant}${split ? '-split' : ''}`;
        const png = await (await fetch(capture.dataUrl)).blob();
        await fetch(`/__check/screenshot/${browser}/${name}`, { method: 'POST', body: png });
        captures.push({ name, backend, variant, split, cells: meanCells(capture.rgba, capture.width, capture.height) });
      }
    }
  }
  const readouts = {};
  for (const backend of status.backends) {
    await view.capture({ backend, variant: 'isotropic', split: true, scene: manifest.harnessScene });
    readouts[backend] = await view.readout(10);
  }
  return { status: { backends: status.backends, probe: status.probe, errors: status.errors }, captures, readouts };
}

// ---------------------------------------------------------------------------------------------

await step('webgl2Steps', webgl2Steps);
await step('three', threeStep);
await step('webgpuSteps', webgpuSteps);
await step('harness', harnessStep);
await post('result', JSON.stringify(report));
