// specaa reference model of the fragment forms (specaa_fragment.glsl / .hlsl).
// SPDX-License-Identifier: MIT
//
// A fragment form differentiates per-pixel values with fine derivatives over its 2x2 quad. The
// model takes the four pixels' values (Quad, indexed [row * 2 + column], row 0 = the even y) and
// the pixel being shaded, evaluates the same op sequence at each quad pixel where the shader
// differentiates a derived value, and differences as the hardware does:
//   ddxFine = value(row, 1) - value(row, 0),  ddyFine = value(1, column) - value(0, column).
#pragma once

#include "specaa/model.hpp"

#include <array>

namespace specaa::model {

template <class V> using Quad = std::array<V, 4>;

struct QuadPixel {
    int column = 0; // 0 for an even x, 1 for an odd x
    int row = 0;    // 0 for an even y, 1 for an odd y
};

template <class V> V ddxFine(const Quad<V>& quad, QuadPixel pixel) { return quad[pixel.row * 2 + 1] - quad[pixel.row * 2]; }
template <class V> V ddyFine(const Quad<V>& quad, QuadPixel pixel) { return quad[2 + pixel.column] - quad[pixel.column]; }

template <class V, class F> auto mapQuad(const Quad<V>& quad, F f)
{
    return Quad<decltype(f(quad[0]))>{f(quad[0]), f(quad[1]), f(quad[2]), f(quad[3])};
}

template <class T> Mat2<T> filterAnisotropicFragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropic(alpha2XY, ddxFine(halfvector2D, pixel), ddyFine(halfvector2D, pixel), sigma2);
}

template <class T> Vec2<T> filterAxisAlignedFragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAxisAligned(alpha2XY, ddxFine(halfvector2D, pixel), ddyFine(halfvector2D, pixel), sigma2, kappa);
}

template <class T> Mat2<T> filterAnisotropicStableFragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropicStable(alpha2XY, ddxFine(halfvector2D, pixel), ddyFine(halfvector2D, pixel), sigma2);
}

template <class T> Vec2<T> filterAxisAlignedStableFragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAxisAlignedStable(alpha2XY, ddxFine(halfvector2D, pixel), ddyFine(halfvector2D, pixel), sigma2, kappa);
}

template <class T> Vec2<T> filterKaplanyan2016Fragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvectorSlope = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return slopeHalfvector(h); });
    return filterKaplanyan2016(alpha2XY, ddxFine(halfvectorSlope, pixel), ddyFine(halfvectorSlope, pixel), sigma2, kappa);
}

template <class T> T filterIsotropicFragment(T alpha2, const Quad<Vec3<T>>& normalWS, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropic(alpha2, ddxFine(normalWS, pixel), ddyFine(normalWS, pixel), sigma2, kappa);
}

template <class T> T filterIsotropicMaxEigenvalueFragment(T alpha2, const Quad<Vec3<T>>& normalWS, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicMaxEigenvalue(alpha2, ddxFine(normalWS, pixel), ddyFine(normalWS, pixel), sigma2, kappa);
}

template <class T> T filterIsotropicSumEigenvaluesFragment(T alpha2, const Quad<Vec3<T>>& normalWS, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicSumEigenvalues(alpha2, ddxFine(normalWS, pixel), ddyFine(normalWS, pixel), sigma2, kappa);
}

template <class T>
T filterIsotropicNormalMappedFragment(T alpha2, const Quad<Vec3<T>>& normalWS, T averageNormalLength, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicNormalMapped(alpha2, ddxFine(normalWS, pixel), ddyFine(normalWS, pixel), averageNormalLength, sigma2, kappa);
}

template <class T>
Mat2<T> filterAnisotropicNormalMappedFragment(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, Mat2<T> mapAlpha2Matrix, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropicNormalMapped(alpha2XY, ddxFine(halfvector2D, pixel), ddyFine(halfvector2D, pixel), mapAlpha2Matrix, sigma2);
}

// fragCoord holds each quad pixel's gl_FragCoord.xy / SV_Position.xy.
template <class T> T filterKaplanyan2016DeferredFragment(T alpha2, const Quad<Vec3<T>>& normalWS, const Quad<Vec3<T>>& tangentWS,
                                                         const Quad<Vec3<T>>& bitangentWS, const Quad<Vec3<T>>& frameNormalWS,
                                                         const Quad<Vec2<T>>& fragCoord, QuadPixel pixel, T sigma2, T kappa)
{
    Quad<Vec2<T>> quadAverageNormalSlope;
    for (int row = 0; row < 2; ++row) {
        for (int column = 0; column < 2; ++column) {
            const QuadPixel at{column, row};
            const int i = row * 2 + column;
            Vec2<T> scaled(floor(fragCoord[i].x) * T(0.5), floor(fragCoord[i].y) * T(0.5));
            Vec2<T> towardQuadCentre(T(0.5) - T(2) * (scaled.x - floor(scaled.x)), T(0.5) - T(2) * (scaled.y - floor(scaled.y)));
            Vec3<T> dx = ddxFine(normalWS, at);
            Vec3<T> dy = ddyFine(normalWS, at);
            Vec3<T> average = normalWS[i] + dx * towardQuadCentre.x + dy * towardQuadCentre.y;
            Vec3<T> averageTS(dot(tangentWS[i], average), dot(bitangentWS[i], average), dot(frameNormalWS[i], average));
            T z = abs(averageTS.z);
            quadAverageNormalSlope[i] = Vec2<T>(averageTS.x / z, averageTS.y / z);
        }
    }
    return filterKaplanyan2016Deferred(alpha2, ddxFine(quadAverageNormalSlope, pixel), ddyFine(quadAverageNormalSlope, pixel), sigma2, kappa);
}

} // namespace specaa::model
