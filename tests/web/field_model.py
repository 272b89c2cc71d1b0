"""The browser check's analytic surface, its filters in double precision, and the bounds a device's
readback must keep (docs/web.md, "Coarse derivatives").

The surface is the unit sphere's normal field under the inverse stereographic map of the screen:

    X = (x - cx) / S,  Y = (y - cy) / S,  q = 1 + X^2 + Y^2,  n = (2X, 2Y, 2 - q) / q

with (x, y) the fragment's window coordinates (pixel centres at .5). It is unit length by
construction, built from +, * and / only (no transcendental whose precision WebGL leaves open), and
its first and second derivatives are closed forms, so the difference between fine and coarse
derivatives has a bound from the field itself. The shaders in check.js compute the same n, in the
same order.

A GPU's derivatives of a per-pixel value v are differences inside the 2x2 quad: with (xb, yb) the
quad's lower corner pixel, fine dFdx at (x, y) is v(xb + 1, y) - v(xb, y) (the pixel's own row), and
coarse takes one row of the quad for all four pixels, v(xb + 1, y0) - v(xb, y0). dFdy likewise with
columns. The model computes exactly those differences of the double-precision field.
"""
import math
import struct


def f32(value):
    """value rounded to the nearest fp32, as a shader literal is."""
    return struct.unpack("f", struct.pack("f", value))[0]


WIDTH = 32
HEIGHT = 32
# Quarter-pixel centre and a power-of-two scale: X, Y, X^2 + Y^2 and q are exact in fp32.
CENTRE = (15.25, 16.75)
SCALE = 4.0
SIGMA2 = f32(0.159154943091895336)  # SPECAA_SIGMA2_JCGT2021
KAPPA = f32(0.18)                   # SPECAA_KAPPA_DEFAULT
ALPHA2 = f32(0.1)                   # the isotropic filter's material alpha2
ALPHA2_XY = (f32(0.05), f32(0.2))   # the axis-aligned and anisotropic filters' (alphaX^2, alphaY^2)
CHANNELS = ("isotropic", "axis-aligned x", "axis-aligned y", "anisotropic xy")

UNIT_ROUNDOFF = 2.0 ** -24
# Each component of n is one fp32 division of exact operands (|n_c| <= 1). GLSL ES 3.00 gives no
# division precision; Vulkan's is 2.5 ulp. Allowed here: 16 ulp of 1 (a reciprocal and a multiply,
# or a driver's approximate reciprocal refined once, stay well inside).
NORMAL_ERROR = 16 * 2.0 ** -24
# A difference of two such components, itself rounded (|D| <= 2 / S < 1).
DIFFERENCE_ERROR = 2 * NORMAL_ERROR + UNIT_ROUNDOFF


def normal(x, y):
    X = (x - CENTRE[0]) / SCALE
    Y = (y - CENTRE[1]) / SCALE
    q = 1.0 + X * X + Y * Y
    return (2.0 * X / q, 2.0 * Y / q, (2.0 - q) / q)


def _difference(a, b):
    return tuple(p - r for p, r in zip(a, b))


def quad_differences(i, j, row=None, column=None):
    """(dFdx n, dFdy n) at pixel (i, j) (row j counted from fragment y = 0.5). Fine: row and
    column None (the pixel's own); coarse: the quad's row (0, 1) for dFdx and column for dFdy."""
    xb, yb = i & ~1, j & ~1
    y = j if row is None else yb + row
    x = i if column is None else xb + column
    dx = _difference(normal(xb + 1.5, y + 0.5), normal(xb + 0.5, y + 0.5))
    dy = _difference(normal(x + 0.5, yb + 1.5), normal(x + 0.5, yb + 0.5))
    return dx, dy


def _saturate(value):
    return min(max(value, 0.0), 1.0)


def filters(dx, dy):
    """The four channels the check's shaders write: specaaFilterIsotropicFragment(ALPHA2, n),
    specaaFilterAxisAlignedFragment(ALPHA2_XY, n) (n as the tangent-space half vector) and the
    off-diagonal entry of specaaFilterAnisotropicFragment(ALPHA2_XY, n), in double precision."""
    variance = SIGMA2 * (sum(c * c for c in dx) + sum(c * c for c in dy))
    isotropic = _saturate(ALPHA2 + min(variance, KAPPA))
    axis = []
    for c in range(2):
        rectangle = abs(dx[c]) + abs(dy[c])
        axis.append(_saturate(ALPHA2_XY[c] + min(2.0 * SIGMA2 * rectangle * rectangle, KAPPA)))
    off_diagonal = 2.0 * SIGMA2 * (dx[0] * dx[1] + dy[0] * dy[1])
    return (isotropic, axis[0], axis[1], off_diagonal)


