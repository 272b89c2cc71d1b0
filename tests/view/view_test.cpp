// specaa view under Xvfb: the viewer starts on lavapipe, renders what specaa trade renders, reacts
// to a key sent through the X server (xdotool), exits 0 on Escape and Ctrl+C, and records no
// validation message. Xvfb and xdotool are required (bootstrap.sh installs them): a missing one
// fails these tests, it never skips them.
#include "common/process.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace {

using specaa::test::lineCount;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

constexpr int kUsageOrSetupError = 2;
// Each wait is bounded: a viewer that hangs fails its test instead of stalling the suite. Frames
// at 64 x 64 take milliseconds on lavapipe; the first pipeline compile about a second.
constexpr double kStartSeconds = 30;
constexpr double kExitSeconds = 20;

bool onPath(const std::string& program) { return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0; }

// A child process with its stdout on a pipe (read line by line) and its stderr in a file.
class Child {
public:
    Child(const std::vector<std::string>& arguments, const std::vector<std::string>& extraEnvironment, const std::string& errPath, int displayFd = -1)
    {
        int out[2];
        if (pipe(out) != 0) return;
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], 1);
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (displayFd >= 0) posix_spawn_file_actions_adddup2(&actions, displayFd, 3); // Xvfb -displayfd 3
        std::vector<std::string> environment(extraEnvironment);
        for (char** e = environ; *e; ++e) {
            if (std::strncmp(*e, "DISPLAY=", 8) != 0) environment.emplace_back(*e);
        }
        std::vector<char*> argv, envp;
        for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        for (const auto& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
        envp.push_back(nullptr);
        if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&actions);
        close(out[1]);
        out_ = out[0];
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child()
    {
        if (pid_ > 0 && exitCode_ < 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
        if (out_ >= 0) close(out_);
    }

    [[nodiscard]] bool started() const { return pid_ > 0; }
    [[nodiscard]] pid_t pid() const { return pid_; }
    [[nodiscard]] const std::string& output() const { return output_; }

    // Reads stdout until it holds `text` (after `from`); false after `seconds` or at end of output.
    bool waitFor(const std::string& text, double seconds, std::size_t from = 0)
    {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (output_.find(text, from) == std::string::npos) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
            if (left <= 0) return false;
            pollfd fd{out_, POLLIN, 0};
            if (poll(&fd, 1, int(left)) <= 0) return false;
            char buffer[4096];
            const ssize_t n = read(out_, buffer, sizeof buffer);
            if (n <= 0) return false;
            output_.append(buffer, std::size_t(n));
        }
        return true;
    }

    // The exit status, or -1 when it is still running after `seconds` (then it is killed).
    int wait(double seconds)
    {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < deadline) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                char buffer[4096];
                for (ssize_t n; (n = read(out_, buffer, sizeof buffer)) > 0;) output_.append(buffer, std::size_t(n));
                return exitCode_;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return -1;
    }

private:
    pid_t pid_ = -1;
    int out_ = -1;
    int exitCode_ = -1;
    std::string output_;
};

