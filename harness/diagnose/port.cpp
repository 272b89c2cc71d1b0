#include "diagnose/port.hpp"
#include "diagnose/support.hpp"

#include "common/error.hpp"
#include "gpu/spirv.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace specaa::diagnosis {

std::string readPortFile(const std::filesystem::path& path)
{
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throw Error("cannot read " + quoteBounded(path.string(), 200) + ": no such file");
    if (!std::filesystem::is_regular_file(path, error)) throw Error("cannot read " + quoteBounded(path.string(), 200) + ": not a file");
    if (std::filesystem::file_size(path, error) > (std::uintmax_t{1} << 20))
        throw Error(quoteBounded(path.string(), 200) + " is over 1 MiB: not a shader function");
    std::ifstream file(path, std::ios::binary);
    std::ostringstream text;
    text << file.rdbuf();
    if (!file && !file.eof()) throw Error("cannot read " + quoteBounded(path.string(), 200));
    return text.str();
}

// The FunctionSpec of the port's signature: what the wrapper generator needs (name, arguments,
// result). It has no model: diagnose compares it with the shipped function instead.
FunctionSpec portSpec(const DiagnoseOptions& o)
{
    FunctionSpec spec;
    spec.name = o.entry;
    if (o.kind == PortKind::LeanMap) {
        spec.args = {{"meanSlope", 2, Domain::Derivative}, {"secondMoments", 3, Domain::Derivative}};
        spec.resultWidth = 4;
        spec.resultIsMatrix = true;
        return spec;
    }
    if (o.kind == PortKind::NormalMap) {
        spec.args = {{"roughness", 1, Domain::UnitInterval}, {"averageNormalLength", 1, Domain::UnitInterval}};
        spec.resultWidth = 1;
        return spec;
    }
    if (o.kind == PortKind::Isotropic) {
        spec.args = {{"roughness", 1, Domain::UnitInterval}, {"dndx", 3, Domain::Derivative}, {"dndy", 3, Domain::Derivative}};
        spec.resultWidth = 1;
    } else {
        spec.args = {{"roughnessXY", 2, Domain::UnitInterval}, {"deltaU", 2, Domain::Derivative}, {"deltaV", 2, Domain::Derivative}};
        spec.resultWidth = o.kind == PortKind::AxisAligned ? 2 : 4;
        spec.resultIsMatrix = o.kind == PortKind::Anisotropic;
    }
    if (o.takesParameters) {
        spec.args.push_back({"sigma2", 1, Domain::Sigma2});
        if (o.kind != PortKind::Anisotropic) spec.args.push_back({"kappa", 1, Domain::Kappa});
    }
    return spec;
}

std::string signatureText(const DiagnoseOptions& o)
{
    const FunctionSpec spec = portSpec(o);
    std::string text = shaderTypeName(o.language, o.precision, spec.resultWidth, spec.resultIsMatrix) + " " + o.entry + "(";
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
        text += (i ? ", " : "") + shaderTypeName(o.language, o.precision, spec.args[i].width) + " " + spec.args[i].name;
    }
    return text + ")";
}

