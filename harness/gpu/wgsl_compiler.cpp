// WGSL to SPIR-V through naga, as wgpu runs it: wgpu-native (the library in PyPI's wgpu wheel,
// which ./bootstrap.sh installs into build/wgpu-venv) validates the module and builds a pipeline
// on its Vulkan backend, and specaa's capture layer (spirv_capture_layer.cpp) records the SPIR-V
// that wgpu hands the Vulkan driver. That module then runs on the harness's own Vulkan device,
// so the WGSL forms go through the same passes, gate and counts as GLSL and HLSL.
//
// WGSL has no #include: a harness wrapper names the files it pastes with `#include "name"` lines,
// which this compiler replaces by the file from the source's include folders (what a user does by
// pasting), keeping a map from the pasted text's lines back to each file's, so that naga's message
// names the file and line.
#include "gpu/compiler.hpp"

#include "common/error.hpp"

#ifdef SPECAA_HAVE_WGPU
#define WGPU_SKIP_DECLARATIONS 1
#include <webgpu.h>
#include <wgpu.h>

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#endif

namespace specaa {

#ifndef SPECAA_HAVE_WGPU

std::vector<std::uint32_t> compileWgslWithNaga(const ShaderSource& source)
{
    throw Error("this build has no WGSL compiler (" + source.name +
                "): run ./bootstrap.sh, which installs the wgpu wheel (wgpu-native with naga) into build/wgpu-venv, then configure again");
}

void checkWgslWithNaga(const ShaderSource& source) { (void)compileWgslWithNaga(source); }

bool wgslHasShaderF16() { return false; }

#else

namespace {

// One pasted file's lines in the text handed to naga.
struct Segment {
    std::string file;
    std::size_t firstLine = 0; // 1-based line in the pasted text
    std::size_t fileLine = 0;  // the file's line there
};

struct PastedSource {
    std::string text;
    std::vector<Segment> segments;

