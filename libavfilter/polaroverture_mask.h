/*
 * polaroverture: polar threshold masks
 * Copyright (c) 2026 the polaroverture developers
 *
 * This file is part of FFmpeg.
 *
 * FFmpeg is free software; you can redistribute it and/or
 * modify it under the terms of the GNU Lesser General Public
 * License as published by the Free Software Foundation; either
 * version 2.1 of the License, or (at your option) any later version.
 *
 * FFmpeg is distributed in the hope that it will be useful,
 * but WITHOUT ANY WARRANTY; without even the implied warranty of
 * MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.  See the GNU
 * Lesser General Public License for more details.
 *
 * You should have received a copy of the GNU Lesser General Public
 * License along with FFmpeg; if not, write to the Free Software
 * Foundation, Inc., 51 Franklin Street, Fifth Floor, Boston, MA 02110-1301 USA
 */

/**
 * @file
 * Mask math of the polaroverture filter, free of any filter graph state:
 * polar coordinates, curve sampling, switching thresholds and their
 * quantised 16-bit codes.
 *
 * A sample at polar position (r, theta) around the center switches from A to
 * B at progress T = r / (R * |f(theta)|). T is stored as a code
 * c = ceil(T * PO_CODE_ONE) so that "T <= p" becomes the integer test
 * "c <= floor(p * PO_CODE_ONE)", exact whenever p * PO_CODE_ONE is whole.
 * Codes reach T = 2, as far as the widest soft edge (p (1 + s) - T) / s
 * looks before p = 1.
 */

#ifndef AVFILTER_POLAROVERTURE_MASK_H
#define AVFILTER_POLAROVERTURE_MASK_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "libavutil/attributes.h"
#include "libavutil/eval.h"

/** Samples of |f| over one turn; each table has one more entry. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
/* a fuzzer wants many runs a second more than fine curves */
#define PO_CURVE_STEPS  2048
#else
#define PO_CURVE_STEPS  65536
#endif

/**
 * |f| sampled twice over one turn: uniformly in theta, for lookups by angle,
 * and uniformly in the "diamond angle" of a direction (dx, dy), which takes
 * one division instead of an atan2, for the per-sample thresholds.
 */
typedef struct POCurve {
    /** at theta = -pi + 2 pi i / STEPS, for a turning curve only */
    float theta[PO_CURVE_STEPS + 1];
    /**
     * 1 / |f| at diamond angle 4 i / STEPS (+inf where f is 0, 0 at a
     * pole): a threshold is then a product; the last entry repeats the one
     * before, so that a lookup at diamond angle 4 reads no further
     */
    float rdir[PO_CURVE_STEPS + 2];
} POCurve;

/**
 * Code of T = 1. 32760 = 2^3 * 3^2 * 5 * 7 * 13, so p = k / n lands exactly
 * on a code for n = 2..10, 12, 13, 14, 15 and many more (the paper's
 * fr - 1 = 8).
 */
#define PO_CODE_ONE     32760

/** Largest threshold with a code of its own; T = 2 is 2 * PO_CODE_ONE. */
#define PO_T_MAX        2.0

/**
 * Code of samples that never switch before p = 1 at any softness (T > 2,
 * |f| = 0, NaN).
 */
#define PO_CODE_NEVER   65535

#define PO_NB_CODES     65536

/** Tiles are classified per frame as all A, all B, uniform or mixed. */
#define PO_TILE_W       64
#define PO_TILE_H       16

/**
 * The rotational overture: the curve turns by spin * p. A sample is revealed
 * at the first p at which r <= p * R * |f(theta - spin * p)|. Per direction
 * theta, the running maximum of p * |f(theta - spin * p)| over PO_SPIN_STEPS
 * steps of p, inverted, gives the reveal time of every r / R; the map holds
 * it for PO_SPIN_RHOS + 1 values of r / R from 0 to the farthest sample, so
 * that a sample's threshold is a lookup as without spin and spin costs
 * nothing per frame.
 */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define PO_SPIN_THETAS  64