namespace {

// The wrapper the conformance run generates for the port's signature, with the port's file pasted
// after the shipped header's include (so the port may call specaa* helpers).
std::string withPort(const std::string& wrapper, const std::string& portText, Language language)
{
    const std::string include = language == Language::Glsl ? "#include \"specaa.glsl\"\n" : "#include \"specaa.hlsl\"\n";
    const std::size_t at = wrapper.find(include);
    if (at == std::string::npos) throw Error("internal: the wrapper has no header include");
    const std::size_t after = at + include.size();
    // A GLSL file's own #version line is the wrapper's to set: it becomes a comment (same line count).
    // Plain scans, not std::regex: libstdc++'s regex recurses per character and a long run of
    // blanks (the file may be 1 MiB) would overflow the stack.
    std::string text;
    text.reserve(portText.size() + 64);
    for (std::size_t lineStart = 0; lineStart < portText.size();) {
        std::size_t lineEnd = portText.find('\n', lineStart);
        if (lineEnd == std::string::npos) lineEnd = portText.size();
        std::size_t i = lineStart;
        while (i < lineEnd && (portText[i] == ' ' || portText[i] == '\t')) ++i;
        std::size_t j = i < lineEnd && portText[i] == '#' ? i + 1 : lineEnd;
        while (j < lineEnd && (portText[j] == ' ' || portText[j] == '\t')) ++j;
        const bool versionLine = language == Language::Glsl && j < lineEnd && portText.compare(j, 7, "version") == 0;
        if (versionLine) text += "// ";
        text.append(portText, lineStart, lineEnd - lineStart);
        if (lineEnd < portText.size()) text += '\n';
        lineStart = lineEnd + 1;
    }
    return wrapper.substr(0, after) + "#line 1\n" + text + "\n#line 100000\n" + wrapper.substr(after);
}

// Line numbers the compiler gives past the port's own lines (the wrapper after it starts at 100000)
// are its end: "NAME:100001:" becomes "NAME:<last line + 1> (end of file):".
std::string mapWrapperLines(std::string message, const std::string& portText)
{
    const std::size_t lines = static_cast<std::size_t>(std::count(portText.begin(), portText.end(), '\n')) + 1;
    for (std::size_t at = message.find(":1000"); at != std::string::npos; at = message.find(":1000", at + 1)) {
        std::size_t end = at + 1;
        while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
        if (end - at - 1 != 6 || end >= message.size() || message[end] != ':') continue;
        const std::string replacement = ":" + std::to_string(lines + 1) + " (end of file)";
        message.replace(at, end - at, replacement);
        at += replacement.size() - 1;
    }
    return message;
}

// The entry must not be a name the wrapper itself declares (its locals and buffers: a port called
// `invocation` would be shadowed, not called) or one the language reserves (gl_ in GLSL, and a
// leading __ in both): said as such, not as a signature mismatch.
void refuseReservedEntry(const DiagnoseOptions& o, const FunctionSpec& spec)
{
    const std::string shown = quoteBounded(o.entry);
    if (o.entry.rfind("gl_", 0) == 0 && o.language == Language::Glsl)
        throw Error(shown + ": names beginning gl_ are reserved in GLSL: rename the function");
    if (o.entry.rfind("__", 0) == 0) throw Error(shown + ": names beginning with two underscores are reserved: rename the function");
    FunctionSpec placeholder = spec;
    placeholder.name = "specaaDiagnosePortEntry";
    const std::string wrapper = computeWrapperSource(placeholder, o.language, o.precision);
    const std::string include = o.language == Language::Glsl ? "#include \"specaa.glsl\"\n" : "#include \"specaa.hlsl\"\n";
    const std::string own = wrapper.substr(wrapper.find(include) + include.size());
    auto isWordChar = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = own.find(o.entry); at != std::string::npos; at = own.find(o.entry, at + 1)) {
        const bool starts = at == 0 || (!isWordChar(own[at - 1]) && own[at - 1] != '.'); // not a swizzle or member
        const bool ends = at + o.entry.size() == own.size() || !isWordChar(own[at + o.entry.size()]);
        if (starts && ends) throw Error(shown + " is a name the harness's wrapper uses for its own variables: rename the function for the check");
    }
}

// A port takes its inputs as arguments and returns its result: a buffer, image or push constant of
// its own could read or overwrite the wrapper's (set 0, bindings 0 and 1). Its module must hold
// exactly the wrapper's two bindings and no push constants.
void refusePortResources(const DiagnoseOptions& o, const std::vector<std::uint32_t>& module)
{
    int bindings = 0;
    bool pushConstant = false;
    std::uint32_t foreignBinding = 0, foreignSet = 0;
    spirv::forEachInstruction(module, [&](const spirv::Instruction& instruction) {
        if (instruction.opcode == spv::OpDecorate && instruction.wordCount >= 4) {
            if (instruction.words[2] == spv::DecorationBinding) {
                ++bindings;
                if (instruction.words[3] > 1) foreignBinding = instruction.words[3];
            }
            if (instruction.words[2] == spv::DecorationDescriptorSet && instruction.words[3] != 0) foreignSet = instruction.words[3];
        }
        if (instruction.opcode == spv::OpVariable && instruction.wordCount >= 4 && instruction.words[3] == spv::StorageClassPushConstant) {
            pushConstant = true;
        }
    });
    if (bindings > 2 || foreignBinding || foreignSet || pushConstant) {
        throw PortRefused(quoteBounded(o.file.string(), 200) + " declares resources of its own (" +
                          (pushConstant ? std::string("push constants") : std::to_string(bindings - 2) + " more binding(s)") +
                          "): a filter port takes its inputs as arguments and binds nothing, or it could change the harness's buffers");
    }
}

