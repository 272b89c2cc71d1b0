#!/usr/bin/env python3
"""specaa in real browsers (issue 28, docs/web.md).

Serves the source tree on a loopback port and opens tests/web/check.html in headless Chromium
(ANGLE on SwiftShader, WebGPU through Dawn and Tint) and headless Firefox (WebGL 2 on Mesa
llvmpipe, WebGPU through wgpu and naga). The page compiles the WebGL 2 paste (highp, mediump), the
full single files, docs/web.md's examples, a three.js ShaderMaterial and the WGSL modules, renders
the analytic field of field_model.py, drives harness/web, and posts everything back; this script
judges it against the double-precision model within the bounds field_model.py derives.

Exit 0 only if every check passes; one FAIL line per failure and a closing "N passed, N failed".
A browser that is missing, crashes or does not report is a failure, never a skip.

  tests/web/run_browser_check.py [--browser chromium|firefox]... [--plant BUG] [--output DIR]

--plant BUG serves a broken copy of a shipped file (paste-nan, paste-kernel-twice,
paste-missing-function, wgsl-nonuniform-derivative) so that tests/web/planted_bugs_check.sh can
show the check fails.
Browsers run as the unprivileged user `nobody` when this runs as root (Chromium refuses root
without --no-sandbox, and neither browser needs root): their own sandboxes stay on, and the check
confirms the renderer processes run under seccomp-bpf.
"""
import argparse
import http.server
import json
import mimetypes
import os
import pwd
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import field_model  # noqa: E402 (after the line above)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
PASTE = "single/web/glsl/specaa_fragment.glsl"
PASTE_LINE = "// ... paste single/web/glsl/specaa_fragment.glsl here ..."
THREE_MODULE = "tests/web/node_modules/three/build/three.module.js"
UNIFORMITY_ERROR = "must only be called from uniform control flow"
# The command-line flag of the processes that run web content (Chromium's renderers, Firefox's
# content processes): the ones the sandbox check looks at.
RENDERER_MARKER = {"chromium": "--type=renderer", "firefox": "-isForBrowser"}
# Which WGSL compiler each browser's WebGPU uses: Tint checks uniformity, naga does not.
WGSL_COMPILER = {"chromium": "tint", "firefox": "naga"}
# peer-godot4 differentiates the bumped normal (Filament, Unity and Unreal take the vertex normal,
# flat on the sparkle plane: their picture is the unfiltered one there).
HARNESS_VARIANTS = ["none", "isotropic", "anisotropic-stable", "peer-godot4"]
HARNESS_SCENE = "sparkle"


# ---------------------------------------------------------------------------------------------
# Planted bugs: broken copies of shipped files, served in place of the real ones
# ---------------------------------------------------------------------------------------------

def remove_function(text, signature_start):
    """text without every function whose definition line starts with signature_start (through
    the next line that is a lone closing brace)."""
    pattern = re.compile(r"^" + re.escape(signature_start) + r".*?^\}\n", re.MULTILINE | re.DOTALL)
    return pattern.sub("", text)


ISOTROPIC_KERNEL = "  float variance = sigma2 * (dot(dndx, dndx) + dot(dndy, dndy));\n"
ISOTROPIC_RETURN = "  return specaaAddClampedKernel(alpha2, variance, kappa);"
WGSL_ISOTROPIC_FRAGMENT = "    return specaaFilterIsotropic(alpha2, dpdxFine(normalWS), dpdyFine(normalWS), sigma2, kappa);"

# name: (the shipped file it breaks, how)
PLANTS = {
    "paste-nan": (PASTE, lambda text: text.replace(
        ISOTROPIC_KERNEL + ISOTROPIC_RETURN, ISOTROPIC_KERNEL + "  return sqrt(-1.0 - variance); // planted: NaN")),
    "paste-kernel-twice": (PASTE, lambda text: text.replace(
        ISOTROPIC_KERNEL, "  float variance = 2.0 * sigma2 * (dot(dndx, dndx) + dot(dndy, dndy)); // planted: twice the kernel\n")),
    "paste-missing-function": (PASTE, lambda text: remove_function(text, "float specaaFilterIsotropicFragment(")),
    "wgsl-nonuniform-derivative": ("wgsl/specaa_fragment.wgsl", lambda text: text.replace(
        WGSL_ISOTROPIC_FRAGMENT,
        "    var dndx = vec3f(0.0); // planted: a derivative under a per-fragment branch\n"
        "    if (normalWS.z > 0.0) { dndx = dpdxFine(normalWS); }\n"
        "    return specaaFilterIsotropic(alpha2, dndx, dpdyFine(normalWS), sigma2, kappa);")),
}


def planted_files(bug):
    """{path: broken text} for a planted bug; each plant must change its file (else it is stale)."""
    if bug is None:
        return {}
    path, breaks = PLANTS[bug]
    text = (ROOT / path).read_text()
    broken = breaks(text)
    if broken == text:
        raise SystemExit(f"--plant {bug}: its target text is no longer in {path}; update PLANTS")
    return {path: broken}


# ---------------------------------------------------------------------------------------------
# What the page compiles: the manifest
# ---------------------------------------------------------------------------------------------