#define PO_SPIN_STEPS   32
#define PO_SPIN_RHOS    32
#else
#define PO_SPIN_THETAS  2048
#define PO_SPIN_STEPS   256
#define PO_SPIN_RHOS    512
#endif

/** a row of the spin map: every r / R, the last one again, and padding */
#define PO_SPIN_STRIDE  (PO_SPIN_RHOS + 8)

/**
 * The map holds reveal times p in [0, 1] as round(p * PO_REVEAL_ONE), in 16
 * bits: half the memory of floats, and the memory is what a turning curve's
 * build pays (the map's first touch, its cache misses). The rounding errs by
 * at most a quarter of a code step (1 / PO_CODE_ONE).
 */
#define PO_REVEAL_ONE   65534
/** reveal time of a sample the turning curve never reaches */
#define PO_REVEAL_NEVER 65535

typedef struct POSpinMap {
    /**
     * PO_SPIN_THETAS + 2 rows, by diamond angle (the last two repeat the
     * first two), of PO_SPIN_RHOS + 2 reveal times, PO_REVEAL_NEVER for
     * never, at r / R = rho_max j / PO_SPIN_RHOS (the last repeats the one
     * before), PO_SPIN_STRIDE apart
     */
    uint16_t *reveal;
    double rho_max;     ///< r / R of column PO_SPIN_RHOS
    /**
     * the fewest leading finite entries of a row: a row is finite up to the
     * column its turning curve never reaches, +inf after it
     */
    int finite_cols;
    int row_finite[PO_SPIN_THETAS];    ///< those of each direction
} POSpinMap;

/** Where a plane's samples sit and how the polar coordinates are taken. */
typedef struct POPolarParams {
    double x0, y0;      ///< center in luma pixels (0: first pixel's center)
    double radius;      ///< R = reach * max(W, H)
    int half_angle;     ///< fold theta into [-pi/2, pi/2] (the paper's atan)
    int log2_sx;        ///< horizontal subsampling of the plane
    int log2_sy;        ///< vertical subsampling of the plane
    const POSpinMap *spin;  ///< reveal times of a turning curve, or NULL
} POPolarParams;

/**
 * How thresholds become codes. Linear timing: code = ceil(T * PO_CODE_ONE),
 * PO_CODE_NEVER above T = PO_T_MAX. Area timing orders all thresholds, so
 * it first spreads [0, inf] over the codes with T / (1 + T), then ranks
 * them.
 */
enum POCodeMap {
    PO_CODES_LINEAR,
    PO_CODES_SPREAD,
};

/** Quantised switching thresholds of one plane geometry. */
typedef struct POMask {
    int width, height;      ///< samples; codes rows are width apart
    uint16_t *codes;
    int tiles_x, tiles_y;
    uint16_t *tile_min;     ///< smallest code of each tile
    uint16_t *tile_max;     ///< largest code of each tile
} POMask;

/**
 * The geometry of a run of samples of one row within one quadrant around
 * the center, for the threshold kernels. They work in single precision, C
 * and SIMD alike, in the order ff_polaroverture_row_threshold() gives, so
 * that both return the same codes.
 * x86/vf_polaroverture.asm reads it (its struc POCodeRow).
 */
typedef struct POCodeRow {
    float dx0;          ///< dx of the row's sample 0
    float step;         ///< luma pixels from one sample to the next
    float dy2;          ///< dy * dy
    float ady;          ///< |dy|
    /**
     * The diamond angle within the quadrant is
     * (num_x |dx| + num_y |dy|) / (|dx| + |dy|); one of the two is 1.
     */
    float num_x, num_y;
    float inv_radius;   ///< 1 / R
    int base;           ///< table row or entry of the quadrant's start
    float quarter;      ///< table rows or entries per quadrant
    /* a turning curve's map (POSpinMap) only */
    float rho_scale;    ///< map columns per luma pixel of r
    float rho_last;     ///< PO_SPIN_RHOS, the column of rho_max
    int rho_stride;     ///< PO_SPIN_STRIDE, the map's row length
    /**
     * nonzero if every map entry that samples [start, end) read is finite,
     * so that the SIMD kernels need not test for never (the same codes)
     */
    int finite;
} POCodeRow;

