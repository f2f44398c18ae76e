/*
 * polaroverture: the frames of a transition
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

#include "libavutil/avconfig.h"
#include "libavutil/avstring.h"
#include "libavutil/bprint.h"
#include "libavutil/common.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavutil/opt.h"
#include "libavutil/pixdesc.h"

#include "avfilter.h"
#include "filters.h"
#include "formats.h"
#include "video.h"

#include "polaroverture_compat.h"
#include "polaroverture_render.h"
#include "vf_polaroverture_init.h"

static int is_supported_format(const AVPixFmtDescriptor *desc)
{
    int depth = desc->comp[0].depth;
    int bytes = (depth + 7) / 8;

    if (desc->flags & (AV_PIX_FMT_FLAG_HWACCEL | AV_PIX_FMT_FLAG_BITSTREAM |
                       AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_FLOAT |
                       AV_PIX_FMT_FLAG_BAYER))
        return 0;
    if (depth < 8 || depth > 16)
        return 0;
    /* the kernels read 16-bit samples in native byte order */
    if (depth > 8 && !!(desc->flags & AV_PIX_FMT_FLAG_BE) != AV_HAVE_BIGENDIAN)
        return 0;
    /* one component per plane, nothing packed or shifted */
    if (av_pix_fmt_count_planes(av_pix_fmt_desc_get_id(desc)) !=
        desc->nb_components)
        return 0;
    for (int i = 0; i < desc->nb_components; i++) {
        const AVComponentDescriptor *c = &desc->comp[i];
        if (c->depth != depth || c->step != bytes || c->offset || c->shift)
            return 0;
        for (int j = 0; j < i; j++)
            if (desc->comp[j].plane == c->plane)
                return 0;
    }
    return 1;
}

int ff_polaroverture_render_supported(enum AVPixelFormat format)
{
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(format);

    return desc && is_supported_format(desc);
}

int ff_polaroverture_render_formats(AVFilterFormats **formats)
{
    const AVPixFmtDescriptor *desc = NULL;
    int ret;

    while ((desc = av_pix_fmt_desc_next(desc))) {
        if (!is_supported_format(desc))
            continue;
        if ((ret = ff_add_format(formats, av_pix_fmt_desc_get_id(desc))) < 0)
            return ret;
    }
    return 0;
}

int ff_polaroverture_render_init(AVFilterContext *ctx, PORender *r)
{
    return ff_polaroverture_shape_parse(&r->curve, ctx, r->curve_str,
                                        r->x0_str, r->y0_str);
}

static void free_masks(POMask *masks)
{
    for (int i = 0; i < 2; i++)
        ff_polaroverture_mask_free(&masks[i]);
}

void ff_polaroverture_render_uninit(PORender *r)
{
    av_expr_free(r->curve);
    r->curve = NULL;
    free_masks(r->masks);
    av_freep(&r->curve_tab);
    av_freep(&r->area_scratch);
    ff_polaroverture_spin_free(&r->spin_map);
    for (int i = 0; i < FF_ARRAY_ELEMS(r->tile_weight); i++) {
        av_freep(&r->tile_weight[i]);
        av_freep(&r->tile_run_end[i]);
    }
    for (int i = 0; i < FF_ARRAY_ELEMS(r->built); i++)
        av_freep(&r->built[i]);
}

/** Whether |f| is positive in some direction. */
static int curve_has_direction(const POCurve *curve)
{
    for (int i = 0; i <= PO_CURVE_STEPS; i++)
        if (curve->rdir[i] < INFINITY)     /* false for NaN */
            return 1;
    return 0;
}

/** Whether some sample switches before p = 1. */
static int switches_early(const POMask *m)
{
    for (int k = 0; k < m->tiles_x * m->tiles_y; k++)
        if (m->tile_min[k] < PO_CODE_ONE)
            return 1;
    return 0;
}

typedef struct MaskJob {
    int nb_masks;
    POMask *masks;
    POPolarParams pp[2];        ///< of each mask
    const POCurve *curve;
    const POMaskDSPContext *dsp;
    enum POCodeMap codes;
    uint32_t *area_count;       ///< PO_NB_CODES luma code counts a slice, or NULL
} MaskJob;