MAIN_PASTE = """
in vec3 normalWS;
in vec3 halfvectorTS;
out vec4 colour;
void main() {
  vec2 alpha2XY = vec2(0.05, 0.2);
  float isotropic = specaaFilterIsotropicFragment(specaaAlpha2FromPerceptualRoughness(0.5), normalWS);
  float mapped = specaaFilterIsotropicNormalMappedFragment(0.1, normalWS, 0.9);
  vec2 axisAligned = specaaFilterAxisAlignedFragment(alpha2XY, halfvectorTS) + specaaFilterAxisAlignedStableFragment(alpha2XY, halfvectorTS);
  mat2 mapMatrix = specaaNormalMapCovarianceAlpha2(vec2(0.0), vec3(0.01, 0.0, 0.01));
  mat2 anisotropic = specaaFilterAnisotropicFragment(alpha2XY, halfvectorTS) + specaaFilterAnisotropicStableFragment(alpha2XY, halfvectorTS)
                   + specaaFilterAnisotropicNormalMappedFragment(alpha2XY, halfvectorTS, mapMatrix);
  mat2 material = mat2(alpha2XY.x, 0.0, 0.0, alpha2XY.y);
  float specular = specaaGgxMatrixSpecularFiltered(anisotropic, material, normalize(vec3(0.1, 0.2, 1.0)), normalize(vec3(-0.1, 0.3, 1.0)));
  vec4 split = specaaEigenSplitAlpha2(anisotropic);
  colour = vec4(isotropic + mapped, axisAligned, specular + split.x + specaaPerceptualRoughnessFromAlpha2(isotropic));
}
"""

# The full copy's extra fragment forms (the comparison baselines the paste leaves out) on top.
MAIN_FULL_FRAGMENT = MAIN_PASTE.replace(
    "  colour = vec4(", "  isotropic += specaaFilterIsotropicSumEigenvaluesFragment(0.1, normalWS) + specaaFilterIsotropicMaxEigenvalueFragment(0.1, normalWS);\n"
    "  axisAligned += specaaFilterKaplanyan2016Fragment(alpha2XY, halfvectorTS);\n"
    "  specular += specaaGgxMatrixSpecular(material, normalize(vec3(0.1, 0.2, 1.0)), normalize(vec3(-0.1, 0.3, 1.0)));\n"
    "  colour = vec4(")

MAIN_CORE = """
in vec3 normalWS;
out vec4 colour;
void main() {
  vec3 dndx = dFdx(normalWS);
  vec3 dndy = dFdy(normalWS);
  float isotropic = specaaFilterIsotropic(0.1, dndx, dndy, SPECAA_DEFAULT_SIGMA2, SPECAA_DEFAULT_KAPPA);
  vec2 axisAligned = specaaFilterAxisAligned(vec2(0.05, 0.2), dndx.xy, dndy.xy, SPECAA_DEFAULT_SIGMA2, SPECAA_DEFAULT_KAPPA);
  mat2 anisotropic = specaaFilterAnisotropicStable(vec2(0.05, 0.2), dndx.xy, dndy.xy, SPECAA_DEFAULT_SIGMA2);
  colour = vec4(isotropic, axisAligned, specaaGgxMatrixD(anisotropic, normalize(vec3(0.1, 0.2, 1.0))));
}
"""


def vertex_for(fragment):
    """A vertex shader that writes every `in` of the fragment shader (zeros), so that it links."""
    outputs = re.findall(r"^\s*(?:layout\s*\([^)]*\)\s*)?in\s+(\w+)\s+(\w+)\s*;", fragment, re.MULTILINE)
    declarations = "".join(f"out {kind} {name};\n" for kind, name in outputs)
    writes = "".join(f"  {name} = {kind}(0.0);\n" for kind, name in outputs)
    return f"#version 300 es\n{declarations}void main() {{\n{writes}  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n}}\n"


# The blocks docs/web.md must hold (a block deleted from the docs must not quietly drop its check).
DOCS_BLOCKS = {("glsl-error", "paste-before-precision"), ("angle-messages", "paste-before-precision"),
               ("glsl", "forward"), ("glsl", "clear-coat"), ("wgsl-tint-rejects", "uniformity-rejected"),
               ("tint-message", "uniformity-rejected"), ("wgsl", "uniformity-derivatives-first"),
               ("wgsl", "uniformity-core-forms")}


def docs_blocks():
    """docs/web.md's checked blocks: [(kind, name, text)] from `<!-- web-check: KIND NAME -->`
    followed by a fenced block."""
    text = (ROOT / "docs/web.md").read_text()
    pattern = re.compile(r"<!-- web-check: ([\w-]+) ([\w-]+) -->\s*```\w*\n(.*?)```", re.DOTALL)
    blocks = pattern.findall(text)
    missing = DOCS_BLOCKS - {(kind, name) for kind, name, _ in blocks}
    if missing:
        raise SystemExit(f"docs/web.md lacks the checked blocks {sorted(missing)}")
    return blocks