/*
 * The threshold helpers below give the same codes on every architecture and
 * compiler: each operation is a statement of its own whose result is stored
 * as a float. On x87 (FLT_EVAL_METHOD 2) the assignment rounds the extended
 * result, and rounding twice is exact for float operations (64 >= 2 * 24 + 2
 * bits); a * b + c written as two statements cannot be contracted into an
 * FMA (aarch64, clang's -ffp-contract=on). The SIMD kernels do the same
 * operations in the same order.
 */

/**
 * v0 and v1 mixed by frac, or the nearest of the two where one is infinite
 * or undefined (interpolating across a pole or a gap would invent values).
 */
static av_always_inline float ff_polaroverture_lerp(float v0, float v1,
                                                    float frac)
{
    if (isfinite(v0) && isfinite(v1)) {
        float diff = v1 - v0;
        float part = diff * frac;
        float mixed = v0 + part;
        return mixed;
    }
    return frac < 0.5f ? v0 : v1;
}

/**
 * Distance r of sample x of a row from the center, and its diamond angle
 * within the quadrant in table steps, u in [0, quarter], for any dx0 and dy
 * (r may be +inf).
 */
static av_always_inline float ff_polaroverture_row_polar(const POCodeRow *row,
                                                         ptrdiff_t x, float *u)
{
    float offset = (float)x * row->step;
    float dx = offset + row->dx0;
    float ax = fabsf(dx);
    float s = ax + row->ady;
    /* the ratio first: it is at most 1, where scaling first overflowed to
     * +inf for a center beyond 2^114 */
    float wx = ax * row->num_x;
    float wy = row->ady * row->num_y;
    float sum = wx + wy;
    float ratio = sum / s;
    float q = ratio * row->quarter;
    float dx2 = dx * dx;
    float r2 = dx2 + row->dy2;
    float r = sqrtf(r2);
#if FLT_EVAL_METHOD != 0
    /* i386's libm returns sqrtf() unrounded on the x87 stack, and the
     * compiler takes it as a float: a store rounds it */
    volatile float stored = r;
    r = stored;
#endif

    /* NaN at the center itself (0 / 0), where any direction will do, and
     * for a center beyond float range (inf / inf): direction 0, as the
     * kernels' maxps gives */
    *u = q > 0 ? q : 0;
    return r;
}

/**
 * Switching threshold T of sample x of a row: r / (R |f|), 1 / |f|
 * interpolated from the rdir table; +inf or NaN (never) where |f| is 0 or
 * undefined.
 */
static av_always_inline float
ff_polaroverture_row_threshold(const float *rdir, const POCodeRow *row,
                               ptrdiff_t x)
{
    float u, r = ff_polaroverture_row_polar(row, x, &u);
    int iu = (int)u;
    const float *v = rdir + row->base + iu;
    float frac = u - (float)iu;
    float scaled = r * row->inv_radius;
    float t = scaled * ff_polaroverture_lerp(v[0], v[1], frac);

    return t;
}

/** A time of the spin map in units of 1 / PO_REVEAL_ONE, +inf for never. */
static av_always_inline float ff_polaroverture_reveal_units(unsigned v)
{
    return v == PO_REVEAL_NEVER ? INFINITY : (float)v;
}

/**
 * Reveal time of sample x of a row under a turning curve: the map
 * interpolated in r, then between the two nearest directions, then scaled.
 */
static av_always_inline float
ff_polaroverture_row_reveal(const uint16_t *reveal, const POCodeRow *row,
                            ptrdiff_t x)
{
    float u, r = ff_polaroverture_row_polar(row, x, &u);
    float w = r * row->rho_scale, frac, ufrac, near, far, units, t;
    int iu = (int)u, iw;
    const uint16_t *v;

    w = w < row->rho_last ? w : row->rho_last;
    iw = (int)w;
    frac = w - (float)iw;
    ufrac = u - (float)iu;
    v = reveal + (ptrdiff_t)(row->base + iu) * row->rho_stride + iw;
    near = ff_polaroverture_lerp(ff_polaroverture_reveal_units(v[0]),
                                 ff_polaroverture_reveal_units(v[1]), frac);
    far = ff_polaroverture_lerp(
              ff_polaroverture_reveal_units(v[row->rho_stride]),
              ff_polaroverture_reveal_units(v[row->rho_stride + 1]), frac);
    units = ff_polaroverture_lerp(near, far, ufrac);
    t = units * (1.0f / PO_REVEAL_ONE);
    return t;
}