// An Xvfb server on a display number it picks itself (-displayfd), stopped with the test.
class ViewTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        ASSERT_TRUE(onPath("Xvfb")) << "Xvfb is missing (Debian: apt-get install xvfb; bootstrap.sh installs it)";
        dir_ = scratchDirectory("view-" + std::to_string(getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        int display[2];
        ASSERT_EQ(pipe(display), 0);
        xvfb_ = std::make_unique<Child>(std::vector<std::string>{"/bin/sh", "-c", "exec Xvfb -displayfd 3 -nolisten tcp -screen 0 320x240x24"},
                                        std::vector<std::string>{}, (dir_ / "xvfb.err").string(), display[1]);
        close(display[1]);
        std::string number;
        pollfd fd{display[0], POLLIN, 0};
        char c = 0;
        while (poll(&fd, 1, 10000) > 0 && read(display[0], &c, 1) == 1 && c != '\n') number += c;
        close(display[0]);
        ASSERT_FALSE(number.empty()) << "Xvfb did not start within 10 s: " << readFile(dir_ / "xvfb.err");
        display_ = ":" + number;
    }
    void TearDown() override
    {
        if (xvfb_ && xvfb_->started()) {
            kill(xvfb_->pid(), SIGTERM);
            xvfb_->wait(5);
        }
    }

    std::unique_ptr<Child> startViewer(const std::string& arguments, const std::vector<std::string>& environment = {})
    {
        std::vector<std::string> argv{SPECAA_BINARY, "view", "--validation"};
        std::istringstream words(arguments);
        for (std::string w; words >> w;) argv.push_back(w);
        std::vector<std::string> variables(environment);
        variables.push_back("DISPLAY=" + display_);
        return std::make_unique<Child>(argv, variables, (dir_ / "view.err").string());
    }
    // xdotool against the viewer's window (found by its title); true when it succeeded.
    bool xdotool(const std::string& arguments)
    {
        return std::system(("DISPLAY=" + display_ + " timeout 10 xdotool search --sync --name 'specaa view' " + arguments + " >>" +
                            (dir_ / "xdotool.log").string() + " 2>&1")
                               .c_str()) == 0;
    }
    // trade's frame-0 images of `variant` (and of none) in sparkle at size x size.
    void renderWithTrade(const std::string& variant, int size)
    {
        const auto result = runSpecaa("trade --no-progress --no-timing --scene sparkle --variant " + variant + " --size " + std::to_string(size) +
                                      " --reference-samples 16 --frames 2 --output " + (dir_ / "trade").string());
        ASSERT_EQ(result.exitCode, 0) << result.err;
    }
    void expectNoValidationMessages(const Child& viewer)
    {
        const std::string err = readFile(dir_ / "view.err");
        EXPECT_EQ(err.find("validation"), std::string::npos) << err;
        EXPECT_EQ(viewer.output().find("validation"), std::string::npos) << viewer.output();
    }

    std::filesystem::path dir_;
    std::string display_;
    std::unique_ptr<Child> xvfb_;
};

OIIO::ImageBufAlgo::CompareResults compareImages(const std::filesystem::path& a, const std::filesystem::path& b)
{
    OIIO::ImageBuf first(a.string()), second(b.string());
    EXPECT_TRUE(first.read()) << a << ": " << first.geterror();
    EXPECT_TRUE(second.read()) << b << ": " << second.geterror();
    EXPECT_EQ(first.spec().width, second.spec().width);
    EXPECT_EQ(first.spec().height, second.spec().height);
    return OIIO::ImageBufAlgo::compare(first, second, 1e30F, 1e30F);
}

// The same SPIR-V (trade/passes), the same device, size and camera frame give the same floats, and
// both go through one tone map, gamma and 8-bit rounding (trade/metrics): identical bytes are
// expected. The bound allows one 8-bit level on any pixel, for a driver that compiled the two
// pipelines' arithmetic differently; a wrong variant, frame, size or encoding is far above it.
constexpr double kOneLevel = 1.0 / 255.0 + 1e-6;