def build_manifest(read):
    """read(path) gives a source file's text as served (a planted copy where there is one)."""
    paste = read(PASTE)
    es300 = "#version 300 es\nprecision {precision} float;\n"
    glsl = []

    def add(name, source, expect="compile", messages=None):
        glsl.append({"name": name, "source": source, "vertex": vertex_for(source), "expect": expect, "messages": messages})

    for precision in ("highp", "mediump"):
        add(f"paste {precision}", es300.format(precision=precision) + paste + MAIN_PASTE)
        add(f"single/glsl/specaa_fragment.glsl {precision}", es300.format(precision=precision) + read("single/glsl/specaa_fragment.glsl") + MAIN_FULL_FRAGMENT)
    for path in ("single/glsl/specaa.glsl", "single/web/glsl/specaa.glsl"):
        add(f"{path} highp", es300.format(precision="highp") + read(path) + MAIN_CORE)
    # Compute forms: subgroup quad operations, which WebGL 2 does not have; they must not compile.
    for path in ("single/glsl/specaa_compute.glsl", "single/web/glsl/specaa_compute.glsl"):
        add(f"{path} highp", es300.format(precision="highp") + read(path) + MAIN_CORE, expect="error")

    wgsl_core, wgsl_fragment = read("wgsl/specaa.wgsl"), read("wgsl/specaa_fragment.wgsl")
    wgsl = []
    blocks = docs_blocks()
    messages = {name: body.strip().splitlines() for kind, name, body in blocks if kind in ("angle-messages", "tint-message")}
    for kind, name, body in blocks:
        if kind in ("glsl", "glsl-error"):
            if body.count(PASTE_LINE) != 1:
                raise SystemExit(f"docs/web.md block {name}: needs the line `{PASTE_LINE}` once")
            add(f"docs/web.md {name}", body.replace(PASTE_LINE, paste.rstrip("\n")),
                expect="compile" if kind == "glsl" else "error", messages=messages.get(name))
        elif kind in ("wgsl", "wgsl-tint-rejects"):
            wgsl.append({"name": f"docs/web.md {name}", "source": wgsl_core + wgsl_fragment + body,
                         "expect": "compile" if kind == "wgsl" else "tint-rejects", "messages": messages.get(name)})
    # docs/adoption.md's WGSL snippets, which tests/wgsl checks with naga, through Tint as well.
    adoption = (ROOT / "docs/adoption.md").read_text()
    for name, body in re.findall(r"<!-- snippet: (wgsl [\w -]+) -->\s*```wgsl\n(.*?)```", adoption, re.DOTALL):
        wgsl.append({"name": f"docs/adoption.md {name}", "source": wgsl_core + wgsl_fragment + body, "expect": "compile"})
    wgsl.append({"name": "wgsl/specaa.wgsl + specaa_f16.wgsl (enable f16)", "needsF16": True, "expect": "compile",
                 "source": "enable f16;\n" + wgsl_core + read("wgsl/specaa_f16.wgsl")})

    return {
        "field": {
            "width": field_model.WIDTH, "height": field_model.HEIGHT, "centre": field_model.CENTRE,
            "scale": field_model.SCALE, "sigma2": field_model.SIGMA2, "kappa": field_model.KAPPA,
            "alpha2": field_model.ALPHA2, "alpha2XY": field_model.ALPHA2_XY,
        },
        "paste": paste,
        "wgslCore": wgsl_core,
        "wgslFragment": wgsl_fragment,
        "wgslF16": read("wgsl/specaa_f16.wgsl"),
        "glsl": glsl,
        "wgsl": wgsl,
        "three": "/" + THREE_MODULE,
        "harness": "/harness/web/index.html?size=240x160",
        "harnessVariants": HARNESS_VARIANTS,
        "harnessScene": HARNESS_SCENE,
    }


# ---------------------------------------------------------------------------------------------
# The server: the source tree read-only, planted files in place, and the page's reports
# ---------------------------------------------------------------------------------------------

