// harness/web: the shipped filters, the engines' peers and no filtering on specaa trade's analytic
// scenes, live, through the WebGL 2 paste and the WGSL modules as they ship (fetched, not copied).
// window.specaaWeb lets tests/web/check.js drive the same controls a person uses and capture the
// canvas.
import { scenes, packParams, makeNormalMap, scenePerceptualRoughness } from './scenes.js';
import { variants } from './shaders.js';
import { createWebgl2Renderer } from './webgl2.js';
import { createWebgpuRenderer } from './webgpu.js';

const SIGMA2_JCGT2021 = 1 / (2 * Math.PI); // SPECAA_SIGMA2_JCGT2021, the shipped default
const KAPPA_DEFAULT = 0.18;                // SPECAA_KAPPA_DEFAULT

const element = (id) => document.getElementById(id);
const controls = {
  backend: element('backend'), scene: element('scene'), variant: element('variant'),
  roughness: element('roughness'), sigma2: element('sigma2'), kappa: element('kappa'),
  split: element('split'), splitPosition: element('split-position'), animate: element('animate'),
};
const canvases = { webgl2: element('canvas-webgl2'), webgpu: element('canvas-webgpu') };
const errors = [];

// ?size=WxH fixes the canvas size (the browser check uses a small one); ?scene=, ?variant=,
// ?backend= and ?split=0.5 pick the starting controls (a link shows a setting).
const query = new URLSearchParams(location.search);
const requestedSize = query.get('size');
if (requestedSize) {
  const [width, height] = requestedSize.split('x').map(Number);
  for (const canvas of Object.values(canvases)) Object.assign(canvas, { width, height });
}

