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

#include <math.h>
#include <string.h>

#include "libavutil/attributes.h"
#include "libavutil/avstring.h"
#include "libavutil/common.h"
#include "libavutil/error.h"
#include "libavutil/log.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavutil/time.h"

#include "config.h"
#include "polaroverture_mask.h"

typedef struct POCurvePreset {
    const char *name;
    const char *expr;
} POCurvePreset;

static const POCurvePreset curve_presets[] = {
    { "cos",        "cos(theta)"                   },
    { "sin2",       "sin(2*theta)"                 },
    { "cos2",       "cos(2*theta)"                 },
    { "cossin",     "cos(theta)+sin(theta)"        },
    { "cosec3",     "0.25/sin(3*theta)"            },
    { "circle",     "1"                            },
    { "cardioid",   "1+cos(theta)"                 },
    { "rose3",      "cos(3*theta)"                 },
    { "rose4",      "cos(2*theta)"                 },
    { "lemniscate", "sqrt(max(cos(2*theta),0))"    },
    { NULL }
};

static const char *const curve_var_names[] = { "theta", "W", "H", NULL };

int ff_polaroverture_eval_center(void *log_ctx, const char *option,
                                 const char *expr, double w, double h,
                                 double *value)
{
    static const char *const var_names[] = { "W", "H", NULL };
    const double vars[] = { w, h };
    AVExpr *e = NULL;
    int ret;

    /* not av_expr_parse_and_eval(): it returns the same error and NaN for an
     * expression that does not parse and one that evaluates to NaN, which
     * the messages tell apart */
    ret = av_expr_parse(&e, expr, var_names, NULL, NULL, NULL, NULL, 0,
                        log_ctx);
    if (ret < 0) {
        av_log(log_ctx, AV_LOG_ERROR,
               "Invalid %s '%s': expected an expression in W and H\n",
               option, expr);
        return ret;
    }
    *value = av_expr_eval(e, vars, NULL);
    av_expr_free(e);
    if (!isfinite(*value)) {
        av_log(log_ctx, AV_LOG_ERROR, "Invalid %s '%s': it evaluates to %s, "
               "a finite number of pixels is required\n", option, expr,
               isnan(*value) ? "NaN" : *value > 0 ? "+inf" : "-inf");
        return AVERROR(EINVAL);
    }
    return 0;
}

/* the expression of a preset, or NULL if name is not one */
static const char *preset_expr(const char *name)
{
    for (const POCurvePreset *p = curve_presets; p->name; p++)
        if (!strcmp(p->name, name))
            return p->expr;
    return NULL;
}

/**
 * The first of av_expr's iterating functions that expr calls, or NULL: a
 * while() may never end, and taylor() and root() evaluate their argument
 * up to 2024 times, nested as often as written, where a curve is evaluated
 * 2^17 times per build.
 */
static int name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
           av_isdigit(c);
}

static const char *iterating_function(const char *expr)
{
    static const char *const iterating[] = { "while", "taylor", "root" };
    const char *p = expr;

    while (*p) {
        const char *name = p, *next;

        if (av_isdigit(*p) || *p == '.') {
            /* a number's digits and exponent are not a name */
            while (name_char(*p) || *p == '.')
                p++;
            continue;
        }
        if (!name_char(*p)) {
            p++;
            continue;
        }
        while (name_char(*p))
            p++;
        for (next = p; av_isspace(*next); next++)
            ;
        for (int i = 0; *next == '(' && i < FF_ARRAY_ELEMS(iterating); i++)
            if (p - name == strlen(iterating[i]) &&
                !strncmp(name, iterating[i], p - name))
                return iterating[i];
    }
    return NULL;
}