class CheckServer(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def __init__(self, overlay, manifest, output):
        super().__init__(("127.0.0.1", 0), CheckHandler)
        self.overlay, self.manifest, self.output = overlay, manifest, output
        self.results, self.progress, self.arrived = {}, {}, {}
        self.lock = threading.Lock()

    def expect(self, browser):
        with self.lock:
            self.arrived[browser] = threading.Event()
            self.progress[browser] = "page not loaded"
        return self.arrived[browser]


class CheckHandler(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass  # the page's requests are not news

    def send(self, status, body=b"", content_type="text/plain"):
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self):
        url = urllib.parse.urlparse(self.path)
        path = urllib.parse.unquote(url.path).lstrip("/")
        if path == "__check/manifest.json":
            return self.send(200, json.dumps(self.server.manifest).encode(), "application/json")
        if path in self.server.overlay:
            return self.send(200, self.server.overlay[path].encode(), "text/plain; charset=utf-8")
        file = (ROOT / path).resolve()
        if file.is_dir():
            file = file / "index.html"
        if ROOT not in file.parents or not file.is_file():
            return self.send(404, b"not found")
        content_type = mimetypes.guess_type(file.name)[0] or "text/plain"
        if file.suffix in (".js", ".mjs"):
            content_type = "text/javascript"  # module scripts need a JavaScript MIME type
        self.send(200, file.read_bytes(), content_type)

    def do_POST(self):
        parts = urllib.parse.urlparse(self.path).path.strip("/").split("/")
        body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
        server = self.server
        if len(parts) >= 3 and parts[0] == "__check":
            what, browser = parts[1], parts[2]
            if what == "progress":
                server.progress[browser] = body.decode(errors="replace")
            elif what == "result":
                server.results[browser] = json.loads(body)
                if browser in server.arrived:
                    server.arrived[browser].set()
            elif what == "screenshot" and len(parts) == 4 and re.fullmatch(r"[\w.-]+", parts[3]):
                (server.output / f"{parts[2]}-{parts[3]}.png").write_bytes(body)
            return self.send(204)
        self.send(404, b"not found")


# ---------------------------------------------------------------------------------------------
# Browsers
# ---------------------------------------------------------------------------------------------

FIREFOX_PREFS = {
    # Each of the first three is needed on Firefox ESR 153 here (docs/web.md): without it WebGL 2
    # is unavailable (software GL), navigator.gpu is undefined (WebGPU is off on Linux), or
    # requestAdapter() gives null (the blocklist refuses the software Vulkan adapter).
    "webgl.force-enabled": True,
    "dom.webgpu.enabled": True,
    "gfx.webgpu.ignore-blocklist": True,
    "browser.shell.checkDefaultBrowser": False,
    "browser.aboutwelcome.enabled": False,
    "datareporting.policy.dataSubmissionEnabled": False,
    "toolkit.telemetry.reportingpolicy.firstRun": False,
    "app.update.enabled": False,
}


def browser_command(name, profile, url):
    if name == "chromium":
        return ["chromium", "--headless=new", f"--user-data-dir={profile}", "--no-first-run",
                "--no-default-browser-check", "--disable-component-update", "--disable-sync",
                "--password-store=basic", "--window-size=800,600",
                # ANGLE on SwiftShader: Chromium's GPU process crashes on lavapipe here.
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--enable-unsafe-webgpu",  # WebGPU through Dawn on SwiftShader's Vulkan
                # The compositor on SwiftShader's Vulkan too: without it a WebGPU canvas has no
                # shared-image backing and presenting it kills the GPU process ("Instance dropped").
                "--enable-features=Vulkan", "--use-vulkan=swiftshader",
                "--disable-background-timer-throttling", "--disable-renderer-backgrounding", url], {}
    prefs = "".join(f'user_pref("{key}", {json.dumps(value)});\n' for key, value in FIREFOX_PREFS.items())
    (profile / "user.js").write_text(prefs)
    # WebGL 2 through Mesa's EGL without a display (llvmpipe).
    env = {"MOZ_WEBGL_FORCE_EGL": "1", "EGL_PLATFORM": "surfaceless", "LIBGL_ALWAYS_SOFTWARE": "1"}
    return ["firefox-esr", "--headless", "--no-remote", "--profile", str(profile), url], env


def session_processes(session):
    """(pid, uid, seccomp mode, command line) of every process in the given session."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            if int(stat[stat.rindex(")") + 2:].split()[3]) != session:
                continue
            status = dict(line.split(":\t", 1) for line in (entry / "status").read_text().splitlines() if ":\t" in line)
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            found.append((int(entry.name), int(status["Uid"].split()[0]), status.get("Seccomp", "?").strip(), cmdline))
        except (OSError, ValueError, KeyError):
            continue
    return found


def stop(process):
    """Ends the browser's process group (everything it started), then any stragglers of its session."""
    session = process.pid
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(session, sig)
        except ProcessLookupError:
            pass
        try:
            process.wait(timeout=5)
            break
        except subprocess.TimeoutExpired:
            continue
    for pid, *_ in session_processes(session):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def run_browser(name, server, port, timeout, work):
    """Opens check.html in one browser; returns (result or None, sandbox facts, log tail, seconds)."""
    executable = "chromium" if name == "chromium" else "firefox-esr"
    if shutil.which(executable) is None:
        return None, None, f"{executable} is not installed (apt-get install {executable})", 0.0
    user = pwd.getpwnam("nobody") if os.geteuid() == 0 else None
    home = Path(tempfile.mkdtemp(prefix=f"{name}-", dir=work))
    profile = home / "profile"
    runtime = home / "runtime"
    profile.mkdir()
    runtime.mkdir(mode=0o700)
    url = f"http://127.0.0.1:{port}/tests/web/check.html?browser={name}"
    command, extra_env = browser_command(name, profile, url)
    if user:
        for path in (home, profile, runtime, *profile.iterdir()):
            os.chown(path, user.pw_uid, user.pw_gid)
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(home), "LANG": "C.UTF-8",
           "XDG_RUNTIME_DIR": str(runtime), "XDG_CACHE_HOME": str(home / "cache"),
           "XDG_CONFIG_HOME": str(home / "config"), "MESA_SHADER_CACHE_DIR": str(home / "cache/mesa"), **extra_env}
    log = home / "browser.log"
    arrived = server.expect(name)
    started = time.monotonic()
    with open(log, "wb") as log_file:
        process = subprocess.Popen(command, env=env, cwd=home, stdin=subprocess.DEVNULL, stdout=log_file,
                                   stderr=subprocess.STDOUT, start_new_session=True,
                                   user=user.pw_uid if user else None, group=user.pw_gid if user else None,
                                   extra_groups=[] if user else None)
        while not arrived.wait(0.25):
            if process.poll() is not None or time.monotonic() - started > timeout:
                break
        seconds = time.monotonic() - started
        sandbox = session_processes(process.pid)
        stop(process)
    shutil.copy(log, server.output / f"{name}-browser.log")
    tail = log.read_text(errors="replace").splitlines()[-8:]
    result = server.results.get(name)
    if result is None:
        why = "exited" if process.returncode is not None and seconds < timeout else f"gave no result within {timeout} s"
        tail = [f"{name} {why} (last step: {server.progress.get(name)}); log tail:"] + tail
    return result, sandbox, "\n".join(tail), seconds