const text = async (path) => {
  const response = await fetch(new URL(path, import.meta.url));
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status} (serve the repository root: docs/web.md)`);
  return response.text();
};

function fillSelect(select, items) {
  for (const item of items) select.append(new Option(item.label, item.id));
}

function fillVariants() {
  const groups = { none: 'no filtering', shipped: 'specaa (shipped)', peer: 'engines (peers, docs/trade.md)' };
  for (const [group, label] of Object.entries(groups)) {
    const optgroup = document.createElement('optgroup');
    optgroup.label = label;
    for (const variant of variants.filter((v) => v.group === group)) optgroup.append(new Option(`${variant.id}: ${variant.label}`, variant.id));
    controls.variant.append(optgroup);
  }
}

const state = {
  backend: 'webgl2', scene: scenes[0], variant: variants[1],
  perceptualRoughness: scenePerceptualRoughness(scenes[0]), sigma2: SIGMA2_JCGT2021, kappa: KAPPA_DEFAULT,
  split: false, splitPosition: 0.5, animate: true,
};

function showValues() {
  element('roughness-value').value = `${state.perceptualRoughness.toFixed(3)} (alpha ${(state.perceptualRoughness ** 2).toFixed(4)})`;
  element('sigma2-value').value = state.sigma2.toFixed(3);
  element('kappa-value').value = state.kappa.toFixed(3);
}

// Reads every control into the state (one handler for all: the controls are the only input).
function readControls() {
  const scene = scenes.find((s) => s.id === controls.scene.value);
  if (scene !== state.scene) {
    state.scene = scene;
    controls.roughness.value = scenePerceptualRoughness(scene);
  }
  state.backend = controls.backend.value;
  state.variant = variants.find((v) => v.id === controls.variant.value);
  state.perceptualRoughness = Number(controls.roughness.value);
  state.sigma2 = Number(controls.sigma2.value);
  state.kappa = Number(controls.kappa.value);
  state.split = controls.split.checked;
  state.splitPosition = Number(controls.splitPosition.value);
  state.animate = controls.animate.checked;
  for (const [name, canvas] of Object.entries(canvases)) canvas.hidden = name !== state.backend;
  showValues();
}

function paramsFor(time) {
  const canvas = canvases[state.backend];
  return packParams(state.scene, {
    perceptualRoughness: state.perceptualRoughness, sigma2: state.sigma2, kappa: state.kappa,
    split: state.split ? state.splitPosition : null, time,
  }, canvas.width, canvas.height);
}

const renderers = {};
const frameMilliseconds = {}; // per backend: a running mean of the time to a finished frame
let framesDrawn = 0;

function showRenderer() {
  const renderer = renderers[state.backend];
  element('device').textContent = renderer ? renderer.description : `${state.backend}: not available`;
  element('probe').textContent = renderer ? `${renderer.probe}` : '–';
}

async function drawFrame(time) {
  const renderer = renderers[state.backend];
  if (!renderer) return;
  await renderer.prepare(state.variant);
  const timing = renderer.render(state.variant, paramsFor(time));
  framesDrawn += 1;
  const mean = frameMilliseconds[state.backend];
  if (timing.milliseconds !== null) frameMilliseconds[state.backend] = mean === undefined ? timing.milliseconds : 0.9 * mean + 0.1 * timing.milliseconds;
  const gpu = timing.gpuMilliseconds !== null ? `; GPU timer ${timing.gpuMilliseconds.toFixed(1)} ms` : '';
  const canvas = canvases[state.backend];
  element('frame-time').textContent = frameMilliseconds[state.backend] === undefined ? '–'
    : `${frameMilliseconds[state.backend].toFixed(1)} ms to a finished frame (${canvas.width}×${canvas.height})${gpu}`;
}

let dirty = true;
let drawing = false;
function tick(now) {
  if ((dirty || state.animate) && !drawing) {
    dirty = false;
    drawing = true;
    drawFrame(state.animate ? now / 1000 : 0)
      .then(() => { element('status').textContent = 'running'; })
      .catch((error) => { element('status').textContent = String(error.message || error); errors.push(String(error.message || error)); })
      .finally(() => { drawing = false; });
  }
  requestAnimationFrame(tick);
}

// Sets a control as a person would (value, then a change event) and returns once applied.
function setControl(control, value) {
  if (control.type === 'checkbox') control.checked = value;
  else control.value = value;
  control.dispatchEvent(new Event('change', { bubbles: true }));
}

// The starting controls from the query (?backend=, ?scene=, ?variant=, ?split=).
function applyQuery(backend) {
  controls.backend.value = backend;
  if (scenes.some((s) => s.id === query.get('scene'))) controls.scene.value = query.get('scene');
  if (variants.some((v) => v.id === query.get('variant'))) controls.variant.value = query.get('variant');
  if (query.has('split')) {
    controls.split.checked = true;
    controls.splitPosition.value = Number(query.get('split'));
  }
  readControls();
  showRenderer();
  dirty = true;
}

async function start() {
  fillSelect(controls.scene, scenes);
  fillVariants();
  controls.variant.value = state.variant.id;
  controls.roughness.value = state.perceptualRoughness;
  controls.sigma2.value = state.sigma2;
  controls.kappa.value = state.kappa;
  element('controls').addEventListener('change', () => { readControls(); showRenderer(); dirty = true; });
  element('controls').addEventListener('input', () => { readControls(); dirty = true; });

  const normalMapLevels = makeNormalMap();
  const [paste, wgslCore, wgslFragment] = await Promise.all([
    text('../../single/web/glsl/specaa_fragment.glsl'), text('../../wgsl/specaa.wgsl'), text('../../wgsl/specaa_fragment.wgsl'),
  ]);
  // WebGL 2 first, drawing at once; WebGPU joins the backend list when (and if) its device comes.
  const attempts = {
    webgl2: () => createWebgl2Renderer(canvases.webgl2, paste, normalMapLevels),
    webgpu: () => createWebgpuRenderer(canvases.webgpu, wgslCore, wgslFragment, normalMapLevels),
  };
  for (const [name, create] of Object.entries(attempts)) {
    try {
      renderers[name] = await create();
      controls.backend.append(new Option(renderers[name].description, name));
    } catch (error) {
      const option = new Option(`${name}: ${error.message || error}`, name);
      option.disabled = true;
      controls.backend.append(option);
      continue;
    }
    const first = Object.keys(renderers).length === 1;
    if (first || query.get('backend') === name) applyQuery(name);
    if (first) requestAnimationFrame(tick);
  }
  const backends = Object.keys(renderers);
  if (!backends.length) throw new Error('neither WebGL 2 nor WebGPU is available');
  return {
    backends,
    probe: Object.fromEntries(backends.map((name) => [name, renderers[name].probe])),
    errors,
  };
}

// For tests/web/check.js: set the controls, draw one still frame and read the canvas in the same
// task (the drawing buffer is still there).
async function capture({ backend, variant, split, scene }) {
  setControl(controls.animate, false);
  setControl(controls.backend, backend);
  setControl(controls.scene, scene);
  setControl(controls.variant, variant);
  setControl(controls.split, split);
  setControl(controls.splitPosition, 0.5);
  const renderer = renderers[backend];
  await renderer.prepare(state.variant);
  renderer.render(state.variant, paramsFor(0));
  const source = canvases[backend];
  const grab = document.createElement('canvas');
  Object.assign(grab, { width: source.width, height: source.height });
  const context = grab.getContext('2d');
  context.drawImage(source, 0, 0);
  const image = context.getImageData(0, 0, grab.width, grab.height);
  return { width: grab.width, height: grab.height, rgba: image.data, dataUrl: grab.toDataURL('image/png') };
}

const ready = start().catch((error) => {
  element('status').textContent = String(error.message || error);
  errors.push(String(error.message || error));
  return { backends: [], probe: {}, errors };
});
// The readout as shown (frame time, device, derivative probe) once a few animated frames have
// finished (at most `seconds`: a loaded machine may take a while).
async function readout(seconds) {
  setControl(controls.animate, true);
  const started = performance.now();
  const framesBefore = framesDrawn;
  while (performance.now() - started < 1000 * seconds) {
    await new Promise((resolve) => setTimeout(resolve, 100));
    if (framesDrawn >= framesBefore + 3 && frameMilliseconds[state.backend] !== undefined) break;
  }
  setControl(controls.animate, false);
  return { frameTime: element('frame-time').textContent, device: element('device').textContent, probe: element('probe').textContent };
}

window.specaaWeb = { ready, capture, readout };
