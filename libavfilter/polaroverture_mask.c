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
#include "libavutil/common.h"
#include "libavutil/error.h"
#include "libavutil/log.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"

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

int ff_polaroverture_curve_parse(AVExpr **expr, const char *curve,
                                 void *log_ctx)
{
    const char *preset = preset_expr(curve);
    int ret = av_expr_parse(expr, preset ? preset : curve, curve_var_names,
                            NULL, NULL, NULL, NULL, 0, log_ctx);
    if (ret < 0)
        av_log(log_ctx, AV_LOG_ERROR, "Invalid curve '%s': expected a preset "
               "(cos, sin2, cos2, cossin, cosec3, circle, cardioid, rose3, "
               "rose4, lemniscate) or an expression in theta, W and H\n",
               curve);
    return ret;
}

/* The diamond angle of a direction: 0..4 over the turn, in quadrants of 1,
 * monotonic in theta; (dx, dy) must not both be 0. */
static inline double diamond(double dx, double dy)
{
    if (dy >= 0)
        return dx >= 0 ? dy / (dx + dy) : 1 - dx / (dy - dx);
    return dx < 0 ? 2 - dy / (-dx - dy) : 3 + dx / (dx - dy);
}

/* theta in (-pi, pi] of a diamond angle */
static double diamond_theta(double d)
{
    int q = (int)floor(d);
    double f = d - q, theta = (q & 3) * M_PI_2 + atan2(f, 1 - f);
    return theta > M_PI ? theta - 2 * M_PI : theta;
}

void ff_polaroverture_curve_sample(POCurve *curve, AVExpr *expr, double w,
                                   double h)
{
    double vars[3] = { 0, w, h };

    for (int i = 0; i <= PO_CURVE_STEPS; i++) {
        vars[0] = -M_PI + i * (2 * M_PI / PO_CURVE_STEPS);
        curve->theta[i] = fabs(av_expr_eval(expr, vars, NULL));
        vars[0] = diamond_theta(4.0 * i / PO_CURVE_STEPS);
        curve->dir[i] = fabs(av_expr_eval(expr, vars, NULL));
    }
}

/* a table over one turn at position u in [0, PO_CURVE_STEPS] */
static inline double table_lookup(const float *table, double u)
{
    int i = (int)u;
    double frac, v0, v1;

    i = av_clip(i, 0, PO_CURVE_STEPS - 1);
    frac = u - i;
    v0 = table[i];
    v1 = table[i + 1];
    /* Interpolating across a pole or an undefined sample would invent
     * values; take the nearest sample there instead. */
    if (!isfinite(v0) || !isfinite(v1))
        return frac < 0.5 ? v0 : v1;
    return v0 + (v1 - v0) * frac;
}

/* |f(theta)| interpolated from the sampled curve */
static double curve_lookup(const POCurve *curve, double theta)
{
    return table_lookup(curve->theta,
                        (theta + M_PI) * (PO_CURVE_STEPS / (2 * M_PI)));
}

/* angle in [-pi, pi) */
static double wrap_angle(double a)
{
    a = fmod(a + M_PI, 2 * M_PI);
    return (a < 0 ? a + 2 * M_PI : a) - M_PI;
}

av_cold int ff_polaroverture_spin_init(POSpinMap *sm, const POCurve *curve,
                                      double spin)
{
    sm->reach = av_malloc_array((size_t)PO_SPIN_THETAS * (PO_SPIN_STEPS + 1),
                                sizeof(*sm->reach));
    if (!sm->reach)
        return AVERROR(ENOMEM);

    for (int i = 0; i < PO_SPIN_THETAS; i++) {
        float *row = sm->reach + (size_t)i * (PO_SPIN_STEPS + 1);
        double theta = diamond_theta(4.0 * i / PO_SPIN_THETAS);
        double best = 0;

        row[0] = 0;
        for (int k = 1; k <= PO_SPIN_STEPS; k++) {
            double p = (double)k / PO_SPIN_STEPS;
            double f = curve_lookup(curve, wrap_angle(theta - spin * p));
            if (p * f > best)   /* false for NaN */
                best = p * f;
            row[k] = best;
        }
    }
    return 0;
}

void ff_polaroverture_spin_free(POSpinMap *sm)
{
    av_freep(&sm->reach);
}

/* first p on one direction's running maximum, interpolated between steps */
static double reveal_on_row(const float *row, double rho)
{
    int lo = 0, hi = PO_SPIN_STEPS;

    if (rho <= 0)
        return 0;
    if (!(row[hi] >= rho))
        return INFINITY;
    while (hi - lo > 1) {
        int mid = (lo + hi) >> 1;
        if (row[mid] >= rho)
            hi = mid;
        else
            lo = mid;
    }
    return (lo + (rho - row[lo]) / (row[hi] - row[lo])) / PO_SPIN_STEPS;
}

/* first progress at which a sample in the direction of diamond angle dir
 * (0..4, see POCurve), at r / R = rho, is inside the turning curve */