int ff_polaroverture_curve_parse(AVExpr **expr, const char *curve,
                                 void *log_ctx)
{
    const char *preset = preset_expr(curve);
    const char *iterating = preset ? NULL : iterating_function(curve);
    int ret;

    /* a long curve is shown by its start: av_log cuts its lines at 1 kB */
    const int shown = 96, cut = strlen(curve) > shown;

    if (iterating) {
        av_log(log_ctx, AV_LOG_ERROR, "Invalid curve '%.*s%s': %s() is not "
               "allowed in a curve, whose %d samples must take a bounded "
               "time\n", shown, curve, cut ? "..." : "", iterating,
               PO_CURVE_EVALS);
        return AVERROR(EINVAL);
    }
    ret = av_expr_parse(expr, preset ? preset : curve, curve_var_names,
                        NULL, NULL, NULL, NULL, 0, log_ctx);
    if (ret < 0)
        av_log(log_ctx, AV_LOG_ERROR, "Invalid curve '%.*s%s': expected a "
               "preset (cos, sin2, cos2, cossin, cosec3, circle, cardioid, "
               "rose3, rose4, lemniscate) or an expression in theta, W and "
               "H\n", shown, curve, cut ? "..." : "");
    return ret;
}

/*
 * The bound on sampling a curve: a build may not keep a live stream (or a
 * Ctrl-C) waiting longer. A sampling is refused once it has taken this
 * long, or early, once it has taken a quarter of it and would take four
 * times as long.
 */
#define SAMPLE_MAX_US   2000000

/**
 * Keep the time of a sampling of n of total evaluations within
 * SAMPLE_MAX_US.
 */
static int sample_in_time(void *log_ctx, int64_t start, int n, int total)
{
    int64_t elapsed = av_gettime_relative() - start;
    double projected = (double)elapsed * total / n;

    if (elapsed <= SAMPLE_MAX_US &&
        (elapsed <= SAMPLE_MAX_US / 4 || projected <= 4 * SAMPLE_MAX_US))
        return 0;
    av_log(log_ctx, AV_LOG_ERROR, "The curve is too slow to sample: %d of "
           "its %d evaluations took %.2f s, all of them would take about "
           "%.0f s, and a build may take at most %d s; simplify the curve\n",
           n, total, elapsed / 1e6, projected / 1e6, SAMPLE_MAX_US / 1000000);
    return AVERROR(EINVAL);
}

/* how many evaluations a sampling does between looks at the clock */
#define SAMPLE_CLOCK_EVERY 256

/* theta in (-pi, pi] of a diamond angle */
static double diamond_theta(double d)
{
    int q = (int)floor(d);
    double f = d - q, theta = (q & 3) * M_PI_2 + atan2(f, 1 - f);
    return theta > M_PI ? theta - 2 * M_PI : theta;
}

int ff_polaroverture_curve_sample(POCurve *curve, AVExpr *expr, double w,
                                  double h, int turning, void *log_ctx)
{
    const int quarter = PO_CURVE_STEPS / 4;
    const int total = (PO_CURVE_STEPS + 1) * (1 + !!turning);
    const int64_t start = av_gettime_relative();
    double vars[3] = { 0, w, h };
    int n = 0, ret;

    /* diamond_theta() of 4 i / STEPS, whose atan2 is the same in each
     * quadrant */
    for (int j = 0; j < quarter; j++) {
        double f = (double)j / quarter, a = atan2(f, 1 - f);
        for (int q = 0; q < 4; q++) {
            double theta = q * M_PI_2 + a;
            vars[0] = theta > M_PI ? theta - 2 * M_PI : theta;
            curve->rdir[q * quarter + j] =
                1 / fabs(av_expr_eval(expr, vars, NULL));
        }
        n += 4;
        if (!(n % SAMPLE_CLOCK_EVERY) &&
            (ret = sample_in_time(log_ctx, start, n, total)) < 0)
            return ret;
    }
    vars[0] = 0;
    curve->rdir[PO_CURVE_STEPS] = 1 / fabs(av_expr_eval(expr, vars, NULL));
    curve->rdir[PO_CURVE_STEPS + 1] = curve->rdir[PO_CURVE_STEPS];
    n++;

    if (!turning)
        return 0;
    for (int i = 0; i <= PO_CURVE_STEPS; i++) {
        vars[0] = -M_PI + i * (2 * M_PI / PO_CURVE_STEPS);
        curve->theta[i] = fabs(av_expr_eval(expr, vars, NULL));
        if (!(++n % SAMPLE_CLOCK_EVERY) &&
            (ret = sample_in_time(log_ctx, start, n, total)) < 0)
            return ret;
    }
    return 0;
}