def mixed_partial_bounds(i, j):
    """max |d^2 n_c / dx dy| (per pixel^2) over the square spanned by the centres of the quad that
    holds pixel (i, j), for c = 0, 1, 2: an interval bound of the closed forms

        d2n0/dXdY = -4Y/q^2 + 16 X^2 Y/q^3,  d2n1/dXdY = -4X/q^2 + 16 X Y^2/q^3,  d2n2/dXdY = 16 X Y/q^3

    (numerators at the square's largest |X|, |Y|, denominators at its smallest q), over S^2."""
    xb, yb = i & ~1, j & ~1
    xs = [((xb + 0.5) - CENTRE[0]) / SCALE, ((xb + 1.5) - CENTRE[0]) / SCALE]
    ys = [((yb + 0.5) - CENTRE[1]) / SCALE, ((yb + 1.5) - CENTRE[1]) / SCALE]
    x_max, y_max = max(abs(v) for v in xs), max(abs(v) for v in ys)
    x_min = 0.0 if xs[0] <= 0.0 <= xs[1] else min(abs(v) for v in xs)
    y_min = 0.0 if ys[0] <= 0.0 <= ys[1] else min(abs(v) for v in ys)
    q_min = 1.0 + x_min * x_min + y_min * y_min
    per_pixel2 = 1.0 / (SCALE * SCALE)
    return (
        per_pixel2 * y_max * (4.0 / q_min ** 2 + 16.0 * x_max * x_max / q_min ** 3),
        per_pixel2 * x_max * (4.0 / q_min ** 2 + 16.0 * y_max * y_max / q_min ** 3),
        per_pixel2 * 16.0 * x_max * y_max / q_min ** 3,
    )


def rounding_bounds(dx, dy):
    """fp32 error of the four channels, given derivative magnitudes dx, dy (per component):
    each difference within DIFFERENCE_ERROR (d) of the double one, so a square moves by at most
    2|D|d + d^2; the sums, products and the final add round a few times more (n units of
    UNIT_ROUNDOFF on the kernel, one on the result)."""
    d, u = DIFFERENCE_ERROR, UNIT_ROUNDOFF
    kernel = SIGMA2 * (sum(c * c for c in dx) + sum(c * c for c in dy))
    isotropic = SIGMA2 * (2 * d * (sum(map(abs, dx)) + sum(map(abs, dy))) + 6 * d * d) + 8 * u * kernel + 2 * u
    axis = []
    for c in range(2):
        rectangle = abs(dx[c]) + abs(dy[c])
        axis_kernel = 2 * SIGMA2 * rectangle * rectangle
        axis.append(2 * SIGMA2 * (4 * rectangle * d + 4 * d * d) + 4 * u * axis_kernel + 2 * u)
    off_kernel = 2 * SIGMA2 * (abs(dx[0] * dx[1]) + abs(dy[0] * dy[1]))
    off_diagonal = 2 * SIGMA2 * (d * sum(abs(v) for v in (dx[0], dx[1], dy[0], dy[1])) + 2 * d * d) + 4 * u * off_kernel + u
    return (isotropic, axis[0], axis[1], off_diagonal)


def coarse_bounds(i, j, dx, dy):
    """How far coarse derivatives can move the four channels from the fine ones at pixel (i, j).
    Coarse dFdx takes the other row of the quad at most one pixel away: each component changes by
    at most M_c = max |d2 n_c / dx dy| over the quad (the difference of two differences is the
    integral of the mixed partial over a 1 x 1 square), and so does dFdy. A square then moves by
    M(2|D| + M), a bounding rectangle |Du| + |Dv| by 2M; the clamps (min, saturate) are
    1-Lipschitz and move nothing further."""
    m = mixed_partial_bounds(i, j)
    isotropic = SIGMA2 * sum(m[c] * (2 * abs(dx[c]) + m[c]) + m[c] * (2 * abs(dy[c]) + m[c]) for c in range(3))
    axis = []
    for c in range(2):
        rectangle = abs(dx[c]) + abs(dy[c])
        axis.append(2 * SIGMA2 * (2 * m[c]) * (2 * rectangle + 2 * m[c]))
    off_diagonal = 2 * SIGMA2 * sum(
        m[0] * abs(d[1]) + abs(d[0]) * m[1] + m[0] * m[1] for d in (dx, dy))
    return (isotropic, axis[0], axis[1], off_diagonal)