TEST_F(ViewTest, ScreenshotMatchesTradeRender)
{
    renderWithTrade("isotropic-jcgt", 64);
    // --paused keeps the camera at frame 0, the frame trade writes; three frames exercise the loop.
    auto viewer = startViewer("--scene sparkle --variant isotropic-jcgt --size 64x64 --frames 3 --paused --screenshot " +
                              (dir_ / "view.png").string() + " --trade-json " + (dir_ / "trade" / "trade.json").string());
    ASSERT_TRUE(viewer->started());
    ASSERT_EQ(viewer->wait(kStartSeconds + kExitSeconds), 0) << readFile(dir_ / "view.err") << viewer->output();
    // The state line (the window title's text) carries the report's RMSE of this scene and variant.
    const auto report = nlohmann::json::parse(readFile(dir_ / "trade" / "trade.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    double reported = -1;
    for (const auto& v : report["scenes"][0]["variants"]) {
        if (v["id"] == "isotropic-jcgt") reported = v["rmseToneMapped"];
    }
    char expected[64];
    std::snprintf(expected, sizeof expected, "trade: RMSE %.4f", reported);
    EXPECT_NE(viewer->output().find(expected), std::string::npos) << expected << " in " << viewer->output();
    // The report was made with --no-timing: the line says so (it showed "time -1.00x").
    EXPECT_NE(viewer->output().find("time not measured"), std::string::npos) << viewer->output();
    EXPECT_EQ(viewer->output().find("-1.00x"), std::string::npos) << viewer->output();
    const auto same = compareImages(dir_ / "view.png", dir_ / "trade" / "sparkle" / "isotropic-jcgt.png");
    EXPECT_LE(same.maxerror, kOneLevel);
    // Not an empty frame: unfiltered shading differs from the filtered one (RMSE 0.03 at 128 px).
    EXPECT_GT(compareImages(dir_ / "view.png", dir_ / "trade" / "sparkle" / "none.png").rms_error, 1e-3);
    expectNoValidationMessages(*viewer);
}

TEST_F(ViewTest, KeySwitchesVariantAndChangesImage)
{
    ASSERT_TRUE(onPath("xdotool")) << "xdotool is missing (Debian: apt-get install xdotool; bootstrap.sh installs it)";
    renderWithTrade("ss2x2", 64);
    auto viewer = startViewer("--scene sparkle --variant none --size 64x64 --paused --screenshot " + (dir_ / "view.png").string());
    ASSERT_TRUE(viewer->started());
    ASSERT_TRUE(viewer->waitFor("showing sparkle | none ", kStartSeconds)) << viewer->output() << readFile(dir_ / "view.err");
    // Right is the next variant in the table: none -> ss2x2. Escape only once its frame is shown.
    ASSERT_TRUE(xdotool("windowfocus --sync key Right")) << readFile(dir_ / "xdotool.log");
    ASSERT_TRUE(viewer->waitFor("showing sparkle | ss2x2 ", kStartSeconds)) << viewer->output();
    // P prints the state again, without "showing".
    ASSERT_TRUE(xdotool("windowfocus --sync key p")) << readFile(dir_ / "xdotool.log");
    ASSERT_TRUE(viewer->waitFor("specaa view: sparkle | ss2x2 ", kStartSeconds)) << viewer->output();
    // xdotool's status is not asserted here: the window closes between the key's press and its
    // release, and xdotool reports the release's BadWindow. The viewer's exit status is the check.
    xdotool("windowfocus --sync key Escape");
    ASSERT_EQ(viewer->wait(kExitSeconds), 0) << readFile(dir_ / "view.err") << readFile(dir_ / "xdotool.log");
    EXPECT_LE(compareImages(dir_ / "view.png", dir_ / "trade" / "sparkle" / "ss2x2.png").maxerror, kOneLevel);
    // The image changed: 2x2 supersampling against one sample, in a scene that aliases (RMSE ~0.05).
    EXPECT_GT(compareImages(dir_ / "view.png", dir_ / "trade" / "sparkle" / "none.png").rms_error, 1e-3);
    expectNoValidationMessages(*viewer);
}

// A user's asset (--model) is a scene of the viewer as it is of specaa trade: the same rasterised
// pixels (maps and clear coats included: ClearCoatTest has both), and the variant keys step over
// the variants the scene does not run (the analytic-only diagnoses after isotropic-jcgt-albedo).
TEST_F(ViewTest, ModelIsShownAsTradeRendersIt)
{
    ASSERT_TRUE(onPath("xdotool")) << "xdotool is missing (Debian: apt-get install xdotool; bootstrap.sh installs it)";
    const std::string model = "/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf";
    ASSERT_TRUE(std::filesystem::exists(model)) << model << " is missing: apt-get install assimp-testmodels";
    const auto trade = runSpecaa("trade --no-progress --no-timing --model " + model +
                                 " --variant map-variance --size 64 --reference-samples 16 --frames 2 --output " + (dir_ / "trade").string());
    ASSERT_EQ(trade.exitCode, 0) << trade.err;
    auto viewer =
        startViewer("--model " + model + " --variant isotropic-jcgt-albedo --size 64x64 --paused --screenshot " + (dir_ / "view.png").string());
    ASSERT_TRUE(viewer->started());
    ASSERT_TRUE(viewer->waitFor("showing ClearCoatTest | isotropic-jcgt-albedo ", kStartSeconds)) << viewer->output() << readFile(dir_ / "view.err");
    ASSERT_TRUE(xdotool("windowfocus --sync key Right")) << readFile(dir_ / "xdotool.log");
    ASSERT_TRUE(viewer->waitFor("showing ClearCoatTest | map-variance ", kStartSeconds)) << viewer->output() << readFile(dir_ / "view.err");
    xdotool("windowfocus --sync key Escape");
    ASSERT_EQ(viewer->wait(kExitSeconds), 0) << readFile(dir_ / "view.err") << readFile(dir_ / "xdotool.log");
    EXPECT_LE(compareImages(dir_ / "view.png", dir_ / "trade" / "ClearCoatTest" / "map-variance.png").maxerror, kOneLevel);
    EXPECT_GT(compareImages(dir_ / "view.png", dir_ / "trade" / "ClearCoatTest" / "none.png").rms_error, 1e-4)
        << "the filter changes the mapped materials";
    expectNoValidationMessages(*viewer);
}

TEST_F(ViewTest, ParameterAndSceneKeysChangeWhatIsShown)
{
    ASSERT_TRUE(onPath("xdotool")) << "xdotool is missing (Debian: apt-get install xdotool; bootstrap.sh installs it)";
    auto viewer = startViewer("--scene sparkle --size 64x64 --paused");
    ASSERT_TRUE(viewer->started());
    ASSERT_TRUE(viewer->waitFor("alpha 0.03 x 0.03, sigma2 0.1592, kappa 0.18", kStartSeconds)) << viewer->output();
    // Each key's new value appears in the next "showing" line (sparkle: alpha 0.03, sigma2 1/(2 pi)).
    const std::pair<const char*, const char*> steps[] = {
        {"q", "alpha 0.0375 x 0.0375, sigma2 0.1592, kappa 0.18"}, // x 1.25
        {"w", "alpha 0.0375 x 0.0375, sigma2 0.1989, kappa 0.18"}, // x 1.25
        {"d", "alpha 0.0375 x 0.0375, sigma2 0.1989, kappa 0.16"}, // - 0.02
        {"0", "alpha 0.03 x 0.03, sigma2 0.1592, kappa 0.18"},     // the scene's own
        {"h", "heat map | paused | live RMSE"},
        {"Tab", "showing horizon | none "}, // the next built-in scene
    };
    for (const auto& [key, expected] : steps) {
        const std::size_t from = viewer->output().size();
        ASSERT_TRUE(xdotool(std::string("windowfocus --sync key ") + key)) << readFile(dir_ / "xdotool.log");
        ASSERT_TRUE(viewer->waitFor(expected, kStartSeconds, from)) << key << ": " << viewer->output();
    }
    kill(viewer->pid(), SIGINT);
    EXPECT_EQ(viewer->wait(kExitSeconds), 0) << readFile(dir_ / "view.err");
    expectNoValidationMessages(*viewer);
}

TEST_F(ViewTest, ResizeAndZeroSizeRecreateTheSwapchain)
{
    ASSERT_TRUE(onPath("xdotool")) << "xdotool is missing (Debian: apt-get install xdotool; bootstrap.sh installs it)";
    auto viewer = startViewer("--size 64x64 --screenshot " + (dir_ / "view.png").string());
    ASSERT_TRUE(viewer->started());
    ASSERT_TRUE(viewer->waitFor("64x64 px", kStartSeconds)) << viewer->output() << readFile(dir_ / "view.err");
    // 1 x 1 is below the renderer's 2 x 2: the viewer takes the path of a minimised window (no
    // frame until it grows back; a bare Xvfb has no window manager to minimise it for real).
    ASSERT_TRUE(xdotool("windowsize --sync 1 1")) << readFile(dir_ / "xdotool.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_TRUE(xdotool("windowsize --sync 96 80")) << readFile(dir_ / "xdotool.log");
    ASSERT_TRUE(viewer->waitFor("96x80 px", kStartSeconds)) << viewer->output();
    kill(viewer->pid(), SIGINT); // Ctrl+C: a clean exit, status 0, screenshot written
    ASSERT_EQ(viewer->wait(kExitSeconds), 0) << readFile(dir_ / "view.err");
    OIIO::ImageBuf shot((dir_ / "view.png").string());
    ASSERT_TRUE(shot.read()) << shot.geterror();
    EXPECT_EQ(shot.spec().width, 96);
    EXPECT_EQ(shot.spec().height, 80);
    expectNoValidationMessages(*viewer);
}

// What a window manager's close button sends: a WM_PROTOCOLS client message carrying
// WM_DELETE_WINDOW (a bare Xvfb has no window manager, and xdotool 3.2016 cannot send one). Python's
// ctypes over libX11, which GLFW already needs.
constexpr const char* kSendCloseRequest = R"(import ctypes, sys
x11 = ctypes.CDLL("libX11.so.6")
x11.XOpenDisplay.restype = ctypes.c_void_p
x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
x11.XInternAtom.restype = ctypes.c_ulong
x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
class ClientMessage(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong), ("send_event", ctypes.c_int),
                ("display", ctypes.c_void_p), ("window", ctypes.c_ulong), ("message_type", ctypes.c_ulong),
                ("format", ctypes.c_int), ("data", ctypes.c_long * 5)]
class Event(ctypes.Union):
    _fields_ = [("xclient", ClientMessage), ("pad", ctypes.c_long * 24)]
x11.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long, ctypes.POINTER(Event)]
x11.XFlush.argtypes = [ctypes.c_void_p]
display = x11.XOpenDisplay(sys.argv[1].encode())
if not display:
    sys.exit("cannot open display " + sys.argv[1])
event = Event()
event.xclient.type = 33  # ClientMessage
event.xclient.window = int(sys.argv[2])
event.xclient.message_type = x11.XInternAtom(display, b"WM_PROTOCOLS", 0)
event.xclient.format = 32
event.xclient.data[0] = x11.XInternAtom(display, b"WM_DELETE_WINDOW", 0)
if not x11.XSendEvent(display, event.xclient.window, 0, 0, ctypes.byref(event)):
    sys.exit("XSendEvent failed")
x11.XFlush(display)
)";