# ---------------------------------------------------------------------------------------------
# Judging what a browser reported
# ---------------------------------------------------------------------------------------------

class Verdicts:
    def __init__(self):
        self.passed, self.failed = 0, 0

    def check(self, ok, label, detail=""):
        if ok:
            self.passed += 1
            print(f"PASS {label}" + (f": {detail}" if detail else ""))
        else:
            self.failed += 1
            print(f"FAIL {label}" + (f": {detail}" if detail else ""))
        sys.stdout.flush()
        return ok

    @staticmethod
    def note(label, detail):
        print(f"     {label}: {detail}")


def log_messages(log):
    """The messages of a GLSL info log without their 'ERROR: 0:LINE: ' prefixes, in order, once
    each (a message may hold a newline: ANGLE quotes the token it stopped at)."""
    seen = []
    for message in re.findall(r"(?:ERROR|WARNING): \d+:\d+: (.*?)(?=\n(?:ERROR|WARNING): |\n*\Z)", log or "", re.DOTALL):
        message = message.strip().replace("\n", "\\n")
        if message and message not in seen:
            seen.append(message)
    return seen


def error_count(log):
    return len(re.findall(r"^ERROR: ", log or "", re.MULTILINE))


def first_lines(text, count=3):
    return " | ".join((text or "").strip().splitlines()[:count])


def reported(part, label, verdicts):
    """A report part, or None after a FAIL line if the page could not produce it."""
    if part is None:
        verdicts.check(False, label, "not reported")
        return None
    if "exception" in part:
        verdicts.check(False, label, f"the page threw: {first_lines(part['exception'], 2)}")
        return None
    return part


def judge_glsl(name, report, manifest, verdicts, figures):
    jobs = reported(report.get("glslCompile"), f"{name} webgl2 compile", verdicts)
    expectations = {job["name"]: job for job in manifest["glsl"]}
    for job in jobs or []:
        job = {**expectations[job["name"]], **job}
        label = f"{name} webgl2 compile {job['name']}"
        built = job["compiled"] and job["linked"]
        log = job["log"] or job["linkLog"] or job["vertexLog"]
        if job["expect"] == "compile":
            verdicts.check(built, label, f"{job['milliseconds']} ms" if built else first_lines(log))
        else:
            messages = log_messages(job["log"])
            if built:
                verdicts.check(False, label, "compiled, but must not")
            elif job.get("messages") and messages != job["messages"]:
                verdicts.check(False, label, f"the log's messages {messages} differ from docs/web.md's {job['messages']}")
            else:
                verdicts.check(True, label, "fails as it must: " + (messages[0] if messages else "(empty log)"))
            figures.setdefault("expected errors", {})[job["name"]] = {"messages": messages, "errors": error_count(job["log"])}


def judge_probe(label, probe, verdicts):
    """Reads a derivative probe readback; returns the mode dict or None."""
    if probe is None or "pixels" not in probe:
        verdicts.check(False, label, f"probe did not render: {probe}")
        return None
    mode = field_model.derivative_mode(probe["pixels"], probe["width"], probe["height"])
    ok = mode["x"] in ("fine", "coarse") and mode["y"] in ("fine", "coarse")
    where = ""
    if mode["x"] == "coarse":
        where = f" (quad row {mode['row']} for dFdx, column {mode['column']} for dFdy)"
    verdicts.check(ok, label, f"x {mode['x']}, y {mode['y']}{where}")
    return mode


def judge_render(label, render, mode, verdicts, figures, key, extra_bound=None):
    """The readback against the fine model within the bound for the device's derivative mode;
    where the probe found coarse derivatives, also against the model taking those very quad
    differences, within fp32 rounding (so the coarse bound is not hiding another error)."""
    if render is None or mode is None:
        verdicts.check(False, label, "no render or no derivative mode")
        return
    pixels = render.get("pixels")
    if pixels is None and render.get("targets"):
        pixels = render["targets"][0]
    if pixels is None:
        build = render.get("build", render)
        verdicts.check(False, label, "did not build: " + first_lines(
            build.get("log") or build.get("linkLog") or json.dumps(build.get("messages") or build)[:600]))
        return
    comparisons = [("fine model", False)]
    if "coarse" in (mode["x"], mode["y"]):
        comparisons.append((f"coarse model (quad row {mode['row']}, column {mode['column']})", True))
    for model, exact in comparisons:
        outcome = field_model.compare(pixels, mode, extra_bound, exact)
        detail = ", ".join(f"{channel} max |d| {error:.3g} ({ratio:.2f} of bound)" for channel, error, ratio in
                           zip(field_model.CHANNELS, outcome["max_error"], outcome["max_ratio"]))
        figures[f"{key} against the {model}"] = {"mode": mode, "max_error": outcome["max_error"], "max_ratio": outcome["max_ratio"]}
        if outcome["failures"]:
            verdicts.check(False, f"{label} against the {model}", "; ".join(outcome["failures"]))
        else:
            verdicts.check(True, f"{label} against the {model}", detail)


