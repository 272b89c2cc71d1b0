// harness/web's WebGL 2 backend: one program per variant (compiled on first use), one full-screen
// triangle per frame, the normal map as an rgba16f mip chain.
import { glslFragment, glslVertex, glslProbe, derivativeMode } from './shaders.js';
import { paramNames, halfBits } from './scenes.js';

export async function createWebgl2Renderer(canvas, paste, normalMapLevels) {
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: false });
  if (!gl) throw new Error('WebGL 2 is not available');
  const debugInfo = gl.getExtension('WEBGL_debug_renderer_info');
  const rendererName = debugInfo ? gl.getParameter(debugInfo.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  const timer = gl.getExtension('EXT_disjoint_timer_query_webgl2');

  const compile = (vertexSource, fragmentSource) => {
    const program = gl.createProgram();
    for (const [type, source] of [[gl.VERTEX_SHADER, vertexSource], [gl.FRAGMENT_SHADER, fragmentSource]]) {
      const shader = gl.createShader(type);
      gl.shaderSource(shader, source);
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`GLSL: ${gl.getShaderInfoLog(shader)}`);
      gl.attachShader(program, shader);
    }
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`GLSL link: ${gl.getProgramInfoLog(program)}`);
    return program;
  };

  const normalMap = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, normalMap);
  normalMapLevels.forEach((level, i) => {
    const bits = Uint16Array.from(level.data, halfBits);
    gl.texImage2D(gl.TEXTURE_2D, i, gl.RGBA16F, level.size, level.size, 0, gl.RGBA, gl.HALF_FLOAT, bits);
  });
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.REPEAT);

  // The derivative probe, into an 8x8 float target (needs EXT_color_buffer_float).
  let probe = 'not measured: no EXT_color_buffer_float';
  if (gl.getExtension('EXT_color_buffer_float')) {
    const program = compile(glslVertex, glslProbe);
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, 8, 8);
    const framebuffer = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    gl.viewport(0, 0, 8, 8);
    gl.useProgram(program);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    const pixels = new Float32Array(8 * 8 * 4);
    gl.readPixels(0, 0, 8, 8, gl.RGBA, gl.FLOAT, pixels);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    probe = `dFdx ${derivativeMode(pixels, 8, 8, 0)}, dFdy ${derivativeMode(pixels, 8, 8, 1)}`;
  }

  const programs = new Map();
  const programFor = (variant) => {
    if (!programs.has(variant.id)) {
      const program = compile(glslVertex, glslFragment(paste, variant));
      const locations = paramNames.map((name) => gl.getUniformLocation(program, `params.${name}`));
      programs.set(variant.id, { program, locations, normalMap: gl.getUniformLocation(program, 'normalMap') });
    }
    return programs.get(variant.id);
  };

  let pendingQuery = null;
  let gpuMilliseconds = null;
  return {
    name: 'webgl2',
    description: `WebGL 2: ${rendererName}`,
    probe,
    prepare: (variant) => programFor(variant),
    // Draws one frame; returns the milliseconds until the frame was complete (a one-pixel readback
    // waits for it) and the GPU timer's last result where EXT_disjoint_timer_query_webgl2 exists.
    render(variant, params) {
      const started = performance.now();
      const { program, locations, normalMap: mapLocation } = programFor(variant);
      gl.viewport(0, 0, canvas.width, canvas.height);
      gl.useProgram(program);
      locations.forEach((location, i) => gl.uniform4fv(location, params.subarray(4 * i, 4 * i + 4)));
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, normalMap);
      gl.uniform1i(mapLocation, 0);
      if (timer && pendingQuery && gl.getQueryParameter(pendingQuery, gl.QUERY_RESULT_AVAILABLE)) {
        if (!gl.getParameter(timer.GPU_DISJOINT_EXT)) gpuMilliseconds = gl.getQueryParameter(pendingQuery, gl.QUERY_RESULT) / 1e6;
        gl.deleteQuery(pendingQuery);
        pendingQuery = null;
      }
      const query = timer && !pendingQuery ? gl.createQuery() : null;
      if (query) gl.beginQuery(timer.TIME_ELAPSED_EXT, query);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      if (query) {
        gl.endQuery(timer.TIME_ELAPSED_EXT);
        pendingQuery = query;
      }
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      return { milliseconds: performance.now() - started, gpuMilliseconds };
    },
  };
}