// The most scalars a port may hold in function-local or private arrays: a filter needs a handful,
// and a driver's compiler was measured past 120 s and 3.3 GB on a 4,000,000-element local array
// (lavapipe, LLVM 15), so a large one is refused before the device sees it.
constexpr std::uint64_t kMaxPortLocalScalars = std::uint64_t{1} << 16;

void refuseLargeLocalStorage(const DiagnoseOptions& o, const std::vector<std::uint32_t>& module)
{
    std::map<std::uint32_t, std::uint64_t> constants, scalars; // id -> value; type id -> scalars it holds
    std::map<std::uint32_t, std::uint32_t> pointee;            // pointer type id -> pointee type id
    std::uint64_t total = 0;
    auto scalarsOf = [&](std::uint32_t type) {
        const auto found = scalars.find(type);
        return found == scalars.end() ? std::uint64_t{1} : found->second;
    };
    spirv::forEachInstruction(module, [&](const spirv::Instruction& in) {
        const std::uint32_t* w = in.words;
        switch (in.opcode) {
        case spv::OpConstant:
            if (in.wordCount >= 4) constants[w[2]] = w[3];
            break;
        case spv::OpTypeVector:
        case spv::OpTypeMatrix:
            if (in.wordCount >= 4) scalars[w[1]] = scalarsOf(w[2]) * w[3];
            break;
        case spv::OpTypeArray:
            if (in.wordCount >= 4) scalars[w[1]] = std::min(scalarsOf(w[2]) * (constants.count(w[3]) ? constants[w[3]] : 1), std::uint64_t{1} << 40);
            break;
        case spv::OpTypeStruct: {
            std::uint64_t sum = 0;
            for (std::uint32_t k = 2; k < in.wordCount; ++k) sum = std::min(sum + scalarsOf(w[k]), std::uint64_t{1} << 40);
            scalars[w[1]] = sum;
            break;
        }
        case spv::OpTypePointer:
            if (in.wordCount >= 4) pointee[w[1]] = w[3];
            break;
        case spv::OpVariable:
            if (in.wordCount >= 4 && (w[3] == spv::StorageClassFunction || w[3] == spv::StorageClassPrivate || w[3] == spv::StorageClassWorkgroup)) {
                total = std::min(total + scalarsOf(pointee[w[1]]), std::uint64_t{1} << 40);
            }
            break;
        default:
            break;
        }
    });
    if (total > kMaxPortLocalScalars) {
        throw PortRefused(quoteBounded(o.file.string(), 200) + " holds " + std::to_string(total) + " scalars of local storage (more than " +
                          std::to_string(kMaxPortLocalScalars) +
                          "): a filter port needs a handful, and a driver may not finish compiling such a shader");
    }
}

} // namespace