def f16_bound(expected):
    """The f16 path (wgslRenderF16): each f16 operation rounds within 2^-11 relative; the alpha2
    inputs round to f16 once, the derivatives once on conversion (doubling a square's relative
    error), and the kernel's squares, sums and products about eight times more: 10 u16 on the
    kernel, u16 on the material alpha2 and on the result."""
    u16 = 2.0 ** -11
    isotropic, axis_x, axis_y, off_diagonal = expected
    alphas = (field_model.ALPHA2, field_model.ALPHA2_XY[0], field_model.ALPHA2_XY[1])
    bounds = [u16 * (alpha + 10 * abs(value - alpha) + value) for alpha, value in zip(alphas, (isotropic, axis_x, axis_y))]
    return bounds + [u16 * 10 * abs(off_diagonal) + 2.0 ** -24]


def judge_mediump(label, render, verdicts, figures):
    """mediump may compute in fp16 (these software devices compute it in fp32): no fp32 bound
    holds, so this checks the contract (finite, alpha2' in [alpha2, 1]) and reports the distance."""
    pixels = (render or {}).get("pixels")
    if pixels is None:
        verdicts.check(False, label, f"did not render: {first_lines(json.dumps(render)[:400])}")
        return
    alphas = (field_model.ALPHA2, field_model.ALPHA2_XY[0], field_model.ALPHA2_XY[1])
    bad = [i for i in range(0, len(pixels), 4)
           if any(pixels[i + c] is None or not (alphas[c] <= pixels[i + c] <= 1.0) for c in range(3))]
    fine = field_model.compare(pixels, {"x": "fine", "y": "fine"})
    figures["webgl2 mediump"] = {"max_error_against_fine_fp32_model": fine["max_error"]}
    verdicts.check(not bad, label, f"{len(bad)} pixels outside [alpha2, 1]" if bad else
                   f"finite, in [alpha2, 1]; max |d| from the fine model {max(fine['max_error']):.3g}")