/* a table of size entries over one turn at position u in [0, size] */
static inline double table_lookup(const float *table, int size, double u)
{
    int i = (int)u;
    double frac, v0, v1;

    i = av_clip(i, 0, size - 1);
    frac = u - i;
    v0 = table[i];
    v1 = table[i + 1];
    /* Interpolating across a pole or an undefined sample would invent
     * values; take the nearest sample there instead. */
    if (!isfinite(v0) || !isfinite(v1))
        return frac < 0.5 ? v0 : v1;
    return v0 + (v1 - v0) * frac;
}

static void spin_reach_c(float *reach, const float *theta,
                         const POSpinSteps *s)
{
    const int lanes = s->lanes;
    double best[PO_SPIN_LANES] = { 0 };

    for (int k = 0; k < lanes; k++)
        reach[k] = 0;
    for (int n = 1; n <= s->steps; n++) {
        double p = (double)n / s->steps;
        int done = 0;
        for (int k = 0; k < lanes; k++) {
            double u = s->u0[k] - n * s->turn, f;
            /* one turn back into the table, without the libm floor */
            int turns = (int)(u * (1.0 / s->size));
            turns -= u < turns * (double)s->size;
            f = table_lookup(theta, s->size, u - turns * (double)s->size);
            if (p * f > best[k])    /* false for NaN */
                best[k] = p * f;
            reach[lanes * n + k] = best[k];
            done += reach[lanes * n + k] >= s->enough;
        }
        if (done == lanes)
            break;
    }
}

int ff_polaroverture_spin_alloc(POSpinMap *sm, double rho_max)
{
    sm->rho_max = rho_max;
    if (!sm->reveal)
        sm->reveal = av_malloc_array((size_t)(PO_SPIN_THETAS + 2) *
                                     PO_SPIN_STRIDE, sizeof(*sm->reveal));
    return sm->reveal ? 0 : AVERROR(ENOMEM);
}

/*
 * The inverse of the lanes reaches: the reveal time of column j of
 * direction k, the first p at which reach[lanes n + k] >= j rho_step,
 * interpolated along that step, round(p PO_REVEAL_ONE), in
 * times[k PO_SPIN_STRIDE + j] for j < ends[k]; no step reaches the columns
 * from ends[k] to rhos. (Its branches follow the data; SIMD versions in
 * lockstep were slower, checkasm --bench: 0.45x with AVX2.)
 */
static void spin_invert(uint16_t *times, int *ends, const float *reach,
                        const POSpinSteps *s)
{
    /* a step of p in units of PO_REVEAL_ONE */
    const double per_step = (double)PO_REVEAL_ONE / s->steps;
    /* r / R of each column; NaN after the last, which no step reaches */
    double col[PO_SPIN_RHOS + 2];

    for (int j = 0; j <= PO_SPIN_RHOS; j++)
        col[j] = j * s->rho_step;
    col[PO_SPIN_RHOS + 1] = NAN;
    for (int k = 0; k < s->lanes; k++) {
        uint16_t *out = times + k * PO_SPIN_STRIDE;
        int j = 1;

        /* each step gives the reveal times of the columns whose rho it
         * reaches first, interpolated along the step */
        out[0] = 0;
        for (int n = 1; n <= s->steps && j <= PO_SPIN_RHOS; n++) {
            float r0 = reach[s->lanes * (n - 1) + k];
            float r1 = reach[s->lanes * n + k];
            double inv_rise;
            if (!(col[j] <= r1))
                continue;
            inv_rise = per_step / (r1 - r0);   /* the rise in float */
            do {
                double t = (n - 1) * per_step + (col[j] - r0) * inv_rise;
                out[j] = FFMIN((int)(t + 0.5), PO_REVEAL_ONE);
                j++;
            } while (col[j] <= r1);
        }
        ends[k] = j;
    }
}

