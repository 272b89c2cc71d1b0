// specaa reference model of the compute forms (specaa_compute.glsl / .hlsl).
// SPDX-License-Identifier: MIT
//
// A compute form differences per-lane values across its 2x2 quad of subgroup lanes, one surface
// only. The model takes the four lanes' values and surface IDs (Quad, indexed [row * 2 + column]
// as in model_fragment.hpp) and the lane being shaded. Where the lane's own row (column) pair holds
// its surface the difference is ddxFine (ddyFine) of that pair, exactly as a fragment shader's;
// else that of the other row (column) where the three lanes it uses hold the lane's surface; else 0.
#pragma once

#include "specaa/model_fragment.hpp"

#include <cstdint>

namespace specaa::model {

using QuadSurfaces = Quad<std::uint32_t>;

template <class V> V quadDeltaX(const Quad<V>& quad, const QuadSurfaces& surfaceId, QuadPixel pixel)
{
    const int self = pixel.row * 2 + pixel.column;
    const std::uint32_t id = surfaceId[self];
    if (surfaceId[self ^ 1] == id) return ddxFine(quad, pixel);
    if (surfaceId[self ^ 2] == id && surfaceId[self ^ 3] == id) return ddxFine(quad, QuadPixel{pixel.column, 1 - pixel.row});
    return V(0);
}

template <class V> V quadDeltaY(const Quad<V>& quad, const QuadSurfaces& surfaceId, QuadPixel pixel)
{
    const int self = pixel.row * 2 + pixel.column;
    const std::uint32_t id = surfaceId[self];
    if (surfaceId[self ^ 2] == id) return ddyFine(quad, pixel);
    if (surfaceId[self ^ 1] == id && surfaceId[self ^ 3] == id) return ddyFine(quad, QuadPixel{1 - pixel.column, pixel.row});
    return V(0);
}

// specaaQuadTilePixel: index bits x0 y0 x1 y1 x2 y2.
struct TilePixel {
    std::uint32_t x = 0;
    std::uint32_t y = 0;
};
inline TilePixel quadTilePixel(std::uint32_t index)
{
    TilePixel p;
    for (int bit = 0; bit < 3; ++bit) {
        p.x |= ((index >> (2 * bit)) & 1U) << bit;
        p.y |= ((index >> (2 * bit + 1)) & 1U) << bit;
    }
    return p;
}

template <class T>
Mat2<T> filterAnisotropicCompute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropic(alpha2XY, quadDeltaX(halfvector2D, surfaceId, pixel), quadDeltaY(halfvector2D, surfaceId, pixel), sigma2);
}

template <class T> Vec2<T> filterAxisAlignedCompute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, const QuadSurfaces& surfaceId,
                                                    QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAxisAligned(alpha2XY, quadDeltaX(halfvector2D, surfaceId, pixel), quadDeltaY(halfvector2D, surfaceId, pixel), sigma2, kappa);
}

template <class T>
Mat2<T> filterAnisotropicStableCompute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropicStable(alpha2XY, quadDeltaX(halfvector2D, surfaceId, pixel), quadDeltaY(halfvector2D, surfaceId, pixel), sigma2);
}

template <class T> Vec2<T> filterAxisAlignedStableCompute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, const QuadSurfaces& surfaceId,
                                                          QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAxisAlignedStable(alpha2XY, quadDeltaX(halfvector2D, surfaceId, pixel), quadDeltaY(halfvector2D, surfaceId, pixel), sigma2, kappa);
}

template <class T> Vec2<T> filterKaplanyan2016Compute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, const QuadSurfaces& surfaceId,
                                                      QuadPixel pixel, T sigma2, T kappa)
{
    auto halfvectorSlope = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return slopeHalfvector(h); });
    return filterKaplanyan2016(alpha2XY, quadDeltaX(halfvectorSlope, surfaceId, pixel), quadDeltaY(halfvectorSlope, surfaceId, pixel), sigma2, kappa);
}

template <class T>
T filterIsotropicCompute(T alpha2, const Quad<Vec3<T>>& normalWS, const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropic(alpha2, quadDeltaX(normalWS, surfaceId, pixel), quadDeltaY(normalWS, surfaceId, pixel), sigma2, kappa);
}

template <class T>
T filterIsotropicMaxEigenvalueCompute(T alpha2, const Quad<Vec3<T>>& normalWS, const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicMaxEigenvalue(alpha2, quadDeltaX(normalWS, surfaceId, pixel), quadDeltaY(normalWS, surfaceId, pixel), sigma2, kappa);
}

template <class T>
T filterIsotropicSumEigenvaluesCompute(T alpha2, const Quad<Vec3<T>>& normalWS, const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicSumEigenvalues(alpha2, quadDeltaX(normalWS, surfaceId, pixel), quadDeltaY(normalWS, surfaceId, pixel), sigma2, kappa);
}

template <class T> T filterIsotropicNormalMappedCompute(T alpha2, const Quad<Vec3<T>>& normalWS, T averageNormalLength, const QuadSurfaces& surfaceId,
                                                        QuadPixel pixel, T sigma2, T kappa)
{
    return filterIsotropicNormalMapped(alpha2, quadDeltaX(normalWS, surfaceId, pixel), quadDeltaY(normalWS, surfaceId, pixel), averageNormalLength,
                                       sigma2, kappa);
}

template <class T> Mat2<T> filterAnisotropicNormalMappedCompute(Vec2<T> alpha2XY, const Quad<Vec3<T>>& halfvectorTS, Mat2<T> mapAlpha2Matrix,
                                                                const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2)
{
    auto halfvector2D = mapQuad(halfvectorTS, [](const Vec3<T>& h) { return projectedHalfvector(h); });
    return filterAnisotropicNormalMapped(alpha2XY, quadDeltaX(halfvector2D, surfaceId, pixel), quadDeltaY(halfvector2D, surfaceId, pixel),
                                         mapAlpha2Matrix, sigma2);
}

template <class T> T filterKaplanyan2016DeferredCompute(T alpha2, const Quad<Vec3<T>>& normalWS, const Quad<Vec3<T>>& tangentWS,
                                                        const Quad<Vec3<T>>& bitangentWS, const Quad<Vec3<T>>& frameNormalWS,
                                                        const QuadSurfaces& surfaceId, QuadPixel pixel, T sigma2, T kappa)
{
    Quad<Vec2<T>> quadAverageNormalSlope;
    for (int row = 0; row < 2; ++row) {
        for (int column = 0; column < 2; ++column) {
            const QuadPixel at{column, row};
            const int i = row * 2 + column;
            const T towardX = column == 0 ? T(0.5) : T(-0.5);
            const T towardY = row == 0 ? T(0.5) : T(-0.5);
            Vec3<T> average = normalWS[i] + quadDeltaX(normalWS, surfaceId, at) * towardX + quadDeltaY(normalWS, surfaceId, at) * towardY;
            Vec3<T> averageTS(dot(tangentWS[i], average), dot(bitangentWS[i], average), dot(frameNormalWS[i], average));
            T z = abs(averageTS.z);
            quadAverageNormalSlope[i] = Vec2<T>(averageTS.x / z, averageTS.y / z);
        }
    }
    return filterKaplanyan2016Deferred(alpha2, quadDeltaX(quadAverageNormalSlope, surfaceId, pixel),
                                       quadDeltaY(quadAverageNormalSlope, surfaceId, pixel), sigma2, kappa);
}

} // namespace specaa::model