// Throws one line for a file that does not compile, lacks the entry, or has another signature.
std::vector<std::uint32_t> compilePort(const DiagnoseOptions& o, const CompileRecipe& recipe, const std::string& portText)
{
    const FunctionSpec spec = portSpec(o);
    const std::string wrapper = computeWrapperSource(spec, o.language, o.precision);
    ShaderSource source;
    source.language = o.language;
    source.stage = Stage::Compute;
    source.name = o.file.filename().string();
    source.includeDirs = {o.file.parent_path().empty() ? std::filesystem::path(".") : o.file.parent_path()};
    source.enable16BitTypes = o.precision == Precision::Fp16;
    // First the file on its own (an empty entry point after it): its own errors come first.
    const std::string mainMarker = o.language == Language::Glsl ? "layout(local_size_x" : "[[vk::binding(0, 0)]]";
    const std::size_t mainAt = wrapper.find(mainMarker);
    if (mainAt == std::string::npos) throw Error("internal: the wrapper has no entry point");
    source.text = withPort(wrapper.substr(0, mainAt), portText, o.language) +
                  (o.language == Language::Glsl ? "layout(local_size_x = 1) in;\nvoid main() {}\n" : "[numthreads(1, 1, 1)]\nvoid main() {}\n");
    try {
        (void)recipe.compile(source);
    } catch (const Error& e) {
        throw Error(quoteBounded(o.file.string(), 200) + " does not compile: " + boundedLine(mapWrapperLines(e.what(), portText), 400));
    }
    auto isWordChar = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    // The entry as a whole word followed by blanks and "(" (a call or a definition).
    auto namesEntry = [&] {
        for (std::size_t at = portText.find(o.entry); at != std::string::npos; at = portText.find(o.entry, at + 1)) {
            if (at > 0 && isWordChar(portText[at - 1])) continue;
            std::size_t k = at + o.entry.size();
            while (k < portText.size() && std::isspace(static_cast<unsigned char>(portText[k]))) ++k;
            if (k < portText.size() && portText[k] == '(') return true;
        }
        return false;
    };
    if (o.entry.empty() || !std::all_of(o.entry.begin(), o.entry.end(), isWordChar) || !namesEntry()) {
        throw Error("no function " + quoteBounded(o.entry) + " in " + quoteBounded(o.file.string(), 200));
    }
    refuseReservedEntry(o, spec);
    source.text = withPort(wrapper, portText, o.language);
    try {
        std::vector<std::uint32_t> module = recipe.compile(source);
        refusePortResources(o, module);
        refuseLargeLocalStorage(o, module);
        return module;
    } catch (const PortRefused&) {
        throw;
    } catch (const Error& e) {
        // The wrapper's own line numbers mean nothing to the user: keep the compiler's words only.
        std::string reason = e.what();
        const std::string prefix = "shader compile error: ";
        if (reason.compare(0, prefix.size(), prefix) == 0) {
            // "shader compile error: NAME:LINE: message" -> "message"
            const std::size_t colon = reason.find(':', prefix.size());
            std::size_t digits = colon == std::string::npos ? colon : colon + 1;
            while (digits != std::string::npos && digits < reason.size() && std::isdigit(static_cast<unsigned char>(reason[digits]))) ++digits;
            if (colon != std::string::npos && digits > colon + 1 && reason.compare(digits, 2, ": ") == 0) reason.erase(0, digits + 2);
        }
        throw Error(quoteBounded(o.entry) + " does not have the signature of " +
                    (o.kind == PortKind::NormalMap || o.kind == PortKind::LeanMap ? "a " : "an ") + std::string(kindName(o.kind)) + " port, " +
                    signatureText(o) + " (" + boundedLine(reason, 300) + ")");
    }
}

Deadline::Deadline(const DiagnoseOptions& o, std::size_t inputs)
    : seconds_(o.timeLimit),
      message_(quoteBounded(o.file.string(), 200) + ": the device did not finish compiling and running " + quoteBounded(o.entry) + " on " +
               std::to_string(inputs) + " inputs within " + std::to_string(o.timeLimit.count()) +
               " s (--time-limit; a loop without end, or a shader its compiler cannot finish)"),
      thread_([this] { watch(); })
{}

Deadline::~Deadline()
{
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void Deadline::watch()
{
    std::unique_lock<std::mutex> lock(mutex_);
    if (wake_.wait_for(lock, seconds_, [this] { return done_; })) return;
    std::cerr << "specaa: error: " << message_ << std::endl;
    std::_Exit(2);
}

} // namespace specaa::diagnosis