/** ceil(v) of 0 <= v < 2^31, without the libm call */
static av_always_inline unsigned ff_polaroverture_ceil(float v)
{
    int c = (int)v;
    return c + (c < v);
}

/** Code of T: ceil(T PO_CODE_ONE), PO_CODE_NEVER above T = PO_T_MAX. */
static av_always_inline unsigned ff_polaroverture_code_linear(float t)
{
    float steps = t * PO_CODE_ONE;

    return t <= (float)PO_T_MAX ? ff_polaroverture_ceil(steps)
                                : PO_CODE_NEVER;
}

/** Code of T spread over [0, inf): ceil(T / (1 + T) (PO_CODE_NEVER - 1)). */
static av_always_inline unsigned ff_polaroverture_code_spread(float t)
{
    float plus_one = 1 + t;
    float spread = t / plus_one;
    float steps = spread * (PO_CODE_NEVER - 1);

    return t < INFINITY ? ff_polaroverture_ceil(steps) : PO_CODE_NEVER;
}

/** the most directions of a turning curve done at once (a group) */
#define PO_SPIN_LANES   8

/**
 * A turning curve's steps in lanes directions at once.
 * x86/vf_polaroverture.asm reads it (its struc POSpinSteps).
 */
typedef struct POSpinSteps {
    /** theta table positions of the directions at p = 0 */
    double u0[PO_SPIN_LANES];
    double turn;        ///< table positions the curve turns a step
    int steps;          ///< PO_SPIN_STEPS, a power of two
    int size;           ///< PO_CURVE_STEPS, the table's turn, a power of two
    /**
     * the reach after which further steps are not read: the map's last
     * column, rhos * rho_step
     */
    double enough;
    double rho_step;    ///< r / R from one column of the map to the next
    int rhos;           ///< PO_SPIN_RHOS, the map's last column
    int lanes;          ///< directions: POMaskDSPContext.spin_lanes
} POSpinSteps;

typedef struct POMaskDSPContext {
    /**
     * codes[x] = ff_polaroverture_code_linear(T of sample x) for x in
     * [start, end)
     */
    void (*codes_linear)(uint16_t *codes, const float *rdir,
                         const POCodeRow *row, ptrdiff_t start, ptrdiff_t end);
    /** the same with ff_polaroverture_code_spread() */
    void (*codes_spread)(uint16_t *codes, const float *rdir,
                         const POCodeRow *row, ptrdiff_t start, ptrdiff_t end);
    /** the same for a turning curve: T is ff_polaroverture_row_reveal() */
    void (*codes_spin_linear)(uint16_t *codes, const uint16_t *reveal,
                              const POCodeRow *row, ptrdiff_t start,
                              ptrdiff_t end);
    void (*codes_spin_spread)(uint16_t *codes, const uint16_t *reveal,
                              const POCodeRow *row, ptrdiff_t start,
                              ptrdiff_t end);
    /**
     * lo[t], hi[t]: smallest and largest of the codes of rows x
     * PO_TILE_W samples at codes + t * PO_TILE_W, for t < tiles; rows are
     * stride samples apart
     */
    void (*tile_range)(uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                       ptrdiff_t stride, ptrdiff_t rows, ptrdiff_t tiles);
    /**
     * reach[lanes n + k] for n in [0, s->steps] and k < lanes: the running
     * maximum over m <= n of m / steps |f(u0[k] - m turn)| (in double, then
     * as float), |f| interpolated from the theta table, where a NaN does
     * not count; written up to the first n at which all lanes' floats are
     * >= enough
     */
    void (*spin_reach)(float *reach, const float *theta,
                       const POSpinSteps *s);
    /**
     * the directions spin_reach() takes at once (the
     * vector's doubles); 0: any number up to PO_SPIN_LANES (C)
     */
    int spin_lanes;
} POMaskDSPContext;

