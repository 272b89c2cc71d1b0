// parallelFor: split [0, count) into one contiguous range per hardware thread.
// runJobsOnAllCores: run job(0) ... job(count - 1), each once, on all cores, taken in turn.
#pragma once

#include "common/error.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace specaa {

template <class Body> void parallelFor(std::size_t count, Body body)
{
    const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), count / 4096 + 1));
    if (threads == 1) {
        body(std::size_t{0}, count);
        return;
    }
    std::vector<std::jthread> workers;
    const std::size_t step = (count + threads - 1) / threads;
    for (std::size_t begin = 0; begin < count; begin += step) {
        workers.emplace_back([=] { body(begin, std::min(count, begin + step)); });
    }
}

// Jobs of uneven length (compiling shaders) are handed out one at a time. Every job runs even if
// one fails; the first failure's message is then thrown as specaa::Error.
template <class Job> void runJobsOnAllCores(std::size_t count, Job job)
{
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::string firstError;
    auto worker = [&] {
        for (std::size_t index = next++; index < count; index = next++) {
            try {
                job(index);
            } catch (const std::exception& e) {
                std::lock_guard lock(mutex);
                if (firstError.empty()) firstError = e.what();
            }
        }
    };
    std::vector<std::future<void>> workers;
    for (unsigned t = 0; t < std::max(1U, std::thread::hardware_concurrency()); ++t) workers.push_back(std::async(std::launch::async, worker));
    for (auto& w : workers) w.get();
    if (!firstError.empty()) throw Error(firstError);
}

} // namespace specaa
