#include "trade/taa.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>

namespace specaa::trade {

namespace {

double halton(std::uint32_t index, std::uint32_t base)
{
    double result = 0, fraction = 1.0 / base;
    for (; index > 0; index /= base, fraction /= base) result += fraction * (index % base);
    return result;
}

using Rgb = std::array<double, 3>;

Rgb toYCoCg(const Rgb& c) { return {0.25 * c[0] + 0.5 * c[1] + 0.25 * c[2], 0.5 * c[0] - 0.5 * c[2], -0.25 * c[0] + 0.5 * c[1] - 0.25 * c[2]}; }
Rgb fromYCoCg(const Rgb& y) { return {y[0] + y[1] - y[2], y[0] + y[2], y[0] - y[1] - y[2]}; }

Rgb pixel(const Image& image, int x, int y)
{
    x = std::clamp(x, 0, image.width - 1);
    y = std::clamp(y, 0, image.height - 1);
    const std::size_t i = 3 * (std::size_t(y) * image.width + x);
    return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

// Bilinear at pixel-centre coordinates (x, y) (pixel i's centre is i), edges clamped.
Rgb bilinear(const Image& image, double x, double y)
{
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    Rgb result{};
    for (int c = 0; c < 3; ++c) {
        const double top = (1 - fx) * pixel(image, x0, y0)[c] + fx * pixel(image, x0 + 1, y0)[c];
        const double bottom = (1 - fx) * pixel(image, x0, y0 + 1)[c] + fx * pixel(image, x0 + 1, y0 + 1)[c];
        result[c] = (1 - fy) * top + fy * bottom;
    }
    return result;
}

} // namespace

std::array<float, 2> taaJitter(std::uint32_t frame, std::uint32_t period)
{
    const std::uint32_t index = frame % std::max(period, 1U) + 1;
    return {float(halton(index, 2) - 0.5), float(halton(index, 3) - 0.5)};
}

TaaResolve::TaaResolve(double blend) : blend_(blend)
{
    if (!(blend > 0 && blend <= 1)) throw Error("--taa-blend: must be in (0, 1]");
}

const Image& TaaResolve::resolve(const Image& current, std::array<double, 2> motion)
{
    if (history_.rgb.empty()) {
        history_ = current;
        return history_;
    }
    if (history_.width != current.width || history_.height != current.height) throw Error("internal: TAA frames of different sizes");
    Image resolved = current;
    for (int y = 0; y < current.height; ++y) {
        for (int x = 0; x < current.width; ++x) {
            Rgb low{1e300, 1e300, 1e300}, high{-1e300, -1e300, -1e300};
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const Rgb neighbour = toYCoCg(pixel(current, x + dx, y + dy));
                    for (int c = 0; c < 3; ++c) {
                        low[c] = std::min(low[c], neighbour[c]);
                        high[c] = std::max(high[c], neighbour[c]);
                    }
                }
            }
            Rgb history = toYCoCg(bilinear(history_, x + motion[0], y + motion[1]));
            for (int c = 0; c < 3; ++c) history[c] = std::clamp(history[c], low[c], high[c]);
            const Rgb clamped = fromYCoCg(history), now = pixel(current, x, y);
            const std::size_t i = 3 * (std::size_t(y) * current.width + x);
            for (int c = 0; c < 3; ++c) resolved.rgb[i + c] = float(clamped[c] + blend_ * (now[c] - clamped[c]));
        }
    }
    history_ = std::move(resolved);
    return history_;
}

} // namespace specaa::trade