/** The C kernels, or the CPU's SIMD ones. */
void ff_polaroverture_mask_dsp_init(POMaskDSPContext *dsp);
void ff_polaroverture_mask_dsp_init_x86(POMaskDSPContext *dsp);

/** Values of the timing and angle options of polaroverture and polarmask. */
enum POTiming { PO_TIMING_LINEAR, PO_TIMING_AREA };
enum POAngle  { PO_ANGLE_FULL, PO_ANGLE_HALF };

/** The AVOptions of both, with their named values. */
#define PO_TIMING_OPTION(offset, flags)                                       \
    { "timing", "how the shape grows",                                        \
      offset, AV_OPT_TYPE_INT, { .i64 = PO_TIMING_LINEAR },                   \
      PO_TIMING_LINEAR, PO_TIMING_AREA, flags, .unit = "timing" },            \
    { "linear", "the paper's: r = p*R*|f|",                                   \
      0, AV_OPT_TYPE_CONST, { .i64 = PO_TIMING_LINEAR }, 0, 0, flags,         \
      .unit = "timing" },                                                     \
    { "area", "the same shapes, the replaced area growing linearly and "      \
              "ending at p = 1",                                              \
      0, AV_OPT_TYPE_CONST, { .i64 = PO_TIMING_AREA }, 0, 0, flags,           \
      .unit = "timing" }

#define PO_ANGLE_OPTION(offset, flags)                                        \
    { "angle", "how theta is measured",                                       \
      offset, AV_OPT_TYPE_INT, { .i64 = PO_ANGLE_FULL },                      \
      PO_ANGLE_FULL, PO_ANGLE_HALF, flags, .unit = "angle" },                 \
    { "full", "atan2(dy, dx)",                                                \
      0, AV_OPT_TYPE_CONST, { .i64 = PO_ANGLE_FULL }, 0, 0, flags,            \
      .unit = "angle" },                                                      \
    { "half", "atan(dy/dx), as in the paper",                                 \
      0, AV_OPT_TYPE_CONST, { .i64 = PO_ANGLE_HALF }, 0, 0, flags,            \
      .unit = "angle" }
/**
 * The most operations an expression of curve, x0 or y0 may have: the
 * numbers, names, operators and functions that one evaluation visits (the
 * first argument of clip() twice). It bounds a build, whose sampling of a
 * curve evaluates it PO_CURVE_EVALS times, by the expression's text alone:
 * the same expression is accepted on every machine and under any load.
 * The slowest such curve found, tan(1e300*tan(1e300*...(theta))), takes
 * 0.25 s of CPU time to sample on a 2020s x86 core; the presets take 2 to 7
 * operations.
 */
#define PO_EXPR_MAX_OPS 64

/**
 * A value for "%.*s%s" in a message: its start, as av_log cuts its lines at
 * 1 kB.
 */
#define PO_SHOWN_CHARS  96
#define PO_SHOWN(s)     PO_SHOWN_CHARS, (s), strlen(s) > PO_SHOWN_CHARS ? "..." : ""

/**
 * Check a start point coordinate, an expression in W and H: it parses,
 * calls none of the functions whose cost has no small bound (while(),
 * taylor(), root(), gcd(), print()) and has at most PO_EXPR_MAX_OPS
 * operations.
 * @param option "x0" or "y0", for the messages
 * @param why    NULL, or where the reason of a refusal is kept (why_len
 *               bytes), as logged
 * @return 0, or a negative AVERROR code (logged)
 */
int ff_polaroverture_center_check(void *log_ctx, const char *option,
                                  const char *expr, char *why, int why_len);

/**
 * Evaluate a start point coordinate, checked as by
 * ff_polaroverture_center_check().
 * @return 0, or an error naming the option (logged, and kept in why) if it
 *         is refused or not finite
 */
int ff_polaroverture_eval_center(void *log_ctx, const char *option,
                                 const char *expr, double w, double h,
                                 double *value, char *why, int why_len);

