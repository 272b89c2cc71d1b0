// Progress of a long run: a status line on a terminal and, once measured, an estimate of a run
// that will take more than a minute.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace specaa {

[[nodiscard]] std::string formatDuration(double seconds);

class Progress {
public:
    // `totalWork` in `unit`s (e.g. inputs), `totalSteps` the `stepUnit`s (cases, frames) that make it up.
    // The status line goes to stderr only when stderr is a terminal, so reports, pipes and logs never
    // see it; the estimate is one line on stderr, printed once, whatever stderr is.
    Progress(std::string task, std::string unit, std::uint64_t totalWork, std::string stepUnit, std::uint64_t totalSteps);
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    ~Progress();

    void advance(std::uint64_t work);
    void stepDone();
    // Clears the status line (also done by the destructor).
    void finish();

private:
    using Clock = std::chrono::steady_clock;
    void redraw();

    std::string task_, unit_, stepUnit_;
    std::uint64_t totalWork_, totalSteps_;
    std::uint64_t work_ = 0, steps_ = 0;
    Clock::time_point start_ = Clock::now();
    Clock::time_point lastDraw_{};
    bool terminal_ = false;
    bool estimated_ = false;
    bool drawn_ = false;
};

// A status line for work measured in phases, not counted units (specaa trade: "scene: variants,
// frame 3/16"): on a terminal only, one line rewritten in place, cleared at the end.
class StatusLine {
public:
    explicit StatusLine(bool enabled);
    StatusLine(const StatusLine&) = delete;
    StatusLine& operator=(const StatusLine&) = delete;
    ~StatusLine();
    void show(const std::string& text) const;

private:
    bool enabled_;
};

} // namespace specaa