void ff_polaroverture_spin_rows(POSpinMap *sm, const POCurve *curve,
                                const POMaskDSPContext *dsp, double spin,
                                int i0, int i1)
{
    /* theta table positions: one turn is PO_CURVE_STEPS */
    const double per_radian = PO_CURVE_STEPS / (2 * M_PI);
    POSpinSteps steps = {
        .turn  = spin * per_radian / PO_SPIN_STEPS,
        .steps = PO_SPIN_STEPS,
        .size  = PO_CURVE_STEPS,
    };
    float reach[PO_SPIN_LANES * (PO_SPIN_STEPS + 1)];
    int ends[PO_SPIN_LANES];
    const int lanes = dsp->spin_lanes ? dsp->spin_lanes : PO_SPIN_LANES;

    steps.rho_step = sm->rho_max / PO_SPIN_RHOS;
    steps.rhos     = PO_SPIN_RHOS;
    steps.lanes    = lanes;
    /* a direction that reaches the last column needs no further step */
    steps.enough   = PO_SPIN_RHOS * steps.rho_step;
    /* how far the turning curve has reached by each step, lanes directions
     * at a time, inverted into their rows of the map */
    for (int i = i0; i < i1; i += lanes) {
        uint16_t *rows = sm->reveal + (size_t)i * PO_SPIN_STRIDE;

        for (int k = 0; k < lanes; k++)
            steps.u0[k] = (diamond_theta(4.0 * (i + k) / PO_SPIN_THETAS) +
                           M_PI) * per_radian;
        dsp->spin_reach(reach, curve->theta, &steps);
        spin_invert(rows, ends, reach, &steps);
        for (int k = 0; k < lanes; k++) {
            uint16_t *row = rows + k * PO_SPIN_STRIDE;

            for (int j = ends[k]; j <= PO_SPIN_RHOS; j++)
                row[j] = PO_REVEAL_NEVER;
            row[PO_SPIN_RHOS + 1] = row[PO_SPIN_RHOS];
            sm->row_finite[i + k] = ends[k] > PO_SPIN_RHOS ? PO_SPIN_STRIDE
                                                           : ends[k];
        }
    }
}

void ff_polaroverture_spin_wrap(POSpinMap *sm)
{
    /* diamond angle 4 is 0 again */
    memcpy(sm->reveal + (size_t)PO_SPIN_THETAS * PO_SPIN_STRIDE, sm->reveal,
           2 * PO_SPIN_STRIDE * sizeof(*sm->reveal));
    /* (the rows after the turn repeat the first two) */
    sm->finite_cols = PO_SPIN_STRIDE;
    for (int i = 0; i < PO_SPIN_THETAS; i++)
        sm->finite_cols = FFMIN(sm->finite_cols, sm->row_finite[i]);
}

void ff_polaroverture_spin_free(POSpinMap *sm)
{
    av_freep(&sm->reveal);
}

/* Chroma samples sit where MPEG-2 and H.264 put them by default:
 * left-sited horizontally (see POCodeRow.dx0), centered vertically. */
static inline double sample_dy(const POPolarParams *pp, int y)
{
    return (y + 0.5) * (1 << pp->log2_sy) - 0.5 - pp->y0;
}

/* sample x's dx as the kernels compute it */
static inline float row_dx(const POCodeRow *row, int x)
{
    return (float)x * row->step + row->dx0;
}

/**
 * The kernels' geometry of row y: row[0] for the samples left of the center
 * (dx < 0), which are [0, *split), row[1] for the others.
 */