static double spin_reveal(const POSpinMap *sm, double dir, double rho)
{
    double u = dir * (PO_SPIN_THETAS / 4.0);
    int i = av_clip((int)floor(u), 0, PO_SPIN_THETAS - 1);
    double frac = av_clipd(u - i, 0, 1);
    double t0 = reveal_on_row(sm->reach + (size_t)i * (PO_SPIN_STEPS + 1), rho);
    double t1 = reveal_on_row(sm->reach + (size_t)((i + 1) % PO_SPIN_THETAS) *
                              (PO_SPIN_STEPS + 1), rho);

    if (!isfinite(t0) || !isfinite(t1))
        return frac < 0.5 ? t0 : t1;
    return t0 + (t1 - t0) * frac;
}

static av_always_inline double
threshold(const POCurve *curve, const POPolarParams *pp, double dx, double dy)
{
    double r = sqrt(dx * dx + dy * dy), d, f;

    if (!r)         /* the center itself: on every curve not zero there */
        d = 0;
    else
        d = diamond(dx, dy);
    if (pp->half_angle) {
        /* the paper's atan(dy / dx): the opposite half-turn folded over */
        if (d > 1 && d < 3)
            d += 2;
        if (d >= 4)
            d -= 4;
    }

    if (pp->spin)
        return spin_reveal(pp->spin, d, r / pp->radius);

    f = table_lookup(curve->dir, d * (PO_CURVE_STEPS / 4.0));
    if (!(f > 0))
        return INFINITY;
    if (isinf(f))
        return 0;
    return r / (pp->radius * f);
}

/* Chroma samples sit where MPEG-2 and H.264 put them by default:
 * left-sited horizontally, centered vertically. */
static inline double sample_dx(const POPolarParams *pp, int x)
{
    return (double)x * (1 << pp->log2_sx) - pp->x0;
}

static inline double sample_dy(const POPolarParams *pp, int y)
{
    return (y + 0.5) * (1 << pp->log2_sy) - 0.5 - pp->y0;
}

static av_always_inline uint16_t map_code(enum POCodeMap map, double t)
{
    double v;
    int c;

    if (map == PO_CODES_SPREAD) {
        if (!(t < INFINITY))
            return PO_CODE_NEVER;
        v = t <= 0 ? 0 : t / (1 + t) * (PO_CODE_NEVER - 1);
    } else {
        if (!(t <= PO_T_MAX))
            return PO_CODE_NEVER;
        v = t <= 0 ? 0 : t * PO_CODE_ONE;
    }
    c = (int)v;     /* ceil, without the libm call */
    return c + (c < v);
}

int ff_polaroverture_area_remap(POMask *masks, int nb_masks)
{
    const POMask *luma = masks;
    size_t n = (size_t)luma->width * luma->height;
    uint64_t below = 0;
    uint32_t *count = av_calloc(PO_NB_CODES, sizeof(*count));
    uint16_t *rank  = av_malloc_array(PO_NB_CODES, sizeof(*rank));

    if (!count || !rank) {
        av_free(count);
        av_free(rank);
        return AVERROR(ENOMEM);
    }
    for (size_t i = 0; i < n; i++)
        count[luma->codes[i]]++;
    for (int c = 0; c < PO_NB_CODES; c++) {
        below += count[c];
        rank[c] = (uint16_t)((below * PO_CODE_ONE + n - 1) / n);
    }

    /* the rank is monotonic, so tile extremes map to tile extremes */
    for (int i = 0; i < nb_masks; i++) {
        POMask *m = &masks[i];
        for (size_t k = 0; k < (size_t)m->width * m->height; k++)
            m->codes[k] = rank[m->codes[k]];
        for (int k = 0; k < m->tiles_x * m->tiles_y; k++) {
            m->tile_min[k] = rank[m->tile_min[k]];
            m->tile_max[k] = rank[m->tile_max[k]];
        }
    }
    av_free(count);
    av_free(rank);
    return 0;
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

void ff_polaroverture_mask_rows(POMask *m, const POCurve *curve,
                                const POPolarParams *pp, enum POCodeMap map,
                                int y0, int y1)
{
    for (int y = y0; y < y1; y++) {
        uint16_t *row = m->codes + (size_t)y * m->width;
        double dy = sample_dy(pp, y);
        for (int x = 0; x < m->width; x++)
            row[x] = map_code(map, threshold(curve, pp, sample_dx(pp, x), dy));
    }
}

void ff_polaroverture_mask_tiles(POMask *m, int ty0, int ty1)
{
    for (int ty = ty0; ty < ty1; ty++) {
        int y1 = FFMIN((ty + 1) * PO_TILE_H, m->height);
        for (int tx = 0; tx < m->tiles_x; tx++) {
            int x1 = FFMIN((tx + 1) * PO_TILE_W, m->width);
            unsigned lo = UINT16_MAX, hi = 0;
            for (int y = ty * PO_TILE_H; y < y1; y++) {
                const uint16_t *row = m->codes + (size_t)y * m->width;
                for (int x = tx * PO_TILE_W; x < x1; x++) {
                    lo = FFMIN(lo, row[x]);
                    hi = FFMAX(hi, row[x]);
                }
            }
            m->tile_min[ty * m->tiles_x + tx] = lo;
            m->tile_max[ty * m->tiles_x + tx] = hi;
        }
    }
}

void ff_polaroverture_mask_build(POMask *m, const POCurve *curve,
                                 const POPolarParams *pp, enum POCodeMap map)
{
    ff_polaroverture_mask_rows(m, curve, pp, map, 0, m->height);
    ff_polaroverture_mask_tiles(m, 0, m->tiles_y);
}
