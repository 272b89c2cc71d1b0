// parallelFor: split [0, count) into one contiguous range per hardware thread.
#pragma once

#include <algorithm>
#include <cstddef>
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

} // namespace specaa