    // "file:line" for a line of the pasted text.
    [[nodiscard]] std::string locate(std::size_t line) const
    {
        const Segment* at = nullptr;
        for (const Segment& segment : segments) {
            if (segment.firstLine <= line) at = &segment;
        }
        if (!at) return "line " + std::to_string(line);
        return at->file + ":" + std::to_string(at->fileLine + (line - at->firstLine));
    }
};

std::string readWholeFile(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Replaces each `#include "name"` line by the named file (found in `dirs`); one level only:
// the shipped WGSL files are self-contained, and a pasted file's own #include is left to naga,
// which rejects it with its line.
PastedSource paste(const ShaderSource& source)
{
    PastedSource out;
    std::size_t line = 1;
    auto append = [&](const std::string& text, const std::string& file, std::size_t fileLine) {
        out.segments.push_back({file, line, fileLine});
        for (char c : text) {
            if (c == '\n') ++line;
        }
        out.text += text;
        if (!text.empty() && text.back() != '\n') {
            out.text += '\n';
            ++line;
        }
    };
    std::istringstream lines(source.text);
    std::string current;
    std::size_t sourceLine = 0;
    std::string pending;
    std::size_t pendingLine = 1;
    while (std::getline(lines, current)) {
        ++sourceLine;
        const std::string directive = "#include \"";
        if (current.rfind(directive, 0) == 0 && current.size() > directive.size() + 1 && current.back() == '"') {
            append(pending, source.name, pendingLine);
            pending.clear();
            const std::string name = current.substr(directive.size(), current.size() - directive.size() - 1);
            std::filesystem::path found;
            for (const std::filesystem::path& dir : source.includeDirs) {
                std::error_code error;
                if (std::filesystem::is_regular_file(dir / name, error)) {
                    found = dir / name;
                    break;
                }
            }
            if (found.empty()) throw Error("shader compile error: " + source.name + ":" + std::to_string(sourceLine) + ": cannot find " + name);
            append(readWholeFile(found), found.string(), 1);
            pendingLine = sourceLine + 1;
        } else {
            pending += current + "\n";
        }
    }
    append(pending, source.name, pendingLine);
    return out;
}

std::string viewText(WGPUStringView view)
{
    if (!view.data) return "";
    if (view.length == WGPU_STRLEN) return std::string(view.data);
    return std::string(view.data, view.length);
}
WGPUStringView viewOf(const std::string& text) { return WGPUStringView{text.data(), text.size()}; }

// wgpu-native's entry points, from the wheel's library (dlopen: a missing or broken wheel is one
// line at run time, not a failed start of every command).
struct Wgpu {
    void* library = nullptr;
    WGPUProcCreateInstance createInstance = nullptr;
    WGPUProcInstanceRequestAdapter instanceRequestAdapter = nullptr;
    WGPUProcInstanceProcessEvents instanceProcessEvents = nullptr;
    WGPUProcAdapterRequestDevice adapterRequestDevice = nullptr;
    WGPUProcAdapterHasFeature adapterHasFeature = nullptr;
    WGPUProcDeviceCreateShaderModule deviceCreateShaderModule = nullptr;
    WGPUProcShaderModuleRelease shaderModuleRelease = nullptr;
    WGPUProcDeviceCreateComputePipeline deviceCreateComputePipeline = nullptr;
    WGPUProcComputePipelineRelease computePipelineRelease = nullptr;
    WGPUProcDeviceCreateRenderPipeline deviceCreateRenderPipeline = nullptr;
    WGPUProcRenderPipelineRelease renderPipelineRelease = nullptr;
    WGPUProcDevicePushErrorScope devicePushErrorScope = nullptr;
    WGPUProcDevicePopErrorScope devicePopErrorScope = nullptr;

    void* captureLayer = nullptr;
    void (*captureArm)(int) = nullptr;
    std::size_t (*captureCount)() = nullptr;
    std::size_t (*captureModule)(std::size_t, std::uint32_t*, std::size_t) = nullptr;

    WGPUProcDeviceRelease deviceRelease = nullptr;
    WGPUProcAdapterRelease adapterRelease = nullptr;
    WGPUProcInstanceRelease instanceRelease = nullptr;

    WGPUInstance instance = nullptr;
    WGPUAdapter adapter = nullptr;
    WGPUDevice device = nullptr;
    bool hasF16 = false;

    // Released at exit, so that wgpu destroys its Vulkan device and the driver frees what it holds
    // (LeakSanitizer would report the driver's objects otherwise).
    ~Wgpu()
    {
        if (device) deviceRelease(device);
        if (adapter) adapterRelease(adapter);
        if (instance) instanceRelease(instance);
    }
};

template <class T> void load(void* library, T& function, const char* name)
{
    function = reinterpret_cast<T>(dlsym(library, name));
    if (!function) throw Error(std::string("the WGSL compiler's library ") + SPECAA_WGPU_LIBRARY + " lacks " + name);
}

#if defined(__SANITIZE_ADDRESS__)
// As pinLoadedLibraries in device.cpp: keep the drivers wgpu's instance loaded mapped to exit, so
// that their globals stay LeakSanitizer roots after wgpu's instance is released (a command without
// a harness device, such as specaa cost, loads them only here).
void pinLibrariesLoadedByWgpu()
{
    dl_iterate_phdr(
        [](dl_phdr_info* library, std::size_t, void*) {
            if (library->dlpi_name && *library->dlpi_name) (void)dlopen(library->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
}
#endif

// Polls wgpu until `done` (a callback's flag) is set; a call that never answers is an error, not a
// success. Callbacks write into static storage, so that one answering after this gives up writes
// into nothing freed.
void processEventsUntil(const Wgpu& wgpu, const bool& done, const char* what)
{
    for (int i = 0; i < 100000 && !done; ++i) wgpu.instanceProcessEvents(wgpu.instance);
    if (!done) throw Error(std::string("the WGSL compiler (wgpu-native) did not answer ") + what);
}

Wgpu& wgpuOnce()
{
    static std::once_flag once;
    static Wgpu wgpu;
    static std::string failure;
    std::call_once(once, [] {
        try {
            wgpu.library = dlopen(SPECAA_WGPU_LIBRARY, RTLD_NOW | RTLD_LOCAL);
            if (!wgpu.library) throw Error(std::string("cannot load the WGSL compiler (wgpu-native): ") + dlerror() + " (run ./bootstrap.sh)");
            load(wgpu.library, wgpu.createInstance, "wgpuCreateInstance");
            load(wgpu.library, wgpu.instanceRequestAdapter, "wgpuInstanceRequestAdapter");
            load(wgpu.library, wgpu.instanceProcessEvents, "wgpuInstanceProcessEvents");
            load(wgpu.library, wgpu.adapterRequestDevice, "wgpuAdapterRequestDevice");
            load(wgpu.library, wgpu.adapterHasFeature, "wgpuAdapterHasFeature");
            load(wgpu.library, wgpu.deviceCreateShaderModule, "wgpuDeviceCreateShaderModule");
            load(wgpu.library, wgpu.shaderModuleRelease, "wgpuShaderModuleRelease");
            load(wgpu.library, wgpu.deviceCreateComputePipeline, "wgpuDeviceCreateComputePipeline");
            load(wgpu.library, wgpu.computePipelineRelease, "wgpuComputePipelineRelease");
            load(wgpu.library, wgpu.deviceCreateRenderPipeline, "wgpuDeviceCreateRenderPipeline");
            load(wgpu.library, wgpu.renderPipelineRelease, "wgpuRenderPipelineRelease");
            load(wgpu.library, wgpu.devicePushErrorScope, "wgpuDevicePushErrorScope");
            load(wgpu.library, wgpu.devicePopErrorScope, "wgpuDevicePopErrorScope");
            load(wgpu.library, wgpu.deviceRelease, "wgpuDeviceRelease");
            load(wgpu.library, wgpu.adapterRelease, "wgpuAdapterRelease");
            load(wgpu.library, wgpu.instanceRelease, "wgpuInstanceRelease");

            // The capture layer, enabled for wgpu's instance only: the loader reads these
            // variables when an instance is created, and the harness's own instance predates or
            // follows this one without them.
            const std::filesystem::path layerLibrary = std::filesystem::path(SPECAA_CAPTURE_LAYER_DIR) / "libspecaa_spirv_capture.so";
            wgpu.captureLayer = dlopen(layerLibrary.c_str(), RTLD_NOW | RTLD_GLOBAL);
            if (!wgpu.captureLayer) throw Error("cannot load the SPIR-V capture layer " + layerLibrary.string() + ": " + dlerror());
            load(wgpu.captureLayer, wgpu.captureArm, "specaaCaptureArm");
            load(wgpu.captureLayer, wgpu.captureCount, "specaaCaptureCount");
            load(wgpu.captureLayer, wgpu.captureModule, "specaaCaptureModule");
            const char* oldAdd = std::getenv("VK_ADD_LAYER_PATH");
            const char* oldLayers = std::getenv("VK_INSTANCE_LAYERS");
            const std::string savedAdd = oldAdd ? oldAdd : "", savedLayers = oldLayers ? oldLayers : "";
            setenv("VK_ADD_LAYER_PATH", (std::string(SPECAA_CAPTURE_LAYER_DIR) + (oldAdd ? std::string(":") + oldAdd : "")).c_str(), 1);
            // wgpu looks for a Wayland display; without XDG_RUNTIME_DIR libwayland prints an error
            // line for the failed connection, which an absolute (absent) display path avoids.
            const bool quietWayland = !std::getenv("XDG_RUNTIME_DIR") && !std::getenv("WAYLAND_DISPLAY");
            if (quietWayland) setenv("WAYLAND_DISPLAY", "/nonexistent/specaa-no-wayland", 1);
            setenv("VK_INSTANCE_LAYERS", (std::string("VK_LAYER_SPECAA_spirv_capture") + (oldLayers ? std::string(":") + oldLayers : "")).c_str(), 1);

            WGPUInstanceExtras extras{};
            extras.chain.sType = static_cast<WGPUSType>(WGPUSType_InstanceExtras);
            extras.backends = WGPUInstanceBackend_Vulkan;
            extras.flags = WGPUInstanceFlag_Empty;
            WGPUInstanceDescriptor instanceDescriptor{};
            instanceDescriptor.nextInChain = &extras.chain;
            wgpu.instance = wgpu.createInstance(&instanceDescriptor);

            struct Request {
                bool done = false;
                WGPUAdapter adapter = nullptr;
                WGPUDevice device = nullptr;
                std::string message;
            };
            static Request request; // once per process; static for callbacks that answer late
            WGPURequestAdapterOptions adapterOptions{};
            adapterOptions.featureLevel = WGPUFeatureLevel_Core;
            adapterOptions.backendType = WGPUBackendType_Vulkan;
            WGPURequestAdapterCallbackInfo adapterCallback{};
            adapterCallback.mode = WGPUCallbackMode_AllowSpontaneous;
            adapterCallback.callback = [](WGPURequestAdapterStatus status, WGPUAdapter adapter, WGPUStringView message, void* user, void*) {
                auto* r = static_cast<Request*>(user);
                if (status == WGPURequestAdapterStatus_Success)
                    r->adapter = adapter;
                else
                    r->message = viewText(message);
                r->done = true;
            };
            adapterCallback.userdata1 = &request;
            if (wgpu.instance) {
                wgpu.instanceRequestAdapter(wgpu.instance, &adapterOptions, adapterCallback);
                processEventsUntil(wgpu, request.done, "its adapter request");
            }
            if (quietWayland) unsetenv("WAYLAND_DISPLAY");
            if (oldAdd)
                setenv("VK_ADD_LAYER_PATH", savedAdd.c_str(), 1);
            else
                unsetenv("VK_ADD_LAYER_PATH");
            if (oldLayers)
                setenv("VK_INSTANCE_LAYERS", savedLayers.c_str(), 1);
            else
                unsetenv("VK_INSTANCE_LAYERS");
            if (!request.adapter)
                throw Error("the WGSL compiler (wgpu-native) found no Vulkan adapter" + (request.message.empty() ? "" : ": " + request.message));
            wgpu.adapter = request.adapter;
#if defined(__SANITIZE_ADDRESS__)
            pinLibrariesLoadedByWgpu();
#endif

            // shader-f16 where the adapter has it (lavapipe does): the f16 forms need it to compile.
            wgpu.hasF16 = wgpu.adapterHasFeature(request.adapter, WGPUFeatureName_ShaderF16);
            const WGPUFeatureName f16 = WGPUFeatureName_ShaderF16;
            WGPUDeviceDescriptor deviceDescriptor{};
            deviceDescriptor.requiredFeatureCount = wgpu.hasF16 ? 1 : 0;
            deviceDescriptor.requiredFeatures = &f16;
            deviceDescriptor.uncapturedErrorCallbackInfo.callback = [](WGPUDevice const*, WGPUErrorType, WGPUStringView, void*, void*) {
                // Every call that can fail runs inside an error scope; nothing reaches here.
            };
            WGPURequestDeviceCallbackInfo deviceCallback{};
            deviceCallback.mode = WGPUCallbackMode_AllowSpontaneous;
            deviceCallback.callback = [](WGPURequestDeviceStatus status, WGPUDevice device, WGPUStringView message, void* user, void*) {
                auto* r = static_cast<Request*>(user);
                if (status == WGPURequestDeviceStatus_Success)
                    r->device = device;
                else
                    r->message = viewText(message);
                r->done = true;
            };
            deviceCallback.userdata1 = &request;
            request.done = false;
            wgpu.adapterRequestDevice(request.adapter, &deviceDescriptor, deviceCallback);
            processEventsUntil(wgpu, request.done, "its device request");
            if (!request.device) throw Error("the WGSL compiler (wgpu-native) could not open its device: " + request.message);
            wgpu.device = request.device;
        } catch (const Error& error) {
            failure = error.what();
        }
    });
    if (!failure.empty()) throw Error(failure);
    return wgpu;
}

// Error scopes are the device's, so one module at a time goes through them (and the capture).
std::mutex& wgpuMutex()
{
    static std::mutex mutex;
    return mutex;
}

// The first error of an error scope, or "" for none.
std::string popErrorScope(const Wgpu& wgpu)
{
    struct Popped {
        bool done = false;
        std::string message;
    };
    static Popped popped; // one scope at a time (wgpuMutex); static for a callback that answers late
    popped = Popped{};
    WGPUPopErrorScopeCallbackInfo callback{};
    callback.mode = WGPUCallbackMode_AllowSpontaneous;
    callback.callback = [](WGPUPopErrorScopeStatus status, WGPUErrorType type, WGPUStringView message, void* user, void*) {
        auto* p = static_cast<Popped*>(user);
        if (status != WGPUPopErrorScopeStatus_Success)
            p->message = "error scope lost";
        else if (type != WGPUErrorType_NoError)
            p->message = viewText(message).empty() ? "unknown wgpu error" : viewText(message);
        p->done = true;
    };
    callback.userdata1 = &popped;
    wgpu.devicePopErrorScope(wgpu.device, callback);
    processEventsUntil(wgpu, popped.done, "an error scope");
    return popped.message;
}

// naga's error as "file:line: message": wgpu-native has no compilation info (the call is
// unimplemented there), so the line comes from the error text's location ("wgsl:LINE:COLUMN",
// lines of the pasted text, mapped back to the file); the text is flattened to one line, its
// source excerpt dropped.
std::string compileErrorLine(const PastedSource& pasted, const std::string& error)
{
    std::string where;
    const std::size_t at = error.find("wgsl:");
    if (at != std::string::npos) {
        std::size_t line = 0, i = at + 5;
        while (i < error.size() && error[i] >= '0' && error[i] <= '9' && line < 100000000)
            line = line * 10 + static_cast<std::size_t>(error[i++] - '0');
        if (line > 0) where = pasted.locate(line) + ": ";
    }
    // The message proper: up to the excerpt (the box-drawing location line).
    std::string message = error.substr(0, error.find("\xe2\x94\x8c")); // U+250C, where the excerpt starts
    // wgpu wraps naga's message in "Validation Error Caused by: In ..., label = '...' Shader '...' ":
    // keep what follows the shader's name.
    const std::size_t shader = message.find("Shader '");
    if (shader != std::string::npos) {
        const std::size_t close = message.find('\'', shader + 8);
        if (close != std::string::npos) message = message.substr(close + 1);
    }
    std::string flat;
    for (char c : message) {
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
        if (c != ' ' || (!flat.empty() && flat.back() != ' ')) flat += c;
    }
    while (!flat.empty() && flat.back() == ' ') flat.pop_back();
    return boundedLine(where + flat);
}

// Execution model of a module's first OpEntryPoint (4 Fragment, 5 GLCompute), or -1.
int executionModel(const std::vector<std::uint32_t>& words)
{
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, opcode = words[i] & 0xffff;
        if (count == 0) break;
        if (opcode == 15 && i + 1 < words.size()) return static_cast<int>(words[i + 1]); // OpEntryPoint
        i += count;
    }
    return -1;
}

} // namespace

std::vector<std::uint32_t> compileWgslWithNaga(const ShaderSource& source)
{
    if (source.stage != Stage::Compute && source.stage != Stage::Fragment) {
        throw Error("the WGSL compiler builds compute and fragment shaders only (" + source.name + ")");
    }
    Wgpu& wgpu = wgpuOnce();
    const PastedSource pasted = paste(source);
    if (pasted.text.find("enable f16;") != std::string::npos && !wgpu.hasF16) {
        throw Error("the WGSL compiler's adapter lacks shader-f16, which " + source.name + " enables");
    }
    // The fragment pass needs a vertex stage for wgpu's pipeline; naga writes one SPIR-V module per
    // entry point, and only the fragment one is kept.
    std::string text = pasted.text;
    if (source.stage == Stage::Fragment) {
        text += "@vertex fn specaaCaptureVertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {\n"
                "    return vec4f(f32(index & 1u), f32(index >> 1u), 0.0, 1.0);\n}\n";
    }

    std::lock_guard lock(wgpuMutex()); // one capture at a time
    WGPUShaderSourceWGSL wgsl{};
    wgsl.chain.sType = WGPUSType_ShaderSourceWGSL;
    wgsl.code = viewOf(text);
    WGPUShaderModuleDescriptor moduleDescriptor{};
    moduleDescriptor.nextInChain = &wgsl.chain;
    moduleDescriptor.label = viewOf(source.name);
    wgpu.devicePushErrorScope(wgpu.device, WGPUErrorFilter_Validation);
    WGPUShaderModule module = wgpu.deviceCreateShaderModule(wgpu.device, &moduleDescriptor);
    const std::string moduleError = popErrorScope(wgpu);
    if (!moduleError.empty() || !module) {
        if (module) wgpu.shaderModuleRelease(module);
        throw Error("shader compile error (naga): " + compileErrorLine(pasted, moduleError.empty() ? "no module" : moduleError));
    }

    const std::string entry = "main", vertexEntry = "specaaCaptureVertex";
    wgpu.captureArm(1);
    wgpu.devicePushErrorScope(wgpu.device, WGPUErrorFilter_Validation);
    if (source.stage == Stage::Compute) {
        WGPUComputePipelineDescriptor pipelineDescriptor{};
        pipelineDescriptor.compute.module = module;
        pipelineDescriptor.compute.entryPoint = viewOf(entry);
        WGPUComputePipeline pipeline = wgpu.deviceCreateComputePipeline(wgpu.device, &pipelineDescriptor);
        if (pipeline) wgpu.computePipelineRelease(pipeline);
    } else {
        WGPURenderPipelineDescriptor pipelineDescriptor{};
        pipelineDescriptor.vertex.module = module;
        pipelineDescriptor.vertex.entryPoint = viewOf(vertexEntry);
        pipelineDescriptor.primitive.topology = WGPUPrimitiveTopology_TriangleList;
        pipelineDescriptor.primitive.frontFace = WGPUFrontFace_CCW;
        pipelineDescriptor.primitive.cullMode = WGPUCullMode_None;
        pipelineDescriptor.multisample.count = 1;
        pipelineDescriptor.multisample.mask = 0xffffffffU;
        // The fragment pass writes a storage buffer and no attachment; wgpu wants a target or a
        // depth buffer, so a depth format is named (it changes nothing in the fragment module).
        WGPUDepthStencilState depth{};
        depth.format = WGPUTextureFormat_Depth32Float;
        depth.depthWriteEnabled = WGPUOptionalBool_False;
        depth.depthCompare = WGPUCompareFunction_Always;
        depth.stencilFront = {WGPUCompareFunction_Always, WGPUStencilOperation_Keep, WGPUStencilOperation_Keep, WGPUStencilOperation_Keep};
        depth.stencilBack = depth.stencilFront;
        depth.stencilReadMask = depth.stencilWriteMask = 0xffffffffU;
        pipelineDescriptor.depthStencil = &depth;
        WGPUFragmentState fragment{};
        fragment.module = module;
        fragment.entryPoint = viewOf(entry);
        pipelineDescriptor.fragment = &fragment;
        WGPURenderPipeline pipeline = wgpu.deviceCreateRenderPipeline(wgpu.device, &pipelineDescriptor);
        if (pipeline) wgpu.renderPipelineRelease(pipeline);
    }
    const std::string pipelineError = popErrorScope(wgpu);
    std::vector<std::vector<std::uint32_t>> captured(wgpu.captureCount());
    for (std::size_t i = 0; i < captured.size(); ++i) {
        captured[i].resize(wgpu.captureModule(i, nullptr, 0));
        wgpu.captureModule(i, captured[i].data(), captured[i].size());
    }
    wgpu.captureArm(0);
    wgpu.shaderModuleRelease(module);
    if (!pipelineError.empty()) {
        throw Error("shader compile error (naga): " + compileErrorLine(pasted, pipelineError));
    }
    const int wanted = source.stage == Stage::Compute ? 5 : 4;
    for (const std::vector<std::uint32_t>& words : captured) {
        if (executionModel(words) == wanted) return words;
    }
    throw Error("the WGSL compiler wrote no " + std::string(source.stage == Stage::Compute ? "compute" : "fragment") + " SPIR-V module for " +
                source.name + " (is the capture layer " SPECAA_CAPTURE_LAYER_DIR " loaded?)");
}

void checkWgslWithNaga(const ShaderSource& source)
{
    Wgpu& wgpu = wgpuOnce();
    const PastedSource pasted = paste(source);
    std::lock_guard lock(wgpuMutex());
    WGPUShaderSourceWGSL wgsl{};
    wgsl.chain.sType = WGPUSType_ShaderSourceWGSL;
    wgsl.code = viewOf(pasted.text);
    WGPUShaderModuleDescriptor moduleDescriptor{};
    moduleDescriptor.nextInChain = &wgsl.chain;
    moduleDescriptor.label = viewOf(source.name);
    wgpu.devicePushErrorScope(wgpu.device, WGPUErrorFilter_Validation);
    WGPUShaderModule module = wgpu.deviceCreateShaderModule(wgpu.device, &moduleDescriptor);
    const std::string error = popErrorScope(wgpu);
    if (module) wgpu.shaderModuleRelease(module);
    if (!error.empty() || !module) throw Error("shader compile error (naga): " + compileErrorLine(pasted, error.empty() ? "no module" : error));
}

bool wgslHasShaderF16() { return wgpuOnce().hasF16; }

#endif

} // namespace specaa