/**
 * The slices a mask build is cut into. The threads take them in turn, so
 * with more slices than threads, a thread that the host slows down does
 * less of the work. (A frame's blend stays at a slice a thread: it takes
 * about a millisecond, and more slices made it slower.)
 */
static int build_jobs(AVFilterContext *ctx)
{
    const int threads = ff_filter_get_nb_threads(ctx);

    return threads > 1 ? 4 * threads : 1;
}

typedef struct SpinJob {
    POSpinMap *map;
    const POCurve *curve;
    const POMaskDSPContext *dsp;
    double spin;
} SpinJob;

static int spin_slice(AVFilterContext *ctx, void *arg, int jobnr, int nb_jobs)
{
    const SpinJob *job = arg;
    /* slices of whole groups of the directions done at once */
    const int groups = PO_SPIN_THETAS / PO_SPIN_LANES;

    ff_polaroverture_spin_rows(job->map, job->curve, job->dsp, job->spin,
                               PO_SPIN_LANES *
                               ff_slice_pos(groups, jobnr, nb_jobs),
                               PO_SPIN_LANES *
                               ff_slice_pos(groups, jobnr + 1, nb_jobs));
    return 0;
}

typedef struct AreaJob {
    POMask *mask;
    const uint32_t *rank;
} AreaJob;

static int area_apply_slice(AVFilterContext *ctx, void *arg, int jobnr,
                            int nb_jobs)
{
    const AreaJob *job = arg;
    POMask *m = job->mask;

    ff_polaroverture_area_apply(m, job->rank,
                                ff_slice_pos(m->tiles_y, jobnr, nb_jobs),
                                ff_slice_pos(m->tiles_y, jobnr + 1, nb_jobs));
    return 0;
}

/**
 * Area timing: the ranks of the codes in area_scratch[], from the counts
 * of the jobs slices that built the masks (integer sums: the ranks do not
 * depend on threads).
 */
static void area_ranks(PORender *r, int jobs)
{
    uint32_t *count = r->area_scratch;

    for (int j = 1; j < jobs; j++)
        for (int c = 0; c < PO_NB_CODES; c++)
            count[c] += count[(size_t)j * PO_NB_CODES + c];
    ff_polaroverture_area_ranks(count, (size_t)r->masks[0].width *
                                       r->masks[0].height);
}

/**
 * Replace the codes by their ranks for a soft edge, whose ramp is linear
 * in the rank; a hard edge does without this pass (half the cost of a
 * 2160p build beyond the masks themselves).
 */
static void rank_codes(AVFilterContext *ctx, PORender *r)
{
    if (r->timing != PO_TIMING_AREA || r->codes_ranked || r->softness <= 0)
        return;
    for (int i = 0; i < r->nb_masks; i++) {
        AreaJob job = { &r->masks[i], r->area_scratch };
        ff_filter_execute(ctx, area_apply_slice, &job, NULL,
                          FFMIN(r->area_jobs, r->masks[i].tiles_y));
    }
    r->codes_ranked = 1;
    r->codes_version++;
}