TEST_F(ViewTest, CloseButtonExitsCleanly)
{
    ASSERT_TRUE(onPath("xdotool")) << "xdotool is missing (Debian: apt-get install xdotool; bootstrap.sh installs it)";
    ASSERT_TRUE(onPath("python3")) << "python3 is missing (bootstrap.sh installs it)";
    auto viewer = startViewer("--size 64x64 --paused --screenshot " + (dir_ / "view.png").string());
    ASSERT_TRUE(viewer->started());
    ASSERT_TRUE(viewer->waitFor("64x64 px", kStartSeconds)) << viewer->output() << readFile(dir_ / "view.err");
    ASSERT_EQ(std::system(("DISPLAY=" + display_ + " timeout 10 xdotool search --sync --name 'specaa view' >" + (dir_ / "window-id").string() +
                           " 2>>" + (dir_ / "xdotool.log").string())
                              .c_str()),
              0)
        << readFile(dir_ / "xdotool.log");
    // Every window the search names gets the request (a toolkit may own more than one of that name),
    // and it is sent again if the viewer has not gone after a while: in a fresh Debian root one
    // request was seen to go unanswered (cause not traced).
    std::vector<std::string> windowIds;
    std::istringstream found(readFile(dir_ / "window-id"));
    for (std::string id; std::getline(found, id);) {
        if (!id.empty()) windowIds.push_back(id);
    }
    ASSERT_FALSE(windowIds.empty());
    std::ofstream(dir_ / "close.py") << kSendCloseRequest;
    int exitCode = -1;
    for (int attempt = 0; attempt < 3 && exitCode == -1; ++attempt) {
        for (const std::string& windowId : windowIds) {
            ASSERT_EQ(std::system(("python3 " + (dir_ / "close.py").string() + " " + display_ + " " + windowId + " >>" +
                                   (dir_ / "close.log").string() + " 2>&1")
                                      .c_str()),
                      0)
                << readFile(dir_ / "close.log");
        }
        exitCode = viewer->wait(kExitSeconds / 3);
    }
    // The close request ends the viewer as Escape does: exit 0, the screenshot written.
    ASSERT_EQ(exitCode, 0) << readFile(dir_ / "view.err");
    EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "view.png"));
    expectNoValidationMessages(*viewer);
}