static void code_rows(POCodeRow row[2], int *split, const POPolarParams *pp,
                      int width, int y)
{
    const int quarter = (pp->spin ? PO_SPIN_THETAS : PO_CURVE_STEPS) / 4;
    float dy = sample_dy(pp, y);
    int lo = 0, hi = width;
    POCodeRow common = {
        .dx0     = -pp->x0,
        .step    = 1 << pp->log2_sx,
        .dy2     = dy * dy,
        .ady     = fabsf(dy),
        .inv_radius = 1 / pp->radius,
        .quarter = quarter,
    };

    if (pp->spin) {
        common.rho_scale  = PO_SPIN_RHOS / (pp->radius * pp->spin->rho_max);
        common.rho_last   = PO_SPIN_RHOS;
        common.rho_stride = PO_SPIN_STRIDE;
    }
    row[0] = row[1] = common;
    /* diamond angles: 0..1 right and down (y grows downwards), 1..2 left
     * and down, 2..3 left and up, 3..4 right and up; half folds the left
     * half-turn over the right one */
    if (dy >= 0) {
        row[0].base  = pp->half_angle ? 3 * quarter : quarter;
        row[0].num_x = 1;
        row[1].base  = 0;
        row[1].num_y = 1;
    } else {
        row[0].base  = pp->half_angle ? 0 : 2 * quarter;
        row[0].num_y = 1;
        row[1].base  = 3 * quarter;
        row[1].num_x = 1;
    }

    /* the first sample with dx >= 0, in the kernels' arithmetic */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (row_dx(&common, mid) >= 0)
            hi = mid;
        else
            lo = mid + 1;
    }
    *split = lo;
}

void ff_polaroverture_area_count(const POMask *luma, int y0, int y1,
                                 uint32_t *count)
{
    const uint16_t *codes = luma->codes + (size_t)y0 * luma->width;
    /* not in the loop's condition: count[] might alias luma->width, which
     * made every count reload it (2.5x slower) */
    const size_t n = (size_t)(y1 - y0) * luma->width;

    for (size_t i = 0; i < n; i++)
        count[codes[i]]++;
}

void ff_polaroverture_area_ranks(uint32_t *count, size_t n)
{
    uint64_t below = 0;

    for (int c = 0; c < PO_NB_CODES; c++) {
        below += count[c];
        count[c] = (below * PO_CODE_ONE + n - 1) / n;
    }
}

void ff_polaroverture_area_apply(POMask *m, const uint32_t *rank, int ty0,
                                 int ty1)
{
    uint16_t *codes = m->codes + (size_t)ty0 * PO_TILE_H * m->width;
    size_t n = (size_t)(FFMIN(ty1 * PO_TILE_H, m->height) - ty0 * PO_TILE_H) *
               m->width;

    for (size_t k = 0; k < n; k++)
        codes[k] = rank[codes[k]];
    /* the rank is monotonic, so tile extremes map to tile extremes */
    for (int k = ty0 * m->tiles_x; k < ty1 * m->tiles_x; k++) {
        m->tile_min[k] = rank[m->tile_min[k]];
        m->tile_max[k] = rank[m->tile_max[k]];
    }
}

void ff_polaroverture_area_remap(POMask *masks, int nb_masks,
                                 uint32_t *scratch)
{
    memset(scratch, 0, PO_NB_CODES * sizeof(*scratch));
    ff_polaroverture_area_count(masks, 0, masks->height, scratch);
    ff_polaroverture_area_ranks(scratch,
                                (size_t)masks->width * masks->height);
    for (int i = 0; i < nb_masks; i++)
        ff_polaroverture_area_apply(&masks[i], scratch, 0, masks[i].tiles_y);
}

int ff_polaroverture_mask_alloc(POMask *m, int width, int height)
{
    size_t tiles;

    memset(m, 0, sizeof(*m));
    if (width <= 0 || height <= 0 ||
        (size_t)width > SIZE_MAX / sizeof(*m->codes) / height)
        return AVERROR(ENOMEM);

    m->width   = width;
    m->height  = height;
    m->tiles_x = (width  + PO_TILE_W - 1) / PO_TILE_W;
    m->tiles_y = (height + PO_TILE_H - 1) / PO_TILE_H;
    m->codes    = av_malloc_array((size_t)width * height, sizeof(*m->codes));
    tiles = (size_t)m->tiles_x * m->tiles_y;
    m->tile_min = av_malloc_array(tiles, sizeof(*m->tile_min));
    m->tile_max = av_malloc_array(tiles, sizeof(*m->tile_max));
    if (!m->codes || !m->tile_min || !m->tile_max) {
        ff_polaroverture_mask_free(m);
        return AVERROR(ENOMEM);
    }
    return 0;
}

