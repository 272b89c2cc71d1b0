// The fragment and compute pass shaders (harness/conform/shaders), carried in the binary by
// cmake/embed_text.py: conform runs them against any --shader-root, a single-file tree included.
// Each is the file's whole text; the passes add their constants (withConstants) and replace the
// values marker (withPassValues).
#pragma once

namespace specaa::passshaders {

extern const char* const kFullscreenTriangleVert; // fullscreen_triangle.vert: GLSL
extern const char* const kFragmentFormsGlsl;      // fragment_forms.frag
extern const char* const kFragmentFormsHlsl;      // fragment_forms.hlsl
extern const char* const kFragmentFormsWgsl;      // fragment_forms.wgsl
extern const char* const kComputeFormsGlsl;       // compute_forms.comp
extern const char* const kComputeFormsHlsl;       // compute_forms.hlsl

} // namespace specaa::passshaders