/** The cut in the codes as they are for a cut in the ranks. */
static unsigned unranked_cut(const PORender *r, unsigned cut)
{
    unsigned lo = 0, hi = PO_NB_CODES;

    if (r->timing != PO_TIMING_AREA || r->codes_ranked)
        return cut;
    /* the first code whose rank is not below the cut */
    while (lo < hi) {
        unsigned mid = lo + (hi - lo) / 2;
        if (r->area_scratch[mid] < cut)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* a slice of every mask, so that one pass over the threads builds all */
static int mask_slice(AVFilterContext *ctx, void *arg, int jobnr, int nb_jobs)
{
    const MaskJob *job = arg;
    uint32_t *count = NULL;

    if (job->area_count) {
        count = job->area_count + (size_t)jobnr * PO_NB_CODES;
        memset(count, 0, PO_NB_CODES * sizeof(*count));
    }
    for (int i = 0; i < job->nb_masks; i++) {
        POMask *m = &job->masks[i];
        int n = m->tiles_y;

        /* the luma mask gives the distribution of area timing */
        ff_polaroverture_mask_tile_rows(m, job->curve, &job->pp[i], job->dsp,
                                        job->codes,
                                        ff_slice_pos(n, jobnr, nb_jobs),
                                        ff_slice_pos(n, jobnr + 1, nb_jobs),
                                        i ? NULL : count);
    }
    return 0;
}

/**
 * Compute the masks of every plane geometry for the current options and
 * the given curve, reusing their buffers where the size fits. new_curve:
 * curve is not the one sampled before. Everything that can fail comes
 * before the first code is written, so that a failure leaves the masks as
 * they were.
 */
static int build_masks(AVFilterContext *ctx, PORender *r, AVExpr *curve,
                       int new_curve, enum AVPixelFormat format)
{
    POMask *masks = r->masks;
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(format);
    int w = r->w, h = r->h;
    const int threads = ff_filter_get_nb_threads(ctx);
    const int nb_jobs = build_jobs(ctx);
    POPolarParams pp = {
        .radius     = r->reach * FFMAX(w, h),
        .half_angle = r->angle == PO_ANGLE_HALF,
    };
    POMask fresh[2] = { { 0 } };
    POSpinMap *spin = &r->spin_map;
    MaskJob job;
    int mask_jobs;
    enum POCodeMap codes = r->timing == PO_TIMING_AREA ? PO_CODES_SPREAD
                                                       : PO_CODES_LINEAR;
    int ret;

    ret = ff_polaroverture_eval_center(ctx, "x0", r->x0_str, w, h, &pp.x0,
                                       NULL, 0);
    if (ret < 0)
        return ret;
    ret = ff_polaroverture_eval_center(ctx, "y0", r->y0_str, w, h, &pp.y0,
                                       NULL, 0);
    if (ret < 0)
        return ret;

    if (!r->curve_tab) {
        r->curve_tab = av_malloc(sizeof(*r->curve_tab));
        if (!r->curve_tab)
            return AVERROR(ENOMEM);
    }
    /* area timing's counts: a slice per thread, as each slice's counts are
     * summed after the build */
    if (r->timing == PO_TIMING_AREA && !r->area_scratch) {
        r->area_scratch = av_malloc_array((size_t)threads * PO_NB_CODES,
                                          sizeof(*r->area_scratch));
        if (!r->area_scratch)
            return AVERROR(ENOMEM);
        r->area_jobs = threads;
    }
    /* the sampled curve is kept for the commands that move it */
    if (new_curve || !r->curve_tab_valid || (r->spin && !r->curve_tab_theta)) {
        /* its time is bounded by its text (ff_polaroverture_curve_parse()) */
        ff_polaroverture_curve_sample(r->curve_tab, curve, w, h, !!r->spin);
        /* until the masks are built from it, it is not the curve in use */
        r->curve_tab_valid = 0;
        r->curve_tab_theta = !!r->spin;
        r->has_direction = curve_has_direction(r->curve_tab);
        if (!r->has_direction)
            av_log(ctx, AV_LOG_WARNING, "The curve is zero or undefined in "
                   "every direction: nothing switches before the transition "
                   "ends, which is a cut\n");
    }
    if (r->spin) {
        /* the farthest sample, chroma included, is within a pixel of the
         * frame */
        double far = 0;
        SpinJob job = { spin, r->curve_tab, &r->mask_dsp, r->spin };

        for (int c = 0; c < 4; c++)
            far = FFMAX(far, hypot((c & 1 ? w : -1) - pp.x0,
                                   (c & 2 ? h : -1) - pp.y0));
        ret = ff_polaroverture_spin_alloc(spin, far / pp.radius);
        if (ret < 0)
            return ret;
        ff_filter_execute(ctx, spin_slice, &job, NULL, nb_jobs);
        ff_polaroverture_spin_wrap(spin);
        pp.spin = spin;
    } else {
        ff_polaroverture_spin_free(spin);
    }
    for (int i = 0; i < r->nb_masks; i++) {
        int mw = i ? AV_CEIL_RSHIFT(w, desc->log2_chroma_w) : w;
        int mh = i ? AV_CEIL_RSHIFT(h, desc->log2_chroma_h) : h;

        if (masks[i].codes && masks[i].width == mw && masks[i].height == mh)
            continue;
        ret = ff_polaroverture_mask_alloc(&fresh[i], mw, mh);
        if (ret < 0) {
            av_log(ctx, AV_LOG_ERROR,
                   "Cannot allocate the %dx%d mask: out of memory\n", mw, mh);
            free_masks(fresh);
            return ret;
        }
    }

    job.nb_masks = r->nb_masks;
    job.masks    = masks;
    job.curve    = r->curve_tab;
    job.dsp      = &r->mask_dsp;
    job.codes    = codes;
    job.area_count = r->timing == PO_TIMING_AREA ? r->area_scratch : NULL;
    for (int i = 0; i < r->nb_masks; i++) {
        if (fresh[i].codes) {
            ff_polaroverture_mask_free(&masks[i]);
            masks[i] = fresh[i];
        }
        job.pp[i] = pp;
        job.pp[i].log2_sx = i ? desc->log2_chroma_w : 0;
        job.pp[i].log2_sy = i ? desc->log2_chroma_h : 0;
    }
    mask_jobs = FFMIN(masks[r->nb_masks - 1].tiles_y, nb_jobs);
    if (job.area_count) /* area_scratch holds area_jobs slices' counts */
        mask_jobs = FFMIN(mask_jobs, r->area_jobs);
    ff_filter_execute(ctx, mask_slice, &job, NULL, mask_jobs);
    r->codes_ranked = 0;
    r->codes_version++;
    r->curve_tab_valid = 1;
    r->nb_builds++;
    if (r->has_direction && r->transition == PO_TRANSITION_POLAR &&
        !switches_early(masks))
        av_log(ctx, AV_LOG_WARNING, "Nothing switches before the transition "
               "ends, which is a cut: the start point (x0 %g, y0 %g) is too "
               "far from the frame for reach %g\n", pp.x0, pp.y0, r->reach);
    if (r->timing == PO_TIMING_AREA) {
        area_ranks(r, mask_jobs);
        rank_codes(ctx, r);
    }
    av_log(ctx, AV_LOG_DEBUG, "Masks built: curve '%s', center (%g, %g), "
           "reach %g, spin %g\n", r->curve_str, pp.x0, pp.y0, r->reach,
           r->spin);
    return 0;
}

/**
 * The options whose change needs new masks; the others only move the edge,
 * which every frame sets up anyway.
 */
static const char *const geometry_options[PO_NB_GEOMETRY] = {
    "curve", "x0", "y0", "reach", "spin"
};

static int changes_geometry(const char *option)
{
    for (int i = 0; i < FF_ARRAY_ELEMS(geometry_options); i++)
        if (!strcmp(option, geometry_options[i]))
            return 1;
    return 0;
}

/** Keep the geometry the masks were built with, to go back to it. */
static int save_built(AVFilterContext *ctx, PORender *r)
{
    for (int i = 0; i < FF_ARRAY_ELEMS(geometry_options); i++) {
        char *value = NULL;
        int ret = av_opt_get(ctx->priv, geometry_options[i], 0,
                             (uint8_t **)&value);
        if (ret < 0)
            return ret;
        av_free(r->built[i]);
        r->built[i] = value;
    }
    return 0;
}

/** Go back to the geometry the masks were built with. */
static int restore_built(AVFilterContext *ctx, PORender *r)
{
    AVExpr *curve = NULL;
    int ret;

    for (int i = 0; i < FF_ARRAY_ELEMS(geometry_options); i++)
        if ((ret = av_opt_set(ctx->priv, geometry_options[i], r->built[i],
                              0)) < 0)
            return ret;
    if ((ret = ff_polaroverture_curve_parse(&curve, r->curve_str, ctx, NULL,
                                            0)) < 0)
        return ret;
    FFSWAP(AVExpr *, r->curve, curve);
    av_expr_free(curve);
    return 0;
}

int ff_polaroverture_render_config(AVFilterContext *ctx, PORender *r, int w,
                                   int h, enum AVPixelFormat format)
{
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(format);
    int ret;

    r->w = w;
    r->h = h;
    r->nb_planes = av_pix_fmt_count_planes(format);
    r->bytes_per_sample = desc->comp[0].depth > 8 ? 2 : 1;
    /* subsampled chroma planes, or one plane of interleaved chroma (nv12),
     * have their own mask */
    r->nb_masks =
        1 + ((desc->log2_chroma_w || desc->log2_chroma_h) && r->nb_planes > 1);
    for (int p = 0; p < r->nb_planes; p++)
        r->plane_mask[p] = r->nb_masks > 1 && (p == 1 || p == 2);
    ff_polaroverture_dsp_init(&r->dsp, desc->comp[0].depth);
    ff_polaroverture_mask_dsp_init(&r->mask_dsp);

    free_masks(r->masks);
    r->format = format;
    r->nb_builds = 0;
    if ((ret = build_masks(ctx, r, r->curve, 1, format)) < 0 ||
        (ret = save_built(ctx, r)) < 0)
        return ret;
    r->masks_stale = r->curve_changed = 0;
    for (int i = 0; i < r->nb_masks; i++) {
        size_t tiles = (size_t)r->masks[i].tiles_x * r->masks[i].tiles_y;

        av_freep(&r->tile_weight[i]);
        av_freep(&r->tile_run_end[i]);
        r->tile_weight[i]  = av_malloc_array(tiles, sizeof(*r->tile_weight[i]));
        r->tile_run_end[i] = av_malloc_array(tiles,
                                             sizeof(*r->tile_run_end[i]));
        if (!r->tile_weight[i] || !r->tile_run_end[i])
            return AVERROR(ENOMEM);
    }
    av_log(ctx, AV_LOG_VERBOSE, "%dx%d %s, time base %d/%d, %s kernels, "
           "%d slice threads\n", w, h, av_get_pix_fmt_name(format),
           ctx->outputs[0]->time_base.num, ctx->outputs[0]->time_base.den,
           r->dsp.select_codes != select_codes_8_c &&
           r->dsp.select_codes != select_codes_16_c ? "SIMD" : "C",
           ff_filter_get_nb_threads(ctx));
    return 0;
}

/**
 * Build the masks for the geometry commands received since the last frame,
 * once however many they were. A shape that cannot be built is undone:
 * the stream goes on with the masks it had.
 */
static int apply_commands(AVFilterContext *ctx, PORender *r)
{
    int ret;

    if (r->masks_stale) {
        ret = build_masks(ctx, r, r->curve, r->curve_changed, r->format);
        r->masks_stale = r->curve_changed = 0;
        if (ret == AVERROR(ENOMEM))
            return ret;
        if (ret < 0) {
            av_log(ctx, AV_LOG_ERROR, "The shape the commands asked for "
                   "cannot be built (%s); the previous one is kept\n",
                   av_err2str(ret));
            ret = restore_built(ctx, r);
        } else {
            ret = save_built(ctx, r);
        }
        if (ret < 0)
            return ret;
    }
    /* a soft edge from now on: area timing's codes become the ranks */
    rank_codes(ctx, r);
    return 0;
}

static double ease(int easing, double p)
{
    switch (easing) {
    case PO_EASING_IN:    return p * p * p;
    case PO_EASING_OUT:   return 1 - (1 - p) * (1 - p) * (1 - p);
    case PO_EASING_INOUT: return p < 0.5 ? 4 * p * p * p
                                         : 1 - 4 * (1 - p) * (1 - p) * (1 - p);
    default:              return p;
    }
}

/** Classify tiles by their extreme codes under a hard cut. */
static void classify_hard(PORender *r)
{
    const int32_t below = r->hard_swap ? 0 : PO_WEIGHT_ONE;

    for (int i = 0; i < r->nb_masks; i++) {
        const POMask *m = &r->masks[i];
        for (int k = 0; k < m->tiles_x * m->tiles_y; k++)
            r->tile_weight[i][k] =
                m->tile_max[k] <  r->hard_cut ? below :
                m->tile_min[k] >= r->hard_cut ? PO_WEIGHT_ONE - below : -1;
    }
}

/** Set up the soft edge at eased progress q and classify the tiles. */
static void set_soft(PORender *r, double q)
{
    PORamp *ramp = &r->ramp;

    ff_polaroverture_ramp_init(ramp,
                               lrint(q * (1 + r->softness) * PO_CODE_ONE),
                               av_clip(lrint(r->softness * PO_CODE_ONE), 1,
                                       PO_CODE_NEVER),
                               r->invert);

    /* uniform tiles lie wholly on a plateau of the ramp: at or past its
     * end (weight 0) or before its start (full weight) */
    for (int i = 0; i < r->nb_masks; i++) {
        const POMask *m = &r->masks[i];
        const int32_t none = ramp->invert ? PO_WEIGHT_ONE : 0;
        for (int k = 0; k < m->tiles_x * m->tiles_y; k++)
            r->tile_weight[i][k] =
                m->tile_min[k] >= ramp->k ? none :
                m->tile_max[k] <= ramp->k - (int)ramp->d ? PO_WEIGHT_ONE - none
                                                         : -1;
    }
}

/**
 * Set up the edge and the tile classes for time t of a transition of end
 * ticks, p = t * step.
 */
static void set_edge(PORender *r, int64_t t, int64_t end, AVRational step)
{
    double p = (double)t * step.num / step.den;

    r->hard = 1;
    r->hard_swap = 0;
    r->fade = 0;
    if (t <= 0 || t >= end) {
        /* the paper's first and last frames: all A, all B */
        r->hard_cut = t <= 0 ? 0 : PO_NB_CODES;
    } else if (r->transition == PO_TRANSITION_FADE) {
        int w = lrint(ease(r->easing, p) * PO_WEIGHT_ONE);
        for (int i = 0; i < r->nb_masks; i++)
            for (int k = 0; k < r->masks[i].tiles_x * r->masks[i].tiles_y; k++)
                r->tile_weight[i][k] = w;
        r->hard = 0;
        r->fade = 1;
        r->fade_weight = w;
        return;
    } else if (r->softness <= 0) {
        /* B where T <= q, i.e. code < floor(q * PO_CODE_ONE) + 1; inverted,
         * A there. Without easing q = p (or 1 - p) is taken exactly from the
         * timestamps, so that p = k / n switches exactly at T = k / n. */
        int64_t num = (int64_t)step.num * PO_CODE_ONE;
        int64_t code;

        if (r->easing != PO_EASING_LINEAR)
            code = floor(ease(r->easing, r->invert ? 1 - p : p) * PO_CODE_ONE);
        else if (r->invert)
            code = PO_CODE_ONE -
                   av_rescale_rnd(t, num, step.den, AV_ROUND_UP);
        else
            code = av_rescale_rnd(t, num, step.den, AV_ROUND_DOWN);
        r->hard_cut  = av_clip64(code + 1, 0, PO_NB_CODES);
        r->hard_swap = r->invert;
    } else {
        set_soft(r, ease(r->easing, r->invert ? 1 - p : p));
        r->hard = 0;
        return;
    }
    r->hard_cut = unranked_cut(r, r->hard_cut);
    classify_hard(r);
}

/*
 * The runs of tiles of one weight in each tile row, once a frame: finding
 * them row by row took a quarter of a 1080p hard-edge frame.
 */
static void find_tile_runs(PORender *r)
{
    for (int i = 0; i < r->nb_masks; i++) {
        const POMask *m = &r->masks[i];

        for (int ty = 0; ty < m->tiles_y; ty++) {
            const int32_t *w = r->tile_weight[i] + (size_t)ty * m->tiles_x;
            int *end = r->tile_run_end[i] + (size_t)ty * m->tiles_x;

            end[m->tiles_x - 1] = m->tiles_x;
            for (int tx = m->tiles_x - 2; tx >= 0; tx--)
                end[tx] = w[tx + 1] == w[tx] ? end[tx + 1] : tx + 1;
        }
    }
}

typedef struct BlendJob {
    const PORender *r;
    AVFrame *out;
    const AVFrame *a, *b;
} BlendJob;

static int blend_slice(AVFilterContext *ctx, void *arg, int jobnr, int nb_jobs)
{
    const BlendJob *td = arg;
    const PORender *r = td->r;
    const int bps = r->bytes_per_sample;

    for (int p = 0; p < r->nb_planes; p++) {
        const POMask *m = &r->masks[r->plane_mask[p]];
        const int32_t *tile_weight = r->tile_weight[r->plane_mask[p]];
        const int *tile_run_end = r->tile_run_end[r->plane_mask[p]];
        int y_start = ff_slice_pos(m->height, jobnr, nb_jobs);
        int y_end   = ff_slice_pos(m->height, jobnr + 1, nb_jobs);

        for (int y = y_start; y < y_end; y++) {
            uint8_t *dst = td->out->data[p] + y * td->out->linesize[p];
            const uint8_t *a = td->a->data[p] + y * td->a->linesize[p];
            const uint8_t *b = td->b->data[p] + y * td->b->linesize[p];
            const uint16_t *codes = m->codes + (size_t)y * m->width;
            const int32_t *row_weight =
                tile_weight + (y / PO_TILE_H) * m->tiles_x;
            const int *row_run_end =
                tile_run_end + (y / PO_TILE_H) * m->tiles_x;

            /* runs of tiles of one class: copies, uniform blends or per
             * sample */
            for (int tx = 0; tx < m->tiles_x;) {
                int32_t w = row_weight[tx];
                int end = row_run_end[tx], x0, n;

                x0 = tx * PO_TILE_W;
                n  = FFMIN(end * PO_TILE_W, m->width) - x0;
                if (!w)
                    memcpy(dst + x0 * bps, a + x0 * bps, n * bps);
                else if (w == PO_WEIGHT_ONE)
                    memcpy(dst + x0 * bps, b + x0 * bps, n * bps);
                else if (w < 0 && r->hard)
                    r->dsp.select_codes(dst + x0 * bps,
                                        (r->hard_swap ? b : a) + x0 * bps,
                                        (r->hard_swap ? a : b) + x0 * bps,
                                        codes + x0, r->hard_cut, n);
                else if (w < 0)
                    r->dsp.blend_ramp(dst + x0 * bps, a + x0 * bps,
                                      b + x0 * bps, codes + x0, &r->ramp, n);
                else
                    r->dsp.blend_uniform(dst + x0 * bps, a + x0 * bps,
                                         b + x0 * bps, w, n);
                tx = end;
            }
        }
    }
    return 0;
}

/** Warn once if the inputs differ in what the output takes from A. */
static void check_props(AVFilterContext *ctx, PORender *r, const AVFrame *a,
                        const AVFrame *b)
{
    if (r->props_checked)
        return;
    r->props_checked = 1;
    if (a->color_range != b->color_range || a->colorspace != b->colorspace ||
        av_cmp_q(a->sample_aspect_ratio, b->sample_aspect_ratio))
        av_log(ctx, AV_LOG_WARNING, "The inputs differ in color range "
               "(%s/%s), color space (%s/%s) or sample aspect ratio "
               "(%d:%d/%d:%d); the output has the %s input's\n",
               av_color_range_name(a->color_range),
               av_color_range_name(b->color_range),
               av_color_space_name(a->colorspace),
               av_color_space_name(b->colorspace),
               a->sample_aspect_ratio.num, a->sample_aspect_ratio.den,
               b->sample_aspect_ratio.num, b->sample_aspect_ratio.den,
               r->a_name);
}

int ff_polaroverture_render_edge(AVFilterContext *ctx, PORender *r,
                                 const AVFrame *a, const AVFrame *b,
                                 int64_t t, int64_t end, AVRational step)
{
    int ret;

    check_props(ctx, r, a, b);
    if ((ret = apply_commands(ctx, r)) < 0)
        return ret;
    set_edge(r, t, end, step);
    return 0;
}

int ff_polaroverture_render_frame(AVFilterContext *ctx, PORender *r,
                                  const AVFrame *a, const AVFrame *b,
                                  int64_t t, int64_t end, AVRational step,
                                  AVFrame **out)
{
    AVFilterLink *outlink = ctx->outputs[0];
    BlendJob job = { r, NULL, a, b };
    int ret;

    if ((ret = ff_polaroverture_render_edge(ctx, r, a, b, t, end, step)) < 0)
        return ret;
    job.out = ff_get_video_buffer(outlink, outlink->w, outlink->h);
    if (!job.out)
        return AVERROR(ENOMEM);
    if ((ret = av_frame_copy_props(job.out, a)) < 0) {
        av_frame_free(&job.out);
        return ret;
    }
    find_tile_runs(r);
    ff_filter_execute(ctx, blend_slice, &job, NULL,
                      FFMIN(r->h, ff_filter_get_nb_threads(ctx)));
    *out = job.out;
    return 0;
}

/**
 * Check a geometry option just set by a command; the masks are built at
 * the next frame. The reason of a refusal goes to why.
 */
static int check_geometry(AVFilterContext *ctx, PORender *r,
                          const char *option, char *why, int why_len)
{
    AVExpr *curve = NULL;
    double value;
    int ret = 0;

    if (!strcmp(option, "curve")) {
        if ((ret = ff_polaroverture_curve_parse(&curve, r->curve_str, ctx, why,
                                                why_len)) < 0)
            return ret;
        FFSWAP(AVExpr *, r->curve, curve);
        av_expr_free(curve);
        r->curve_changed = 1;
    } else if (!strcmp(option, "x0") || !strcmp(option, "y0")) {
        const char *expr = option[0] == 'x' ? r->x0_str : r->y0_str;

        /* before configuration, the configuration evaluates it */
        ret = r->w ? ff_polaroverture_eval_center(ctx, option, expr, r->w, r->h,
                                                  &value, why, why_len)
                   : ff_polaroverture_center_check(ctx, option, expr, why,
                                                   why_len);
    }
    r->masks_stale |= ret >= 0;
    return ret;
}

/** What an option takes, for the reply to a value av_opt refused. */
static void describe_option(AVFilterContext *ctx, const char *name, char *why,
                            int why_len)
{
    const AVOption *o = av_opt_find(ctx->priv, name, NULL, 0, 0), *c = NULL;
    AVBPrint bp;
    const char *sep = "";

    if (!o)
        return;
    av_bprint_init_for_buffer(&bp, why, why_len);
    av_bprintf(&bp, "%s takes ", name);
    if (o->type == AV_OPT_TYPE_BOOL) {
        av_bprintf(&bp, "0 or 1");
    } else if (o->unit) {
        av_bprintf(&bp, "one of ");
        while ((c = av_opt_next(ctx->priv, c)))
            if (c->type == AV_OPT_TYPE_CONST && c->unit &&
                !strcmp(c->unit, o->unit)) {
                av_bprintf(&bp, "%s%s", sep, c->name);
                sep = ", ";
            }
    } else {
        av_bprintf(&bp, "a number from %g to %g", o->min, o->max);
    }
}

/* the reason of a refusal to the reply of a command, as to the log */
static void reply(char *res, int res_len, const char *why)
{
    if (res && res_len > 0 && *why)
        av_strlcpy(res, why, res_len);
}

int ff_polaroverture_render_command(AVFilterContext *ctx, PORender *r,
                                    const char *own, const char *cmd,
                                    const char *args, char *res, int res_len,
                                    int flags)
{
    static const char *const commands[] = {
        "curve", "x0", "y0", "reach", "softness", "easing", "invert", "spin"
    };
    char *previous = NULL, why[512] = "";
    int ret, i;

    for (i = 0; i < FF_ARRAY_ELEMS(commands) && strcmp(cmd, commands[i]); i++)
        ;
    if (i == FF_ARRAY_ELEMS(commands)) {
        snprintf(why, sizeof(why), "%s; the commands are %s"
                 PO_RENDER_COMMANDS, av_opt_find(ctx->priv, cmd, NULL, 0, 0) ?
                 "this option cannot change at run time" : "no such command",
                 own);
        av_log(ctx, AV_LOG_ERROR, "Command '%s %.*s%s' refused: %s\n", cmd,
               PO_SHOWN(args ? args : ""), why);
        reply(res, res_len, why);
        return AVERROR(ENOSYS);
    }
    if ((ret = av_opt_get(ctx->priv, cmd, 0, (uint8_t **)&previous)) < 0)
        return ret;
    ret = ff_filter_process_command(ctx, cmd, args, res, res_len, flags);
    if (ret < 0 && ret != AVERROR(ENOMEM))
        describe_option(ctx, cmd, why, sizeof(why));
    else if (ret >= 0 && changes_geometry(cmd) &&
             (ret = check_geometry(ctx, r, cmd, why, sizeof(why))) < 0)
        av_opt_set(ctx->priv, cmd, previous, 0);
    av_free(previous);
    if (ret < 0) {
        av_log(ctx, AV_LOG_ERROR,
               "Command '%s %.*s%s' refused (%s); the previous value is kept\n",
               cmd, PO_SHOWN(args ? args : ""), av_err2str(ret));
        reply(res, res_len, why);
    }
    return ret;
}