void ff_polaroverture_mask_free(POMask *m)
{
    av_freep(&m->codes);
    av_freep(&m->tile_min);
    av_freep(&m->tile_max);
}

/* code range of a block of codes */
static void block_range(uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                        ptrdiff_t stride, ptrdiff_t rows, int cols)
{
    unsigned bmin = UINT16_MAX, bmax = 0;

    for (ptrdiff_t y = 0; y < rows; y++)
        for (int x = 0; x < cols; x++) {
            bmin = FFMIN(bmin, codes[y * stride + x]);
            bmax = FFMAX(bmax, codes[y * stride + x]);
        }
    *lo = bmin;
    *hi = bmax;
}

static void tile_range_c(uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                         ptrdiff_t stride, ptrdiff_t rows, ptrdiff_t tiles)
{
    for (ptrdiff_t t = 0; t < tiles; t++)
        block_range(&lo[t], &hi[t], codes + t * PO_TILE_W, stride, rows,
                    PO_TILE_W);
}

#define CODES_C(name, type, threshold, code)                                \
static void codes_##name##_c(uint16_t *codes, const type *table,            \
                             const POCodeRow *row, ptrdiff_t start,         \
                             ptrdiff_t end)                                 \
{                                                                           \
    for (ptrdiff_t x = start; x < end; x++)                                 \
        codes[x] = code(threshold(table, row, x));                          \
}

#define THRESHOLD   ff_polaroverture_row_threshold
#define REVEAL      ff_polaroverture_row_reveal
#define LINEAR      ff_polaroverture_code_linear
#define SPREAD      ff_polaroverture_code_spread
CODES_C(linear,      float,    THRESHOLD, LINEAR)
CODES_C(spread,      float,    THRESHOLD, SPREAD)
CODES_C(spin_linear, uint16_t, REVEAL,    LINEAR)
CODES_C(spin_spread, uint16_t, REVEAL,    SPREAD)

av_cold void ff_polaroverture_mask_dsp_init(POMaskDSPContext *dsp)
{
    dsp->codes_linear      = codes_linear_c;
    dsp->codes_spread      = codes_spread_c;
    dsp->codes_spin_linear = codes_spin_linear_c;
    dsp->codes_spin_spread = codes_spin_spread_c;
    dsp->tile_range        = tile_range_c;
    dsp->spin_reach        = spin_reach_c;
    dsp->spin_lanes        = 0;

#if ARCH_X86 && HAVE_X86ASM
    ff_polaroverture_mask_dsp_init_x86(dsp);
#endif
}

/*
 * Codes of rows [y0, y1), PO_CODE_BLOCK columns at a time: a block's samples
 * look up a narrow range of directions (and of map columns), which then
 * stays in the cache from one row to the next (7-8% faster builds).
 */
#define PO_CODE_BLOCK 256

/*
 * Whether every map entry that a turning curve's kernel reads for samples
 * [a, b) of a row is finite. It reads columns up to one after that of the
 * largest r, at a or b - 1: along a row, r grows with |dx|, which the
 * kernels' rounded operations keep.
 */
static int spin_segment_finite(const POCodeRow *row, const POSpinMap *sm,
                               int a, int b)
{
    int last = 0;

    /* a kernel reads no further than column PO_SPIN_RHOS + 1 */
    if (sm->finite_cols == PO_SPIN_STRIDE)
        return 1;
    for (int k = 0; k < 2; k++) {
        float u, w = ff_polaroverture_row_polar(row, k ? b - 1 : a, &u) *
                     row->rho_scale;
        w = w < row->rho_last ? w : row->rho_last;
        last = FFMAX(last, (int)w + 1);
    }
    return last < sm->finite_cols;
}

