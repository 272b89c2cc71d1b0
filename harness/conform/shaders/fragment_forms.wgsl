// specaa conform, the fragment-form pass in WGSL: fragment_forms.frag's surface and calls, with the
// Default forms where GLSL takes the short overloads. WGSL has no #define: the pass's constants come
// as `const` declarations after the text, the #include lines as the paste of those files, and the
// values array's marker is replaced as in the other languages.
#include "specaa.wgsl"
#include "specaa_fragment.wgsl"
@group(0) @binding(0) var<storage, read_write> specaaPixels: array<f32>;
@fragment
fn main(@builtin(position) position: vec4f) {
    let fragCoord = position.xy;
    let frequency = vec2f(0.29, 0.19);
    let amplitude = 2.5;
    let phase = fragCoord * frequency;
    let slope = amplitude * frequency * vec2f(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    let normalWS = normalize(vec3f(-slope, 1.0));
    let tangentWS = normalize(vec3f(1.0, 0.0, slope.x));
    let bitangentWS = cross(normalWS, tangentWS);
    let halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3f(0.0, 0.0, 1.0), normalize(vec3f(0.3, 0.2, 1.0)));
    let anisotropic = specaaFilterAnisotropicFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    let axisAligned = specaaFilterAxisAlignedFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    let anisotropicStable = specaaFilterAnisotropicStableFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    let axisAlignedStable = specaaFilterAxisAlignedStableFragmentDefault(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS);
    let kaplanyan = specaaFilterKaplanyan2016FragmentDefault(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS);
    let isotropic = specaaFilterIsotropicFragmentDefault(ALPHA2, normalWS);
    let maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    let sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    let deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    let normalMapped = specaaFilterIsotropicNormalMappedFragmentDefault(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    let anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, mat2x2f(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    var values = array<f32, STRIDE>(SPECAA_PASS_VALUES);
    let base = (u32(fragCoord.y) * SIZE + u32(fragCoord.x)) * u32(STRIDE);
    for (var i = 0u; i < u32(STRIDE); i++) {
        specaaPixels[base + i] = values[i];
    }
}
