// harness/web's WebGPU backend: one render pipeline per variant (created on first use; its
// compilation messages become the error), the same Params block as a uniform buffer.
import { wgslModule, wgslProbe, derivativeMode } from './shaders.js';
import { paramNames, halfBits } from './scenes.js';

async function moduleOrError(device, code) {
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  const errors = info.messages.filter((m) => m.type === 'error');
  if (errors.length) throw new Error(`WGSL: ${errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join('; ')}`);
  return module;
}

async function measureProbe(device) {
  const module = await moduleOrError(device, wgslProbe);
  const pipeline = await device.createRenderPipelineAsync({
    layout: 'auto',
    vertex: { module, entryPoint: 'vertexMain' },
    fragment: { module, entryPoint: 'fragmentMain', targets: [{ format: 'rgba32float' }] },
  });
  const texture = device.createTexture({ size: [8, 8], format: 'rgba32float', usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC });
  const buffer = device.createBuffer({ size: 256 * 8, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginRenderPass({ colorAttachments: [{ view: texture.createView(), loadOp: 'clear', storeOp: 'store' }] });
  pass.setPipeline(pipeline);
  pass.draw(3);
  pass.end();
  encoder.copyTextureToBuffer({ texture }, { buffer, bytesPerRow: 256 }, [8, 8]);
  device.queue.submit([encoder.finish()]);
  await buffer.mapAsync(GPUMapMode.READ);
  const rows = new Float32Array(buffer.getMappedRange());
  const pixels = new Float32Array(8 * 8 * 4);
  for (let row = 0; row < 8; row++) pixels.set(rows.subarray(row * 64, row * 64 + 32), row * 32);
  buffer.unmap();
  return `dpdx ${derivativeMode(pixels, 8, 8, 0)}, dpdy ${derivativeMode(pixels, 8, 8, 1)}; `
       + `dpdxFine ${derivativeMode(pixels, 8, 8, 2)}, dpdyFine ${derivativeMode(pixels, 8, 8, 3)}`;
}

export async function createWebgpuRenderer(canvas, wgslCore, wgslFragment, normalMapLevels) {
  if (!navigator.gpu) throw new Error('WebGPU is not available (navigator.gpu is undefined)');
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('WebGPU: requestAdapter() resolved to null');
  const device = await adapter.requestDevice();
  const context = canvas.getContext('webgpu');
  const format = navigator.gpu.getPreferredCanvasFormat();
  context.configure({ device, format, alphaMode: 'opaque' });

  const size = normalMapLevels[0].size;
  const normalMap = device.createTexture({
    size: [size, size], format: 'rgba16float', mipLevelCount: normalMapLevels.length,
    usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST,
  });
  normalMapLevels.forEach((level, mipLevel) => {
    device.queue.writeTexture({ texture: normalMap, mipLevel }, Uint16Array.from(level.data, halfBits),
      { bytesPerRow: level.size * 8 }, [level.size, level.size]);
  });
  const sampler = device.createSampler({
    addressModeU: 'repeat', addressModeV: 'repeat', magFilter: 'linear', minFilter: 'linear', mipmapFilter: 'linear',
  });
  const uniforms = device.createBuffer({ size: paramNames.length * 16, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
  const info = adapter.info || {};
  const probe = await measureProbe(device);

  const pipelines = new Map();
  const pipelineFor = async (variant) => {
    if (!pipelines.has(variant.id)) {
      const module = await moduleOrError(device, wgslModule(wgslCore, wgslFragment, variant));
      const pipeline = await device.createRenderPipelineAsync({
        layout: 'auto',
        vertex: { module, entryPoint: 'vertexMain' },
        fragment: { module, entryPoint: 'fragmentMain', targets: [{ format }] },
      });
      const bindGroup = device.createBindGroup({
        layout: pipeline.getBindGroupLayout(0),
        entries: [
          { binding: 0, resource: { buffer: uniforms } },
          { binding: 1, resource: normalMap.createView() },
          { binding: 2, resource: sampler },
        ],
      });
      pipelines.set(variant.id, { pipeline, bindGroup });
    }
    return pipelines.get(variant.id);
  };

  let lastMilliseconds = null;
  return {
    name: 'webgpu',
    description: `WebGPU: ${[info.vendor, info.architecture, info.description].filter(Boolean).join(' ') || 'adapter'}`,
    probe,
    prepare: (variant) => pipelineFor(variant),
    // Draws one frame into the canvas (prepare the variant first); the time to the queue's
    // completion arrives with the next frame's readout.
    render(variant, params) {
      const { pipeline, bindGroup } = pipelines.get(variant.id);
      const started = performance.now();
      device.queue.writeBuffer(uniforms, 0, params);
      const encoder = device.createCommandEncoder();
      const pass = encoder.beginRenderPass({
        colorAttachments: [{ view: context.getCurrentTexture().createView(), loadOp: 'clear', storeOp: 'store', clearValue: [0, 0, 0, 1] }],
      });
      pass.setPipeline(pipeline);
      pass.setBindGroup(0, bindGroup);
      pass.draw(3);
      pass.end();
      device.queue.submit([encoder.finish()]);
      device.queue.onSubmittedWorkDone().then(() => { lastMilliseconds = performance.now() - started; });
      return { milliseconds: lastMilliseconds, gpuMilliseconds: null };
    },
  };
}