static void mask_rows(POMask *m, const POCurve *curve, const POPolarParams *pp,
                      const POMaskDSPContext *dsp, enum POCodeMap map,
                      int y0, int y1)
{
    void (*kernel)(uint16_t *codes, const float *rdir, const POCodeRow *row,
                   ptrdiff_t start, ptrdiff_t end);
    void (*spin_kernel)(uint16_t *codes, const uint16_t *reveal,
                        const POCodeRow *row, ptrdiff_t start, ptrdiff_t end);
    POCodeRow row[PO_TILE_H][2];
    int split[PO_TILE_H];

    if (map == PO_CODES_SPREAD) {
        kernel      = dsp->codes_spread;
        spin_kernel = dsp->codes_spin_spread;
    } else {
        kernel      = dsp->codes_linear;
        spin_kernel = dsp->codes_spin_linear;
    }
    for (int y = y0; y < y1; y++)
        code_rows(row[y - y0], &split[y - y0], pp, m->width, y);
    for (int x0 = 0; x0 < m->width; x0 += PO_CODE_BLOCK) {
        int x1 = FFMIN(x0 + PO_CODE_BLOCK, m->width);
        for (int y = y0; y < y1; y++) {
            uint16_t *codes = m->codes + (size_t)y * m->width;
            POCodeRow *r = row[y - y0];
            int mid = av_clip(split[y - y0], x0, x1);

            /* the samples left of the center, then the others */
            for (int k = 0; k < 2; k++) {
                int a = k ? mid : x0, b = k ? x1 : mid;

                if (a >= b)
                    continue;
                if (pp->spin) {
                    r[k].finite = spin_segment_finite(&r[k], pp->spin, a, b);
                    spin_kernel(codes, pp->spin->reveal, &r[k], a, b);
                } else {
                    kernel(codes, curve->rdir, &r[k], a, b);
                }
            }
        }
    }
}

/* code ranges of tile row ty, from its codes */
static void mask_tile_row(POMask *m, const POMaskDSPContext *dsp, int ty)
{
    uint16_t *lo = m->tile_min + (size_t)ty * m->tiles_x;
    uint16_t *hi = m->tile_max + (size_t)ty * m->tiles_x;
    const uint16_t *codes = m->codes + (size_t)ty * PO_TILE_H * m->width;
    int rows = FFMIN(PO_TILE_H, m->height - ty * PO_TILE_H);
    int full = m->width / PO_TILE_W;

    dsp->tile_range(lo, hi, codes, m->width, rows, full);
    if (full < m->tiles_x)
        block_range(&lo[full], &hi[full], codes + full * PO_TILE_W, m->width,
                    rows, m->width - full * PO_TILE_W);
}

void ff_polaroverture_mask_tile_rows(POMask *m, const POCurve *curve,
                                     const POPolarParams *pp,
                                     const POMaskDSPContext *dsp,
                                     enum POCodeMap map, int ty0, int ty1,
                                     uint32_t *count)
{
    for (int ty = ty0; ty < ty1; ty++) {
        int y0 = ty * PO_TILE_H, y1 = FFMIN(y0 + PO_TILE_H, m->height);

        mask_rows(m, curve, pp, dsp, map, y0, y1);
        /* while the tile row is still in the cache (and area timing's
         * count then needs no second pass over the luma mask) */
        mask_tile_row(m, dsp, ty);
        if (count)
            ff_polaroverture_area_count(m, y0, y1, count);
    }
}

void ff_polaroverture_mask_build(POMask *m, const POCurve *curve,
                                 const POPolarParams *pp,
                                 const POMaskDSPContext *dsp,
                                 enum POCodeMap map)
{
    ff_polaroverture_mask_tile_rows(m, curve, pp, dsp, map, 0, m->tiles_y,
                                    NULL);
}