def judge_three(name, three, verdicts, figures):
    label = f"{name} three.js ShaderMaterial with the paste"
    if three is None or "exception" in three:
        return verdicts.check(False, label, first_lines((three or {}).get("exception", "not reported"), 2))
    if "missing" in three:
        return verdicts.check(False, label, f"three.js is not installed: run `npm ci --prefix tests/web` ({three['missing']})")
    if three["shaderErrors"]:
        return verdicts.check(False, label, first_lines(three["shaderErrors"][0]))
    size, pixels = three["size"], three["pixels"]
    covered = [i for i in range(0, len(pixels), 4) if pixels[i + 3] == 1.0]
    non_finite = [i for i in covered if pixels[i] is None or pixels[i + 1] is None]
    outside = [i for i in covered if i not in non_finite and not (three["alpha2"] - 1e-7 <= pixels[i] <= 1.0)]
    # Orthographic unit sphere of radius R pixels: at its centre |dn/dx| = |dn/dy| = 1/R per pixel,
    # so the kernel is sigma2 * 2 / R^2; the mesh's interpolated normals give that within 2x.
    centre = 4 * ((size // 2) * size + size // 2)
    expected_kernel = field_model.SIGMA2 * 2.0 / three["radiusPixels"] ** 2
    centre_kernel = pixels[centre + 1]
    problems = []
    if len(covered) < 0.3 * size * size:
        problems.append(f"the sphere covers {len(covered)} of {size * size} pixels")
    if non_finite:
        problems.append(f"{len(non_finite)} non-finite pixels")
    if outside:
        problems.append(f"{len(outside)} pixels outside [alpha2, 1]")
    if not non_finite and not (centre_kernel is not None and 0.5 * expected_kernel <= centre_kernel <= 2.0 * expected_kernel):
        problems.append(f"kernel at the centre {centre_kernel}, expected {expected_kernel:.3g} within 2x")
    figures["three"] = {"revision": three["revision"], "centre_kernel": centre_kernel, "expected_kernel": expected_kernel}
    verdicts.check(not problems, label, "; ".join(problems) if problems else
                   f"three r{three['revision']}, {len(covered)} pixels, kernel at the centre {centre_kernel:.3g} (sphere model {expected_kernel:.3g})")


def judge_wgsl(name, report, manifest, verdicts, figures):
    webgpu = report.get("webgpu")
    if not webgpu or not webgpu.get("available"):
        return verdicts.check(False, f"{name} webgpu", (webgpu or {}).get("reason", "not reported"))
    adapter = webgpu.get("adapter") or {}
    verdicts.check(True, f"{name} webgpu adapter", f"{adapter.get('vendor')} {adapter.get('architecture')} {adapter.get('description')}".strip())
    figures["webgpu features"] = webgpu["features"]
    compiler = WGSL_COMPILER[name]
    has_f16 = "shader-f16" in webgpu["features"]
    if has_f16:
        Verdicts.note(f"{name} webgpu", "the adapter has shader-f16")
    else:
        verdicts.check(webgpu.get("f16Refusal") is not None, f"{name} webgpu shader-f16 absent",
                       f"requestDevice refuses it: {webgpu.get('f16Refusal')}" if webgpu.get("f16Refusal") else "requestDevice accepted a feature the adapter lacks")
    expectations = {job["name"]: job for job in manifest["wgsl"]}
    for job in reported(report.get("wgslCompile"), f"{name} wgsl compile", verdicts) or []:
        expected = expectations[job["name"]]
        errors = [m for m in job["messages"] if m["type"] == "error"] + ([{"text": job["error"], "line": 0}] if job["error"] else [])
        first = f"{errors[0]['text']} (line {errors[0].get('line')})" if errors else ""
        label = f"{name} wgsl compile ({compiler}) {job['name']}"
        if expected["expect"] == "compile":
            verdicts.check(not errors, label, first if errors else f"{job['milliseconds']} ms")
        elif compiler == "tint":
            quoted = expected.get("messages") or [UNIFORMITY_ERROR]
            missing = [q for q in quoted if not any(q in e["text"] for e in errors)]
            verdicts.check(not missing, label, f"rejected as docs/web.md says: {first}" if not missing else
                           f"Tint's messages lack docs/web.md's `{'`, `'.join(missing)}`; got: {first or 'no error'}")
            figures.setdefault("tint errors", {})[job["name"]] = [e["text"] for e in errors]
        else:
            verdicts.check(not errors, label, "accepted (naga has no uniformity analysis)" if not errors else first)

    probe = report.get("wgslProbe")
    modes = {}
    if probe and probe.get("targets"):
        plain_and_coarse, fine = probe["targets"]
        # Each flavour as a probe readback of its own: (d/dx, d/dy) in the first two channels.
        flavours = {
            "dpdx": [v for i in range(0, len(fine), 4) for v in (plain_and_coarse[i], plain_and_coarse[i + 1], 0, 1)],
            "dpdxCoarse": [v for i in range(0, len(fine), 4) for v in (plain_and_coarse[i + 2], plain_and_coarse[i + 3], 0, 1)],
            "dpdxFine": fine,
        }
        for flavour, pixels in flavours.items():
            modes[flavour] = judge_probe(f"{name} webgpu derivative probe {flavour}/{flavour.replace('x', 'y', 1)}",
                                         {"pixels": pixels, "width": probe["width"], "height": probe["height"]}, verdicts)
        fine_mode = modes.get("dpdxFine") or {}
        verdicts.check(fine_mode.get("x") == "fine" and fine_mode.get("y") == "fine", f"{name} webgpu dpdxFine is fine",
                       "as the fragment forms need" if fine_mode.get("x") == "fine" else f"probe says {fine_mode}")
    else:
        verdicts.check(False, f"{name} webgpu derivative probe", first_lines(json.dumps(probe)[:400]))
    figures["webgpu derivative modes"] = modes
    judge_render(f"{name} webgpu render (wgsl fragment forms, f32)", report.get("wgslRender"),
                 modes.get("dpdxFine"), verdicts, figures, "webgpu f32")
    if has_f16:
        judge_render(f"{name} webgpu render (wgsl F16 core forms)", report.get("wgslRenderF16"),
                     modes.get("dpdxFine"), verdicts, figures, "webgpu f16", extra_bound=f16_bound)
    if webgpu.get("uncapturedErrors"):
        verdicts.check(False, f"{name} webgpu uncaptured errors", first_lines("\n".join(webgpu["uncapturedErrors"])))


def cells_difference(a, b, columns=None):
    """max |a - b| over the cells (optionally only those in the given column range)."""
    width = a["columns"]
    pairs = [(x, y) for i, (x, y) in enumerate(zip(a["values"], b["values"])) if columns is None or (i % width) in columns]
    return max(abs(x - y) for x, y in pairs)


def judge_harness(name, harness, verdicts, figures):
    label = f"{name} harness/web"
    if harness is None or "exception" in harness:
        return verdicts.check(False, label, first_lines((harness or {}).get("exception", "not reported"), 2))
    status = harness["status"]
    verdicts.check(not status["errors"], f"{label} loads", "; ".join(status["errors"]) if status["errors"] else
                   f"backends {', '.join(status['backends'])}; its derivative probe shows {status['probe']}")
    expected_backends = {"webgl2", "webgpu"}
    verdicts.check(expected_backends <= set(status["backends"]), f"{label} backends", f"{status['backends']}")
    for backend, shown in harness.get("readouts", {}).items():
        figures.setdefault("harness readout", {})[backend] = shown
        verdicts.check(re.search(r"\d ms to a finished frame", shown["frameTime"]) is not None and shown["probe"] == status["probe"][backend],
                       f"{label} {backend} readout", f"frame: {shown['frameTime']}; derivatives: {shown['probe']}")
    captures = {(c["backend"], c["variant"], c["split"]): c["cells"] for c in harness["captures"]}
    for backend in status["backends"]:
        none = captures.get((backend, "none", False))
        if none is None:
            verdicts.check(False, f"{label} {backend}", "no capture of the unfiltered variant")
            continue
        half = none["columns"] // 2
        # 8-bit captures of the same frame differ by nothing; a changed variant moves whole cells.
        for variant in HARNESS_VARIANTS[1:]:
            whole = captures.get((backend, variant, False))
            split = captures.get((backend, variant, True))
            if whole is None or split is None:
                verdicts.check(False, f"{label} {backend} {variant}", "no capture")
                continue
            change = cells_difference(whole, none)
            left = cells_difference(split, none, range(0, half - 1))
            right = cells_difference(split, whole, range(half + 1, none["columns"]))
            figures.setdefault("harness", {})[f"{backend} {variant}"] = {"change": change, "split_left": left, "split_right": right}
            verdicts.check(change > 2.0, f"{label} {backend} {variant} changes the picture",
                           f"max cell luminance change {change:.1f}/255 against none")
            verdicts.check(left < 1.0 and right < 1.0, f"{label} {backend} {variant} split view",
                           f"left half against none {left:.2f}, right half against {variant} {right:.2f} (of 255)")


def judge(name, result, sandbox, manifest, verdicts):
    figures = {"userAgent": result.get("userAgent")}
    for part in ("webgl2Steps", "webgpuSteps"):  # a whole group that threw: say where
        if "exception" in (result.get(part) or {}):
            verdicts.check(False, f"{name} {part}", f"the page threw: {first_lines(result[part]['exception'], 2)}")
    # The sandbox: the processes that run web content under seccomp-bpf (mode 2), not as root.
    renderers = [p for p in sandbox if RENDERER_MARKER[name] in p[3]]
    confined = [p for p in renderers if p[2] == "2" and p[1] != 0]
    verdicts.check(bool(renderers) and len(confined) == len(renderers), f"{name} sandbox",
                   f"{len(confined)} of {len(renderers)} renderer processes under seccomp-bpf, uid {renderers[0][1] if renderers else '?'}")
    webgl2 = result.get("webgl2") or {}
    if verdicts.check(webgl2.get("available"), f"{name} webgl2", f"{webgl2.get('renderer')}, {webgl2.get('version')}"):
        figures["webgl2 renderer"] = webgl2["renderer"]
        verdicts.check(webgl2.get("colorBufferFloat"), f"{name} webgl2 EXT_color_buffer_float", "float render targets")
        judge_glsl(name, result, manifest, verdicts, figures)
        mode = judge_probe(f"{name} webgl2 derivative probe dFdx/dFdy", result.get("glslProbe"), verdicts)
        figures["webgl2 derivative mode"] = mode
        judge_render(f"{name} webgl2 render (paste, highp)", result.get("glslRender_highp"), mode, verdicts, figures, "webgl2 highp")
        judge_mediump(f"{name} webgl2 render (paste, mediump)", result.get("glslRender_mediump"), verdicts, figures)
        if mode and "coarse" in (mode["x"], mode["y"]):
            largest, largest_bound = field_model.model_fine_coarse_difference(mode["row"] or 0, mode["column"] or 0)
            figures["model fine-coarse"] = {"max": largest, "largest bound": largest_bound}
            Verdicts.note(f"{name} coarse derivatives", "model max |alpha2 coarse - fine|: " + ", ".join(
                f"{c} {v:.4f}" for c, v in zip(field_model.CHANNELS, largest)))
    judge_three(name, result.get("three"), verdicts, figures)
    judge_wgsl(name, result, manifest, verdicts, figures)
    judge_harness(name, result.get("harness"), verdicts, figures)
    return figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--browser", action="append", choices=["chromium", "firefox"],
                        help="run only this browser (repeatable; default both)")
    parser.add_argument("--plant", choices=sorted(PLANTS), help="serve a broken copy of a shipped file (planted_bugs_check.sh)")
    parser.add_argument("--output", type=Path, help="folder for results.json and the harness captures (default: a temporary folder)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds each browser gets to report (default 60; it takes about 10)")
    args = parser.parse_args()
    browsers = args.browser or ["chromium", "firefox"]
    started = time.monotonic()

    overlay = planted_files(args.plant)
    read = lambda path: overlay.get(path) or (ROOT / path).read_text()
    manifest = build_manifest(read)
    output = args.output or Path(tempfile.mkdtemp(prefix="specaa-web-check-"))
    output.mkdir(parents=True, exist_ok=True)
    # The browsers' homes and profiles: under /tmp when running as root, so that `nobody` can reach
    # them whatever TMPDIR is.
    work = Path(tempfile.mkdtemp(prefix="specaa-web-browsers-", dir="/tmp" if os.geteuid() == 0 else None))
    os.chmod(work, 0o755)
    server = CheckServer(overlay, manifest, output)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    port = server.server_address[1]
    if args.plant:
        print(f"planted bug: {args.plant} (in {', '.join(overlay)})")

    verdicts = Verdicts()
    figures = {}
    try:
        for name in browsers:
            result, sandbox, tail, seconds = run_browser(name, server, port, args.timeout, work)
            if not verdicts.check(result is not None, f"{name} ran the check page", f"{seconds:.1f} s" if result else tail):
                continue
            figures[name] = judge(name, result, sandbox, manifest, verdicts)
            figures[name]["seconds"] = round(seconds, 1)
            (output / f"{name}-report.json").write_text(json.dumps(result))
    finally:
        server.shutdown()
        shutil.rmtree(work, ignore_errors=True)
    figures["wall_seconds"] = round(time.monotonic() - started, 1)
    (output / "results.json").write_text(json.dumps(figures, indent=1))
    print(f"results and captures: {output}; {figures['wall_seconds']} s")
    print(f"{verdicts.passed} passed, {verdicts.failed} failed")
    return 0 if verdicts.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
