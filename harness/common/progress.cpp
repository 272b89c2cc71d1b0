#include "common/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace specaa {

namespace {

// The rate is trusted once this much work has been timed: less measures start-up, not throughput.
constexpr double kMinSecondsForEstimate = 1.0;
constexpr double kEstimateThresholdSeconds = 60.0;

std::string formatRate(double perSecond)
{
    char text[32];
    if (perSecond >= 1e6)
        std::snprintf(text, sizeof text, "%.1f M", perSecond / 1e6);
    else if (perSecond >= 1e3)
        std::snprintf(text, sizeof text, "%.1f k", perSecond / 1e3);
    else
        std::snprintf(text, sizeof text, "%.0f", perSecond);
    return text;
}

} // namespace

std::string formatDuration(double seconds)
{
    char text[48];
    if (!std::isfinite(seconds) || seconds > 1e9) return "longer than 30 years";
    if (seconds < 90)
        std::snprintf(text, sizeof text, "%.0f s", seconds);
    else if (seconds < 5400)
        std::snprintf(text, sizeof text, "%.0f min", seconds / 60);
    else if (seconds < 3 * 86400)
        std::snprintf(text, sizeof text, "%.1f hours", seconds / 3600);
    else
        std::snprintf(text, sizeof text, "%.0f days", seconds / 86400);
    return text;
}

Progress::Progress(std::string task, std::string unit, std::uint64_t totalWork, std::string stepUnit, std::uint64_t totalSteps)
    : task_(std::move(task)), unit_(std::move(unit)), stepUnit_(std::move(stepUnit)), totalWork_(totalWork), totalSteps_(totalSteps),
      terminal_(isatty(STDERR_FILENO) != 0)
{}

Progress::~Progress() { finish(); }

void Progress::advance(std::uint64_t work)
{
    work_ += work;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!estimated_ && elapsed >= kMinSecondsForEstimate && work_ > 0) {
        estimated_ = true;
        const double rate = static_cast<double>(work_) / elapsed;
        const double remaining = static_cast<double>(totalWork_ - std::min(work_, totalWork_)) / rate;
        if (remaining > kEstimateThresholdSeconds) {
            if (drawn_) std::fputs("\r\033[K", stderr);
            std::fprintf(stderr, "specaa: %s: %llu %s to go at %s %s/s: about %s\n", task_.c_str(),
                         static_cast<unsigned long long>(totalWork_ - work_), unit_.c_str(), formatRate(rate).c_str(), unit_.c_str(),
                         formatDuration(remaining).c_str());
            drawn_ = false;
        }
    }
    redraw();
}

void Progress::stepDone()
{
    ++steps_;
    redraw();
}

void Progress::finish()
{
    if (terminal_ && drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
}

void Progress::redraw()
{
    if (!terminal_) return;
    const auto now = Clock::now();
    if (drawn_ && now - lastDraw_ < std::chrono::milliseconds(250)) return;
    lastDraw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(work_) / elapsed : 0.0;
    const std::string left = rate > 0 ? formatDuration(static_cast<double>(totalWork_ - std::min(work_, totalWork_)) / rate) : "?";
    std::fprintf(stderr, "\r\033[K%s: %llu/%llu %s, %s %s/s, %s left", task_.c_str(), static_cast<unsigned long long>(steps_),
                 static_cast<unsigned long long>(totalSteps_), stepUnit_.c_str(), formatRate(rate).c_str(), unit_.c_str(), left.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

StatusLine::StatusLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO) != 0) {}

StatusLine::~StatusLine()
{
    if (enabled_) std::fputs("\r\033[K", stderr);
}

void StatusLine::show(const std::string& text) const
{
    if (!enabled_) return;
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
}

} // namespace specaa