/**
 * Parse a curve: a preset name or an expression in theta, W and H, checked
 * as x0 and y0 are (ff_polaroverture_center_check()).
 * @param why NULL, or where the reason of a refusal is kept (why_len bytes)
 * @return 0 or a negative AVERROR code; the error is logged on log_ctx
 */
int ff_polaroverture_curve_parse(AVExpr **expr, const char *curve,
                                 void *log_ctx, char *why, int why_len);

/**
 * The options of a shape at a filter's init: parse the curve, and check x0
 * and y0, which are evaluated once the frame size is known.
 */
int ff_polaroverture_shape_parse(AVExpr **curve, void *log_ctx,
                                 const char *curve_str, const char *x0,
                                 const char *y0);

/** The evaluations of a curve a sampling makes (with spin). */
#define PO_CURVE_EVALS  (2 * (PO_CURVE_STEPS + 1))

/**
 * Sample 1 / |f| into the rdir table of a curve, and |f| into the theta table
 * too if it turns (spin): PO_CURVE_EVALS / 2 evaluations each.
 */
void ff_polaroverture_curve_sample(POCurve *curve, AVExpr *expr, double w,
                                   double h, int turning);

/**
 * Build the reveal-time map of a curve turning by spin radians, in slices:
 * allocate the map (zeroed before, or built before) unless it is and set
 * its reach, rho_max R from the center, fill directions [i0, i1) of
 * PO_SPIN_THETAS (multiples of PO_SPIN_LANES), then the rows after the turn
 * and finite_cols.
 * @return 0 or AVERROR(ENOMEM)
 */
int ff_polaroverture_spin_alloc(POSpinMap *sm, double rho_max);
void ff_polaroverture_spin_rows(POSpinMap *sm, const POCurve *curve,
                                const POMaskDSPContext *dsp, double spin,
                                int i0, int i1);
void ff_polaroverture_spin_wrap(POSpinMap *sm);

void ff_polaroverture_spin_free(POSpinMap *sm);

/**
 * Area timing: replace each code (of PO_CODES_SPREAD) by the fraction of
 * luma samples whose code is smaller or equal, so that the switched area
 * grows linearly with p and everything has switched at p = 1.
 * masks[0], the luma mask, gives the distribution.
 * @param scratch PO_NB_CODES entries, so that this step cannot fail
 */
void ff_polaroverture_area_remap(POMask *masks, int nb_masks,
                                 uint32_t *scratch);

/**
 * The steps of ff_polaroverture_area_remap(), for slices: add the counts
 * of the codes of luma rows [y0, y1) to count[PO_NB_CODES]...
 */
void ff_polaroverture_area_count(const POMask *luma, int y0, int y1,
                                 uint32_t *count);
/** ...turn the counts of all n luma samples into ranks... */
void ff_polaroverture_area_ranks(uint32_t *count, size_t n);
/** ...and replace the codes of tile rows [ty0, ty1) of a mask by them. */
void ff_polaroverture_area_apply(POMask *m, const uint32_t *rank, int ty0,
                                 int ty1);

/**
 * Allocate a mask of width x height samples.
 * @return 0 or AVERROR(ENOMEM) (also for sizes whose buffers do not fit)
 */
int ff_polaroverture_mask_alloc(POMask *m, int width, int height);

void ff_polaroverture_mask_free(POMask *m);

/**
 * Fill the codes and code ranges of tile rows [ty0, ty1) of a mask.
 * @param count NULL, or PO_NB_CODES counts to add the new codes to, as
 *              ff_polaroverture_area_count() does, while they are in the cache
 */
void ff_polaroverture_mask_tile_rows(POMask *m, const POCurve *curve,
                                     const POPolarParams *pp,
                                     const POMaskDSPContext *dsp,
                                     enum POCodeMap map, int ty0, int ty1,
                                     uint32_t *count);

/** Fill all codes and tile ranges of an allocated mask. */
void ff_polaroverture_mask_build(POMask *m, const POCurve *curve,
                                 const POPolarParams *pp,
                                 const POMaskDSPContext *dsp,
                                 enum POCodeMap map);

#endif /* AVFILTER_POLAROVERTURE_MASK_H */