TEST_F(ViewTest, NoVulkanSurfaceFailsWithOneLine)
{
    // A display but no Vulkan driver: the loader then offers no window-surface support (or no
    // device); either way one line and exit 2, never a crash.
    auto viewer = startViewer("--frames 1", {"VK_ICD_FILENAMES=/nonexistent/icd.json", "VK_DRIVER_FILES=/nonexistent/icd.json"});
    ASSERT_TRUE(viewer->started());
    EXPECT_EQ(viewer->wait(kExitSeconds), kUsageOrSetupError);
    const std::string err = readFile(dir_ / "view.err");
    EXPECT_EQ(lineCount(err), 1) << err;
    EXPECT_EQ(err.rfind("specaa: error: no Vulkan", 0), 0U) << err;
}

TEST(View, NoDisplayFailsWithOneLine)
{
    const auto result = runSpecaa("view --frames 1", "-u DISPLAY -u WAYLAND_DISPLAY");
    EXPECT_EQ(result.exitCode, kUsageOrSetupError) << result.err;
    EXPECT_EQ(lineCount(result.err), 1) << result.err;
    EXPECT_NE(result.err.find("no window system"), std::string::npos) << result.err;
}

TEST(View, BadOptionsFailWithOneLineBeforeAWindowOpens)
{
    for (const char* arguments : {"view --size 5x5", "view --variant nonesuch", "view --scene nonesuch", "view --reference-samples 63",
                                  "view --trade-json /nonexistent/trade.json", "view --model /nonexistent.glb", "view --camera 0,0,1,0,0,0,40",
                                  "view --model /usr/share/assimp/models/glTF2/RecursiveNodes/RecursiveNodes.gltf",
                                  "view --model /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb --variant map-variance"}) {
        const auto result = runSpecaa(arguments, "-u DISPLAY");
        EXPECT_EQ(result.exitCode, kUsageOrSetupError) << arguments << ": " << result.err;
        EXPECT_EQ(lineCount(result.err), 1) << arguments << ": " << result.err;
        // Checked before the window system: the error names the option, not the missing display.
        EXPECT_EQ(result.err.find("no window system"), std::string::npos) << arguments << ": " << result.err;
    }
}

TEST(View, HelpListsTheKeys)
{
    const auto result = runSpecaa("view --help");
    EXPECT_EQ(result.exitCode, 0);
    for (const char* key : {"Right or N", "Tab", "Space", "Escape", "split screen", "heat map", "sigma2", "kappa"}) {
        EXPECT_NE(result.out.find(key), std::string::npos) << key;
    }
}

} // namespace