def derivative_mode(probe, width, height):
    """Reads the derivative probe: RGBA per pixel of (dFdx f, dFdy f) with f = x * y in window
    coordinates. Fine: dFdx f = y of the pixel's own row, dFdy f = x of its own column; coarse:
    one row (column) of the quad for all four pixels. Returns {'x': mode, 'y': mode, 'row': r,
    'column': c} with mode 'fine', 'coarse' or 'unexpected' and r, c the quad row and column
    coarse derivatives took (None if fine or mixed)."""
    def classify(axis):
        rows_seen, fine, coarse = set(), True, True
        for j in range(height):
            for i in range(width):
                value = probe[4 * (j * width + i) + axis]
                own = (j if axis == 0 else i) + 0.5
                base = (j & ~1) if axis == 0 else (i & ~1)
                fine = fine and value == own
                if value in (base + 0.5, base + 1.5):
                    rows_seen.add(value - base - 0.5)
                else:
                    coarse = False
        if fine:
            return "fine", None
        # Coarse: every pixel of a quad got the same row (so the two rows of a quad agree).
        for j in range(0, height, 2):
            for i in range(0, width, 2):
                quad = {probe[4 * ((j + dj) * width + i + di) + axis] for dj in (0, 1) for di in (0, 1)}
                coarse = coarse and len(quad) == 1
        if coarse:
            return "coarse", (rows_seen.pop() if len(rows_seen) == 1 else None)
        return "unexpected", None
    x_mode, row = classify(0)
    y_mode, column = classify(1)
    return {"x": x_mode, "y": y_mode, "row": None if row is None else int(row), "column": None if column is None else int(column)}


def compare(pixels, mode, extra_bound=None, exact=False):
    """Compares a readback (RGBA float per pixel, row j = fragment y j + 0.5; None for a non-finite
    value) with the model. exact=False: the fine model, with a bound of fp32 rounding plus the
    coarse term where `mode` says an axis is coarse. exact=True: the model taking the very
    differences the probe found (mode's quad row and column where coarse), within fp32 rounding
    alone. extra_bound(model) adds to the bound if given. Returns failures (messages) and
    max_error, max_ratio (error / bound) per channel."""
    coarse = mode["x"] == "coarse" or mode["y"] == "coarse"
    failures, max_error, max_ratio = [], [0.0] * 4, [0.0] * 4
    non_finite = 0
    for j in range(HEIGHT):
        for i in range(WIDTH):
            if exact:
                dx, dy = quad_differences(i, j, mode["row"] if mode["x"] == "coarse" else None,
                                          mode["column"] if mode["y"] == "coarse" else None)
            else:
                dx, dy = quad_differences(i, j)
            expected = filters(dx, dy)
            bound = list(rounding_bounds(dx, dy))
            if coarse and not exact:
                m = mixed_partial_bounds(i, j)
                # the rounding bound at the coarse derivatives' larger magnitudes
                grown = tuple(abs(dx[c]) + m[c] for c in range(3)), tuple(abs(dy[c]) + m[c] for c in range(3))
                bound = [r + c for r, c in zip(rounding_bounds(*grown), coarse_bounds(i, j, dx, dy))]
            if extra_bound:
                bound = [b + e for b, e in zip(bound, extra_bound(expected))]
            got = pixels[4 * (j * WIDTH + i): 4 * (j * WIDTH + i) + 4]
            for c in range(4):
                value = got[c]
                if value is None or not math.isfinite(value):
                    non_finite += 1
                    if non_finite <= 3:
                        failures.append(f"pixel ({i}, {j}) {CHANNELS[c]}: {value} (not finite), model {expected[c]:.9g}")
                    continue
                error = abs(value - expected[c])
                max_error[c] = max(max_error[c], error)
                max_ratio[c] = max(max_ratio[c], error / bound[c])
                if error > bound[c] and len(failures) < 6:
                    failures.append(f"pixel ({i}, {j}) {CHANNELS[c]}: {value:.9g}, model {expected[c]:.9g}, "
                                    f"|difference| {error:.3g} > bound {bound[c]:.3g}")
    if non_finite > 3:
        failures.append(f"{non_finite} non-finite values in all")
    return {"failures": failures, "max_error": max_error, "max_ratio": max_ratio}


def model_fine_coarse_difference(row, column):
    """max over the surface of |coarse model - fine model| per channel, for coarse derivatives
    taking quad row `row` and column `column` (the probe says which), and the largest coarse bound."""
    largest, largest_bound = [0.0] * 4, [0.0] * 4
    for j in range(HEIGHT):
        for i in range(WIDTH):
            fine_dx, fine_dy = quad_differences(i, j)
            coarse_dx, coarse_dy = quad_differences(i, j, row, column)
            fine, coarse = filters(fine_dx, fine_dy), filters(coarse_dx, coarse_dy)
            bound = coarse_bounds(i, j, fine_dx, fine_dy)
            for c in range(4):
                largest[c] = max(largest[c], abs(fine[c] - coarse[c]))
                largest_bound[c] = max(largest_bound[c], bound[c])
    return largest, largest_bound
