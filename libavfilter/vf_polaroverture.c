/*
 * polaroverture: the translational overture transition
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
 * Transition from the main input to the second one, B growing out of a point
 * along a polar curve r = p * R * |f(theta)| (M. Nuruzzaman, "Translational
 * Overture Effect through Polar Equations in Two-Dimensional Digital
 * Animations"). The per-sample switching thresholds are computed once per
 * configuration; each frame only turns the progress p into a weight table.
 */

#include <math.h>
#include <string.h>

#include "libavutil/avassert.h"
#include "libavutil/avconfig.h"
#include "libavutil/common.h"
#include "libavutil/eval.h"
#include "libavutil/imgutils.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavutil/opt.h"
#include "libavutil/pixdesc.h"

#include "avfilter.h"
#include "filters.h"
#include "formats.h"
#include "video.h"

#include "polaroverture.h"
#include "polaroverture_compat.h"
#include "polaroverture_mask.h"
#include "vf_polaroverture_init.h"

enum Phase {
    PHASE_BEFORE,       ///< main passes through until the transition starts
    PHASE_TRANSITION,   ///< blended frames
    PHASE_AFTER,        ///< the second input passes through
};

enum Easing     { EASING_LINEAR, EASING_IN, EASING_OUT, EASING_INOUT };
enum Transition { TRANSITION_POLAR, TRANSITION_FADE };
enum Align      { ALIGN_START, ALIGN_PTS };

/* a gap in an input's timestamps beyond both of these is a jump */
#define JUMP_MIN_SECONDS 1
#define JUMP_MIN_FRAMES  10
/* the second input's queue in align=start beyond this is warned about */
#define QUEUE_WARN_SECONDS 5

/* offset=-1: wait for the start command */
#define OFFSET_WAIT (-AV_TIME_BASE)

typedef struct PolarOvertureContext {
    const AVClass *class;

    char *curve_str;
    char *x0_str, *y0_str;
    int64_t duration;           ///< microseconds
    int64_t offset;             ///< microseconds; negative: wait for "start"
    double reach;
    int timing;                 ///< enum POTiming
    double softness;
    int easing;                 ///< enum Easing
    int invert;
    int angle;                  ///< enum POAngle
    double spin;
    int transition;             ///< enum Transition
    int align;                  ///< enum Align

    AVExpr *curve;
    PolarOvertureDSPContext dsp;
    POMaskDSPContext mask_dsp;

    int nb_planes;
    int bytes_per_sample;
    int plane_mask[4];          ///< index into masks[] of each plane
    int nb_masks;
    POMask masks[2];            ///< full resolution, subsampled chroma
    /* scratch of the mask builds, kept so that a command does not map
     * fresh memory */
    POCurve *curve_tab;
    POCurve *curve_next;        ///< where a new curve is sampled
    int curve_tab_valid;        ///< curve_tab holds the curve in use
    int curve_tab_theta;        ///< and its theta table
    int has_direction;          ///< the curve is positive somewhere
    uint32_t *area_scratch;     ///< PO_NB_CODES counts per slice
    int area_jobs;
    POSpinMap spin_map;         ///< a turning curve's reveal times
    /**
     * Area timing: the codes are the ranks. Until a soft edge needs them,
     * the codes stay as built and area_scratch[] holds each code's rank:
     * a hard edge is the same cut on either (the rank is monotonic).
     */
    int codes_ranked;
    /* commands since the last frame: new masks are needed (and the curve
     * must be sampled again) */
    int masks_stale, curve_changed;
    char *built[5];             ///< the geometry options the masks are of
    PORamp ramp;                ///< per frame: the soft edge
    int32_t *tile_weight[2];    ///< per frame: uniform weight of a tile, or -1
    int *tile_run_end[2];       ///< per frame: the next tile of another weight
    int hard;                   ///< per frame: a hard switch at hard_cut
    unsigned hard_cut;          ///< codes below it show B (A if hard_swap)
    int hard_swap;

    /* timeline, all in the output time base */
    enum Phase phase;
    AVRational progress_step;   ///< p per tick
    int start_requested;        ///< "start" command: begin at the next frame
    int64_t start_pts;          ///< transition start, or AV_NOPTS_VALUE
    int64_t duration_pts;
    int64_t offset_pts;
    int64_t pass_from;          ///< second frames from this relative time pass
    int64_t second_first_pts;
    AVFrame *main_pending;      ///< main frame waiting for its output
    AVFrame *main_last;         ///< last main frame, held if main ends early
    AVFrame *second_cur;        ///< second frame paired with the current time
    int main_eof, second_eof;
    int64_t main_eof_pts;
    int64_t second_eof_pts;
    int64_t last_out_pts;
    int props_checked;

    /* per input: timestamps as taken (output time base, moved on after a
     * backward jump) and the shift that moves them on */
    int64_t last_in_pts[2];
    int64_t last_in_duration[2];
    int64_t in_shift[2];
    int queue_warned;
} PolarOvertureContext;

#define OFFSET(x) offsetof(PolarOvertureContext, x)
#define FLAGS (AV_OPT_FLAG_FILTERING_PARAM | AV_OPT_FLAG_VIDEO_PARAM)
#define TFLAGS (FLAGS | AV_OPT_FLAG_RUNTIME_PARAM)

static const AVOption polaroverture_options[] = {
    { "curve", "polar curve f(theta): an expression in theta, W, H, or a "
               "preset: cos=cos(theta) sin2=sin(2*theta) cos2=cos(2*theta) "
               "cossin=cos(theta)+sin(theta) cosec3=0.25/sin(3*theta) "
               "circle=1 cardioid=1+cos(theta) rose3=cos(3*theta) "
               "rose4=cos(2*theta) lemniscate=sqrt(max(cos(2*theta),0))",
      OFFSET(curve_str), AV_OPT_TYPE_STRING, { .str = "cos" }, 0, 0, TFLAGS },
    { "x0", "start point column, expression in W, H (may lie outside the "
            "frame)",
      OFFSET(x0_str), AV_OPT_TYPE_STRING, { .str = "(W-1)/2" }, 0, 0, TFLAGS },
    { "y0", "start point row, expression in W, H (may lie outside the frame)",
      OFFSET(y0_str), AV_OPT_TYPE_STRING, { .str = "(H-1)/2" }, 0, 0, TFLAGS },
    { "duration", "length of the transition (> 0)",
      OFFSET(duration), AV_OPT_TYPE_DURATION, { .i64 = 1000000 }, 1,
      INT64_MAX / 2, FLAGS },
    { "offset", "start of the transition after the main input's first frame; "
                "-1: wait for the start command",
      OFFSET(offset), AV_OPT_TYPE_DURATION, { .i64 = 0 }, -1000000,
      INT64_MAX / 2, FLAGS },
    { "reach", "curve scale: R = reach * max(W, H)",
      OFFSET(reach), AV_OPT_TYPE_DOUBLE, { .dbl = 1 }, 1e-6, 1e6, TFLAGS },
    PO_TIMING_OPTION(OFFSET(timing), FLAGS),
    { "softness", "edge width as a fraction of the transition, 0 for a hard "
                  "edge",
      OFFSET(softness), AV_OPT_TYPE_DOUBLE, { .dbl = 0 }, 0, 1, TFLAGS },
    { "easing", "curve applied to p",
      OFFSET(easing), AV_OPT_TYPE_INT, { .i64 = EASING_LINEAR }, 0,
      EASING_INOUT, TFLAGS, .unit = "easing" },
        { "linear", "p unchanged",
          0, AV_OPT_TYPE_CONST, { .i64 = EASING_LINEAR }, 0, 0, TFLAGS,
          .unit = "easing" },
        { "in", "p^3",
          0, AV_OPT_TYPE_CONST, { .i64 = EASING_IN }, 0, 0, TFLAGS,
          .unit = "easing" },
        { "out", "1-(1-p)^3",
          0, AV_OPT_TYPE_CONST, { .i64 = EASING_OUT }, 0, 0, TFLAGS,
          .unit = "easing" },
        { "inout", "cubic in, then out",
          0, AV_OPT_TYPE_CONST, { .i64 = EASING_INOUT }, 0, 0, TFLAGS,
          .unit = "easing" },
    { "invert", "closing wipe: weight 1 - w(1 - p), the main input shrinking "
                "into the curve",
      OFFSET(invert), AV_OPT_TYPE_BOOL, { .i64 = 0 }, 0, 1, TFLAGS },
    PO_ANGLE_OPTION(OFFSET(angle), FLAGS),
    { "spin", "rotational overture: radians the curve turns over the "
              "transition",
      OFFSET(spin), AV_OPT_TYPE_DOUBLE, { .dbl = 0 }, -1000, 1000, TFLAGS },
    { "transition", "what is revealed",
      OFFSET(transition), AV_OPT_TYPE_INT, { .i64 = TRANSITION_POLAR }, 0,
      TRANSITION_FADE, FLAGS, .unit = "transition" },
        { "polar", "B grows along the curve",
          0, AV_OPT_TYPE_CONST, { .i64 = TRANSITION_POLAR }, 0, 0, FLAGS,
          .unit = "transition" },
        { "fade", "the paper's linear fade of every sample",
          0, AV_OPT_TYPE_CONST, { .i64 = TRANSITION_FADE }, 0, 0, FLAGS,
          .unit = "transition" },
    { "align", "how the second input's frames are timed",
      OFFSET(align), AV_OPT_TYPE_INT, { .i64 = ALIGN_START }, 0, ALIGN_PTS,
      FLAGS, .unit = "align" },
        { "start", "the second input starts at the transition, as in xfade "
                   "(files)",
          0, AV_OPT_TYPE_CONST, { .i64 = ALIGN_START }, 0, 0, FLAGS,
          .unit = "align" },
        { "pts", "paired with the main input by timestamp, earlier frames "
                 "dropped (live feeds)",
          0, AV_OPT_TYPE_CONST, { .i64 = ALIGN_PTS }, 0, 0, FLAGS,
          .unit = "align" },
    { NULL }
};

AVFILTER_DEFINE_CLASS(polaroverture);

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

static int query_formats(const AVFilterContext *ctx,
                         AVFilterFormatsConfig **cfg_in,
                         AVFilterFormatsConfig **cfg_out)
{
    AVFilterFormats *formats = NULL;
    const AVPixFmtDescriptor *desc = NULL;
    int ret;

    while ((desc = av_pix_fmt_desc_next(desc))) {
        if (!is_supported_format(desc))
            continue;
        if ((ret = ff_add_format(&formats, av_pix_fmt_desc_get_id(desc))) < 0)
            return ret;
    }
    return ff_set_common_formats2(ctx, cfg_in, cfg_out, formats);
}
PO_QUERY_FORMATS_CTX(query_formats)

static av_cold int init(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    if (s->offset < 0 && s->offset != OFFSET_WAIT) {
        av_log(ctx, AV_LOG_ERROR, "Invalid offset %g s: it must be >= 0, or "
               "-1 to wait for the start command\n",
               s->offset / (double)AV_TIME_BASE);
        return AVERROR(EINVAL);
    }
    s->start_pts = AV_NOPTS_VALUE;
    s->second_first_pts = AV_NOPTS_VALUE;
    s->last_out_pts = AV_NOPTS_VALUE;
    for (int i = 0; i < 2; i++)
        s->last_in_pts[i] = AV_NOPTS_VALUE;

    return ff_polaroverture_curve_parse(&s->curve, s->curve_str, ctx);
}

static void free_masks(POMask *masks)
{
    for (int i = 0; i < 2; i++)
        ff_polaroverture_mask_free(&masks[i]);
}

static av_cold void uninit(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    av_expr_free(s->curve);
    s->curve = NULL;
    free_masks(s->masks);
    av_freep(&s->curve_tab);
    av_freep(&s->curve_next);
    av_freep(&s->area_scratch);
    ff_polaroverture_spin_free(&s->spin_map);
    for (int i = 0; i < FF_ARRAY_ELEMS(s->tile_weight); i++) {
        av_freep(&s->tile_weight[i]);
        av_freep(&s->tile_run_end[i]);
    }
    av_frame_free(&s->main_pending);
    av_frame_free(&s->main_last);
    av_frame_free(&s->second_cur);
    for (int i = 0; i < FF_ARRAY_ELEMS(s->built); i++)
        av_freep(&s->built[i]);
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

static int area_apply_slice(AVFilterContext *ctx, void *arg, int jobnr,
                            int nb_jobs)
{
    PolarOvertureContext *s = ctx->priv;
    POMask *m = arg;

    ff_polaroverture_area_apply(m, s->area_scratch,
                                ff_slice_pos(m->tiles_y, jobnr, nb_jobs),
                                ff_slice_pos(m->tiles_y, jobnr + 1, nb_jobs));
    return 0;
}

/**
 * Area timing: the ranks of the codes in area_scratch[], from the counts
 * of the jobs slices that built the masks (integer sums: the ranks do not
 * depend on threads).
 */
static void area_ranks(PolarOvertureContext *s, int jobs)
{
    uint32_t *count = s->area_scratch;

    for (int j = 1; j < jobs; j++)
        for (int c = 0; c < PO_NB_CODES; c++)
            count[c] += count[(size_t)j * PO_NB_CODES + c];
    ff_polaroverture_area_ranks(count, (size_t)s->masks[0].width *
                                       s->masks[0].height);
}

/**
 * Replace the codes by their ranks for a soft edge, whose ramp is linear
 * in the rank; a hard edge does without this pass (half the cost of a
 * 2160p build beyond the masks themselves).
 */
static void rank_codes(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    if (s->timing != PO_TIMING_AREA || s->codes_ranked || s->softness <= 0)
        return;
    for (int i = 0; i < s->nb_masks; i++)
        ff_filter_execute(ctx, area_apply_slice, &s->masks[i], NULL,
                          FFMIN(s->area_jobs, s->masks[i].tiles_y));
    s->codes_ranked = 1;
}

/** The cut in the codes as they are for a cut in the ranks. */
static unsigned unranked_cut(const PolarOvertureContext *s, unsigned cut)
{
    unsigned lo = 0, hi = PO_NB_CODES;

    if (s->timing != PO_TIMING_AREA || s->codes_ranked)
        return cut;
    /* the first code whose rank is not below the cut */
    while (lo < hi) {
        unsigned mid = lo + (hi - lo) / 2;
        if (s->area_scratch[mid] < cut)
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
static int build_masks(AVFilterContext *ctx, AVExpr *curve, int new_curve)
{
    PolarOvertureContext *s = ctx->priv;
    POMask *masks = s->masks;
    AVFilterLink *outlink = ctx->outputs[0];
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(outlink->format);
    int w = outlink->w, h = outlink->h;
    const int threads = ff_filter_get_nb_threads(ctx);
    const int nb_jobs = build_jobs(ctx);
    POPolarParams pp = {
        .radius     = s->reach * FFMAX(w, h),
        .half_angle = s->angle == PO_ANGLE_HALF,
    };
    POMask fresh[2] = { { 0 } };
    POSpinMap *spin = &s->spin_map;
    MaskJob job;
    int mask_jobs;
    enum POCodeMap codes = s->timing == PO_TIMING_AREA ? PO_CODES_SPREAD
                                                       : PO_CODES_LINEAR;
    int ret;

    ret = ff_polaroverture_eval_center(ctx, "x0", s->x0_str, w, h, &pp.x0);
    if (ret < 0)
        return ret;
    ret = ff_polaroverture_eval_center(ctx, "y0", s->y0_str, w, h, &pp.y0);
    if (ret < 0)
        return ret;

    if (!s->curve_tab) {
        s->curve_tab = av_malloc(sizeof(*s->curve_tab));
        if (!s->curve_tab)
            return AVERROR(ENOMEM);
    }
    if (new_curve && s->curve_tab_valid && !s->curve_next) {
        s->curve_next = av_malloc(sizeof(*s->curve_next));
        if (!s->curve_next)
            return AVERROR(ENOMEM);
    }
    /* area timing's counts: a slice per thread, as each slice's counts are
     * summed after the build */
    if (s->timing == PO_TIMING_AREA && !s->area_scratch) {
        s->area_scratch = av_malloc_array((size_t)threads * PO_NB_CODES,
                                          sizeof(*s->area_scratch));
        if (!s->area_scratch)
            return AVERROR(ENOMEM);
        s->area_jobs = threads;
    }
    /* the sampled curve is kept for the commands that move it */
    if (new_curve || !s->curve_tab_valid || (s->spin && !s->curve_tab_theta)) {
        /* a new curve goes to a table of its own: one that is too slow to
         * sample leaves the one in use as it was */
        POCurve *tab = new_curve && s->curve_tab_valid ? s->curve_next
                                                        : s->curve_tab;
        ret = ff_polaroverture_curve_sample(tab, curve, w, h, !!s->spin, ctx);
        if (ret < 0)
            return ret;
        if (tab != s->curve_tab)
            FFSWAP(POCurve *, s->curve_tab, s->curve_next);
        /* until the masks are built from it, it is not the curve in use */
        s->curve_tab_valid = 0;
        s->curve_tab_theta = !!s->spin;
        s->has_direction = curve_has_direction(s->curve_tab);
        if (!s->has_direction)
            av_log(ctx, AV_LOG_WARNING, "The curve is zero or undefined in "
                   "every direction: nothing switches before the transition "
                   "ends, which is a cut\n");
    }
    if (s->spin) {
        /* the farthest sample, chroma included, is within a pixel of the
         * frame */
        double far = 0;
        SpinJob job = { spin, s->curve_tab, &s->mask_dsp, s->spin };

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
    for (int i = 0; i < s->nb_masks; i++) {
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

    job.nb_masks = s->nb_masks;
    job.masks    = masks;
    job.curve    = s->curve_tab;
    job.dsp      = &s->mask_dsp;
    job.codes    = codes;
    job.area_count = s->timing == PO_TIMING_AREA ? s->area_scratch : NULL;
    for (int i = 0; i < s->nb_masks; i++) {
        if (fresh[i].codes) {
            ff_polaroverture_mask_free(&masks[i]);
            masks[i] = fresh[i];
        }
        job.pp[i] = pp;
        job.pp[i].log2_sx = i ? desc->log2_chroma_w : 0;
        job.pp[i].log2_sy = i ? desc->log2_chroma_h : 0;
    }
    mask_jobs = FFMIN(masks[s->nb_masks - 1].tiles_y, nb_jobs);
    if (job.area_count) /* area_scratch holds area_jobs slices' counts */
        mask_jobs = FFMIN(mask_jobs, s->area_jobs);
    ff_filter_execute(ctx, mask_slice, &job, NULL, mask_jobs);
    s->codes_ranked = 0;
    s->curve_tab_valid = 1;
    if (s->has_direction && s->transition == TRANSITION_POLAR &&
        !switches_early(masks))
        av_log(ctx, AV_LOG_WARNING, "Nothing switches before the transition "
               "ends, which is a cut: the start point (x0 %g, y0 %g) is too "
               "far from the frame for reach %g\n", pp.x0, pp.y0, s->reach);
    if (s->timing == PO_TIMING_AREA) {
        area_ranks(s, mask_jobs);
        rank_codes(ctx);
    }
    av_log(ctx, AV_LOG_DEBUG, "Masks built: curve '%s', center (%g, %g), "
           "reach %g, spin %g\n", s->curve_str, pp.x0, pp.y0, s->reach,
           s->spin);
    return 0;
}

/**
 * The options whose change needs new masks; the others only move the edge,
 * which every frame sets up anyway.
 */
static const char *const geometry_options[] = {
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
static int save_built(PolarOvertureContext *s)
{
    for (int i = 0; i < FF_ARRAY_ELEMS(geometry_options); i++) {
        char *value = NULL;
        int ret = av_opt_get(s, geometry_options[i], 0, (uint8_t **)&value);
        if (ret < 0)
            return ret;
        av_free(s->built[i]);
        s->built[i] = value;
    }
    return 0;
}

/** Go back to the geometry the masks were built with. */
static int restore_built(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVExpr *curve = NULL;
    int ret;

    for (int i = 0; i < FF_ARRAY_ELEMS(geometry_options); i++)
        if ((ret = av_opt_set(s, geometry_options[i], s->built[i], 0)) < 0)
            return ret;
    if ((ret = ff_polaroverture_curve_parse(&curve, s->curve_str, ctx)) < 0)
        return ret;
    FFSWAP(AVExpr *, s->curve, curve);
    av_expr_free(curve);
    return 0;
}

/**
 * Build the masks for the geometry commands received since the last frame,
 * once however many they were. A shape that cannot be built (a curve too
 * slow to sample) is undone: the stream goes on with the masks it had.
 */
static int apply_commands(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    int ret;

    if (s->masks_stale) {
        ret = build_masks(ctx, s->curve, s->curve_changed);
        s->masks_stale = s->curve_changed = 0;
        if (ret == AVERROR(ENOMEM))
            return ret;
        if (ret < 0) {
            av_log(ctx, AV_LOG_ERROR, "The shape the commands asked for "
                   "cannot be built (%s); the previous one is kept\n",
                   av_err2str(ret));
            ret = restore_built(ctx);
        } else {
            ret = save_built(s);
        }
        if (ret < 0)
            return ret;
    }
    /* a soft edge from now on: area timing's codes become the ranks */
    rank_codes(ctx);
    return 0;
}

/* MPEG-4 Part 2 takes time base denominators up to 65535, the strictest
 * limit of the common encoders; the output's stays within it when the
 * inputs' differ. 1/60000 holds 24, 25, 30, 50 and 60 fps and 29.97 exactly,
 * any other timestamp within 8 us. */
#define TB_MAX_DEN      65535
#define TB_FALLBACK_DEN 60000

/**
 * The inputs' time base if they share it; else the finest in which both
 * inputs' timestamps are exact, if encoders take it; else the main input's
 * if the second input's frames stay apart in it; else 1/60000.
 */
static AVRational output_time_base(AVFilterContext *ctx)
{
    AVRational main_tb = ctx->inputs[0]->time_base,
               second_tb = ctx->inputs[1]->time_base;
    AVRational second_rate = ff_filter_link(ctx->inputs[1])->frame_rate;
    AVRational tb;

    if (!av_cmp_q(main_tb, second_tb))
        return main_tb;
    tb = av_gcd_q(main_tb, second_tb, TB_MAX_DEN, (AVRational){ 0, 1 });
    if (tb.num)
        return tb;
    if (main_tb.den <= TB_MAX_DEN && second_rate.num > 0 &&
        second_rate.den > 0 && av_cmp_q(av_inv_q(second_rate), main_tb) >= 0)
        return main_tb;
    return (AVRational){ 1, TB_FALLBACK_DEN };
}

/**
 * The inputs' frame rate; if they differ, the faster one, on whose grid the
 * frames of both stay apart (encoders take 1 / rate as their time base).
 */
static AVRational output_frame_rate(AVRational main_rate,
                                    AVRational second_rate)
{
    if (!av_cmp_q(main_rate, second_rate))
        return main_rate;
    if (main_rate.num <= 0 || main_rate.den <= 0 || second_rate.num <= 0 ||
        second_rate.den <= 0)
        return (AVRational){ 0, 1 };
    return av_cmp_q(main_rate, second_rate) > 0 ? main_rate : second_rate;
}

/* Largest timestamp distance used: sums of a few of them stay in int64_t. */
#define MAX_TICKS (INT64_MAX / 8)

/** A duration option in output ticks; an error if they cannot hold it. */
static int to_ticks(AVFilterContext *ctx, const char *option, int64_t us,
                    int64_t *ticks)
{
    AVRational tb = ctx->outputs[0]->time_base;

    *ticks = av_rescale_q(us, AV_TIME_BASE_Q, tb);
    if (*ticks < 0 || *ticks > MAX_TICKS) {
        av_log(ctx, AV_LOG_ERROR, "Invalid %s %g s: in the output time base "
               "%d/%d it must be at most %g s\n", option,
               us / (double)AV_TIME_BASE, tb.num, tb.den,
               (double)MAX_TICKS * tb.num / tb.den);
        return AVERROR(EINVAL);
    }
    return 0;
}

static int config_output(AVFilterLink *outlink)
{
    AVFilterContext *ctx = outlink->src;
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *mainlink = ctx->inputs[0];
    AVFilterLink *secondlink = ctx->inputs[1];
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(mainlink->format);
    AVRational main_rate = ff_filter_link(mainlink)->frame_rate;
    AVRational second_rate = ff_filter_link(secondlink)->frame_rate;
    AVRational duration_q;
    int simd, ret;

    if (mainlink->w != secondlink->w || mainlink->h != secondlink->h) {
        av_log(ctx, AV_LOG_ERROR, "The main input is %dx%d but the second "
               "input is %dx%d: both must have the same size (insert a scale "
               "filter)\n", mainlink->w, mainlink->h, secondlink->w,
               secondlink->h);
        return AVERROR(EINVAL);
    }

    outlink->w = mainlink->w;
    outlink->h = mainlink->h;
    outlink->time_base = output_time_base(ctx);
    outlink->sample_aspect_ratio = mainlink->sample_aspect_ratio;
    ff_filter_link(outlink)->frame_rate =
        output_frame_rate(main_rate, second_rate);

    s->nb_planes = av_pix_fmt_count_planes(outlink->format);
    s->bytes_per_sample = desc->comp[0].depth > 8 ? 2 : 1;
    s->nb_masks =
        1 + ((desc->log2_chroma_w || desc->log2_chroma_h) && s->nb_planes > 2);
    for (int p = 0; p < s->nb_planes; p++)
        s->plane_mask[p] = s->nb_masks > 1 && (p == 1 || p == 2);
    ff_polaroverture_dsp_init(&s->dsp, desc->comp[0].depth);
    ff_polaroverture_mask_dsp_init(&s->mask_dsp);

    free_masks(s->masks);
    if ((ret = build_masks(ctx, s->curve, 1)) < 0 || (ret = save_built(s)) < 0)
        return ret;
    s->masks_stale = s->curve_changed = 0;
    for (int i = 0; i < s->nb_masks; i++) {
        size_t tiles = (size_t)s->masks[i].tiles_x * s->masks[i].tiles_y;

        av_freep(&s->tile_weight[i]);
        av_freep(&s->tile_run_end[i]);
        s->tile_weight[i]  = av_malloc_array(tiles, sizeof(*s->tile_weight[i]));
        s->tile_run_end[i] = av_malloc_array(tiles,
                                             sizeof(*s->tile_run_end[i]));
        if (!s->tile_weight[i] || !s->tile_run_end[i])
            return AVERROR(ENOMEM);
    }

    /* p advances by time_base / duration per tick; kept as a fraction so
     * that p = k / n is exact, as the paper's frames need */
    av_reduce(&duration_q.num, &duration_q.den, s->duration, AV_TIME_BASE,
              INT_MAX);
    s->progress_step = av_div_q(outlink->time_base, duration_q);
    if ((ret = to_ticks(ctx, "duration", s->duration, &s->duration_pts)) < 0 ||
        (ret = to_ticks(ctx, "offset", FFMAX(s->offset, 0),
                        &s->offset_pts)) < 0)
        return ret;
    s->pass_from = s->duration_pts;

    simd = s->dsp.select_codes != select_codes_8_c &&
           s->dsp.select_codes != select_codes_16_c;
    av_log(ctx, AV_LOG_VERBOSE, "%dx%d %s, time base %d/%d, %s kernels, "
           "%d slice threads\n", outlink->w, outlink->h,
           av_get_pix_fmt_name(outlink->format), outlink->time_base.num,
           outlink->time_base.den, simd ? "SIMD" : "C",
           ff_filter_get_nb_threads(ctx));
    return 0;
}

static double ease(int easing, double p)
{
    switch (easing) {
    case EASING_IN:    return p * p * p;
    case EASING_OUT:   return 1 - (1 - p) * (1 - p) * (1 - p);
    case EASING_INOUT: return p < 0.5 ? 4 * p * p * p
                                      : 1 - 4 * (1 - p) * (1 - p) * (1 - p);
    default:           return p;
    }
}

/** Classify tiles by their extreme codes under a hard cut. */
static void classify_hard(PolarOvertureContext *s)
{
    const int32_t below = s->hard_swap ? 0 : PO_WEIGHT_ONE;

    for (int i = 0; i < s->nb_masks; i++) {
        const POMask *m = &s->masks[i];
        for (int k = 0; k < m->tiles_x * m->tiles_y; k++)
            s->tile_weight[i][k] =
                m->tile_max[k] <  s->hard_cut ? below :
                m->tile_min[k] >= s->hard_cut ? PO_WEIGHT_ONE - below : -1;
    }
}

/** Set up the soft edge at eased progress q and classify the tiles. */
static void set_soft(PolarOvertureContext *s, double q)
{
    PORamp *r = &s->ramp;

    ff_polaroverture_ramp_init(r, lrint(q * (1 + s->softness) * PO_CODE_ONE),
                               av_clip(lrint(s->softness * PO_CODE_ONE), 1,
                                       PO_CODE_NEVER),
                               s->invert);

    /* uniform tiles lie wholly on a plateau of the ramp: at or past its
     * end (weight 0) or before its start (full weight) */
    for (int i = 0; i < s->nb_masks; i++) {
        const POMask *m = &s->masks[i];
        const int32_t none = r->invert ? PO_WEIGHT_ONE : 0;
        for (int k = 0; k < m->tiles_x * m->tiles_y; k++)
            s->tile_weight[i][k] =
                m->tile_min[k] >= r->k              ? none :
                m->tile_max[k] <= r->k - (int)r->d ? PO_WEIGHT_ONE - none : -1;
    }
}

/** Set up the edge and the tile classes for time t of the transition. */
static void set_edge(PolarOvertureContext *s, int64_t t)
{
    double p = (double)t * s->progress_step.num / s->progress_step.den;

    s->hard = 1;
    s->hard_swap = 0;
    if (t <= 0 || t >= s->duration_pts) {
        /* the paper's first and last frames: all A, all B */
        s->hard_cut = t <= 0 ? 0 : PO_NB_CODES;
    } else if (s->transition == TRANSITION_FADE) {
        int w = lrint(ease(s->easing, p) * PO_WEIGHT_ONE);
        for (int i = 0; i < s->nb_masks; i++)
            for (int k = 0; k < s->masks[i].tiles_x * s->masks[i].tiles_y; k++)
                s->tile_weight[i][k] = w;
        s->hard = 0;
        return;
    } else if (s->softness <= 0) {
        /* B where T <= q, i.e. code < floor(q * PO_CODE_ONE) + 1; inverted,
         * A there. Without easing q = p (or 1 - p) is taken exactly from the
         * timestamps, so that p = k / n switches exactly at T = k / n. */
        int64_t num = (int64_t)s->progress_step.num * PO_CODE_ONE;
        int64_t code;

        if (s->easing != EASING_LINEAR)
            code = floor(ease(s->easing, s->invert ? 1 - p : p) * PO_CODE_ONE);
        else if (s->invert)
            code = PO_CODE_ONE -
                   av_rescale_rnd(t, num, s->progress_step.den, AV_ROUND_UP);
        else
            code = av_rescale_rnd(t, num, s->progress_step.den, AV_ROUND_DOWN);
        s->hard_cut  = av_clip64(code + 1, 0, PO_NB_CODES);
        s->hard_swap = s->invert;
    } else {
        set_soft(s, ease(s->easing, s->invert ? 1 - p : p));
        s->hard = 0;
        return;
    }
    s->hard_cut = unranked_cut(s, s->hard_cut);
    classify_hard(s);
}

/*
 * The runs of tiles of one weight in each tile row, once a frame: finding
 * them row by row took a quarter of a 1080p hard-edge frame.
 */
static void find_tile_runs(PolarOvertureContext *s)
{
    for (int i = 0; i < s->nb_masks; i++) {
        const POMask *m = &s->masks[i];

        for (int ty = 0; ty < m->tiles_y; ty++) {
            const int32_t *w = s->tile_weight[i] + (size_t)ty * m->tiles_x;
            int *end = s->tile_run_end[i] + (size_t)ty * m->tiles_x;

            end[m->tiles_x - 1] = m->tiles_x;
            for (int tx = m->tiles_x - 2; tx >= 0; tx--)
                end[tx] = w[tx + 1] == w[tx] ? end[tx + 1] : tx + 1;
        }
    }
}

static void set_progress(PolarOvertureContext *s, int64_t t)
{
    set_edge(s, t);
    find_tile_runs(s);
}

typedef struct ThreadData {
    AVFrame *out;
    const AVFrame *a, *b;
} ThreadData;

static int blend_slice(AVFilterContext *ctx, void *arg, int jobnr, int nb_jobs)
{
    PolarOvertureContext *s = ctx->priv;
    const ThreadData *td = arg;
    const int bps = s->bytes_per_sample;

    for (int p = 0; p < s->nb_planes; p++) {
        const POMask *m = &s->masks[s->plane_mask[p]];
        const int32_t *tile_weight = s->tile_weight[s->plane_mask[p]];
        const int *tile_run_end = s->tile_run_end[s->plane_mask[p]];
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
                else if (w < 0 && s->hard)
                    s->dsp.select_codes(dst + x0 * bps,
                                        (s->hard_swap ? b : a) + x0 * bps,
                                        (s->hard_swap ? a : b) + x0 * bps,
                                        codes + x0, s->hard_cut, n);
                else if (w < 0)
                    s->dsp.blend_ramp(dst + x0 * bps, a + x0 * bps,
                                      b + x0 * bps, codes + x0, &s->ramp, n);
                else
                    s->dsp.blend_uniform(dst + x0 * bps, a + x0 * bps,
                                         b + x0 * bps, w, n);
                tx = end;
            }
        }
    }
    return 0;
}

/** A timestamp of input 'in' in the output time base. */
static int64_t to_out(AVFilterContext *ctx, int in, int64_t ts)
{
    return av_rescale_q(ts, ctx->inputs[in]->time_base,
                        ctx->outputs[0]->time_base);
}

static double seconds(AVFilterContext *ctx, int64_t ts)
{
    return ts * av_q2d(ctx->outputs[0]->time_base);
}

/** The time from one frame of input 'in' to the next, in output ticks. */
static int64_t frame_step(AVFilterContext *ctx, int in)
{
    PolarOvertureContext *s = ctx->priv;
    AVRational rate = ff_filter_link(ctx->inputs[in])->frame_rate;

    if (s->last_in_duration[in] > 0)
        return s->last_in_duration[in];
    if (rate.num > 0 && rate.den > 0)
        return FFMAX(1, av_rescale_q(1, av_inv_q(rate),
                                     ctx->outputs[0]->time_base));
    return 1;
}

/**
 * Timestamp discontinuities of input 'in'. A frame that goes back (or
 * repeats a timestamp) is moved, with all that follow, to come one frame
 * after the previous one: the output's timestamps must increase. A jump
 * forward keeps its timestamps, but on the main input it is not counted as
 * time of the timeline: the transition starts and advances as if the frames
 * had followed on, and does not turn into a cut.
 */
static void follow_on(AVFilterContext *ctx, int in, AVFrame *f)
{
    PolarOvertureContext *s = ctx->priv;
    const char *name = in ? "second" : "main";
    int64_t last = s->last_in_pts[in], step, gap;

    f->pts += s->in_shift[in];
    if (last == AV_NOPTS_VALUE) {
        /* ffmpeg starts inputs at 0; a filter graph that ffmpeg rebuilt
         * mid-stream starts later, and this instance knows nothing of the
         * timeline its predecessor ran */
        if (s->align == ALIGN_START && seconds(ctx, f->pts) >= JUMP_MIN_SECONDS)
            av_log(ctx, AV_LOG_WARNING, "The %s input starts at %.3f s. If "
                   "ffmpeg reconfigured the filter graph because an input "
                   "changed size or format, the transition's timeline starts "
                   "over here: keep the inputs constant with -reinit_filter 0 "
                   "and scale,format filters before this one\n", name,
                   seconds(ctx, f->pts));
    } else {
        step = frame_step(ctx, in);
        gap  = f->pts - last;
        if (gap <= 0) {
            av_log(ctx, AV_LOG_WARNING, "The %s input's timestamps go back by "
                   "%.3f s at %.3f s; its frames are moved on to follow the "
                   "previous one\n", name, seconds(ctx, step - gap),
                   seconds(ctx, last));
            s->in_shift[in] += last + step - f->pts;
            f->pts = last + step;
        } else if (gap > step * JUMP_MIN_FRAMES &&
                   seconds(ctx, gap) > JUMP_MIN_SECONDS) {
            av_log(ctx, AV_LOG_WARNING, "The %s input's timestamps jump "
                   "forward by %.3f s at %.3f s%s\n", name,
                   seconds(ctx, gap - step), seconds(ctx, last),
                   in || s->phase == PHASE_AFTER ? "" :
                   "; the jump does not count as time of the transition");
            if (!in && s->phase != PHASE_AFTER &&
                s->start_pts != AV_NOPTS_VALUE)
                s->start_pts += gap - step;
        }
    }
    s->last_in_pts[in] = f->pts;
    s->last_in_duration[in] = PO_DURATION(f);
}

/**
 * Check a frame just taken from input 'in' and move its timestamps to the
 * output time base.
 */
static int take_frame(AVFilterContext *ctx, int in, AVFrame *f)
{
    AVFilterLink *outlink = ctx->outputs[0];
    const char *name = in ? "second" : "main";
    int64_t in_pts;

    if (f->pts == AV_NOPTS_VALUE) {
        av_log(ctx, AV_LOG_ERROR,
               "The %s input has a frame without timestamp\n", name);
        return AVERROR(EINVAL);
    }
    if (f->width != outlink->w || f->height != outlink->h) {
        av_log(ctx, AV_LOG_ERROR, "The %s input changed size from %dx%d to "
               "%dx%d mid-stream; insert a scale filter to keep it constant\n",
               name, outlink->w, outlink->h, f->width, f->height);
        return AVERROR(EINVAL);
    }
    /* the masks and kernels are laid out for the configured format */
    if (f->format != outlink->format) {
        av_log(ctx, AV_LOG_ERROR, "The %s input changed pixel format from %s "
               "to %s mid-stream; convert it before this filter "
               "(scale,format=%s) to keep it constant\n",
               name, av_get_pix_fmt_name(outlink->format),
               av_get_pix_fmt_name(f->format),
               av_get_pix_fmt_name(outlink->format));
        return AVERROR(EINVAL);
    }
    in_pts = f->pts;
    f->pts = to_out(ctx, in, f->pts);
    PO_DURATION(f) = to_out(ctx, in, PO_DURATION(f));
    if (f->pts < -MAX_TICKS || f->pts > MAX_TICKS) {
        av_log(ctx, AV_LOG_ERROR, "The %s input has a timestamp "
               "(%"PRId64" in %d/%d) too large for the output time base\n",
               name, in_pts, ctx->inputs[in]->time_base.num,
               ctx->inputs[in]->time_base.den);
        return AVERROR(EINVAL);
    }
    follow_on(ctx, in, f);
    return 0;
}

static void check_props(AVFilterContext *ctx, const AVFrame *a,
                        const AVFrame *b)
{
    PolarOvertureContext *s = ctx->priv;

    if (s->props_checked)
        return;
    s->props_checked = 1;
    if (a->color_range != b->color_range || a->colorspace != b->colorspace ||
        av_cmp_q(a->sample_aspect_ratio, b->sample_aspect_ratio))
        av_log(ctx, AV_LOG_WARNING, "The inputs differ in color range "
               "(%s/%s), color space (%s/%s) or sample aspect ratio "
               "(%d:%d/%d:%d); the output has the main input's\n",
               av_color_range_name(a->color_range),
               av_color_range_name(b->color_range),
               av_color_space_name(a->colorspace),
               av_color_space_name(b->colorspace),
               a->sample_aspect_ratio.num, a->sample_aspect_ratio.den,
               b->sample_aspect_ratio.num, b->sample_aspect_ratio.den);
}

/** Output a blend of a and b at time t of the transition, stamped pts. */
static int output_blend(AVFilterContext *ctx, const AVFrame *a,
                        const AVFrame *b, int64_t t, int64_t pts,
                        int64_t duration)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[0];
    ThreadData td;
    AVFrame *out;
    int ret;

    check_props(ctx, a, b);
    if ((ret = apply_commands(ctx)) < 0)
        return ret;
    out = ff_get_video_buffer(outlink, outlink->w, outlink->h);
    if (!out)
        return AVERROR(ENOMEM);
    if ((ret = av_frame_copy_props(out, a)) < 0) {
        av_frame_free(&out);
        return ret;
    }
    out->pts = pts;
    PO_DURATION(out) = duration;

    set_progress(s, t);
    td = (ThreadData){ .out = out, .a = a, .b = b };
    ff_filter_execute(ctx, blend_slice, &td, NULL,
                      FFMIN(outlink->h, ff_filter_get_nb_threads(ctx)));

    s->last_out_pts = pts;
    return ff_filter_frame(outlink, out);
}

/**
 * Time of a second-input frame on the transition's clock: since that input's
 * first frame (align=start), or since the transition's start (align=pts).
 */
static int64_t second_time(const PolarOvertureContext *s, int64_t pts)
{
    return pts - (s->align == ALIGN_PTS ? s->start_pts : s->second_first_pts);
}

/** Take the second input's status if it has ended. */
static void check_second_eof(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    int64_t pts;
    int status;

    if (!s->second_eof &&
        ff_inlink_acknowledge_status(ctx->inputs[1], &status, &pts)) {
        s->second_eof = 1;
        s->second_eof_pts = to_out(ctx, 1, pts) + s->in_shift[1];
    }
}

/** Consume the second input's next frame into second_cur. */
static int consume_second(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVFrame *frame;
    int ret = ff_inlink_consume_frame(ctx->inputs[1], &frame);

    if (ret <= 0)
        return ret;
    if ((ret = take_frame(ctx, 1, frame)) < 0) {
        av_frame_free(&frame);
        return ret;
    }
    if (s->second_first_pts == AV_NOPTS_VALUE)
        s->second_first_pts = frame->pts;
    av_frame_free(&s->second_cur);
    s->second_cur = frame;
    return 1;
}

/**
 * Make second_cur the last second frame at or before relative time t.
 * @return 1 when it is known, 0 when more input is needed (requested),
 *         AVERROR_EOF if the second input ended without any frame
 */
static int sync_second(AVFilterContext *ctx, int64_t t)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *secondlink = ctx->inputs[1];
    int ret;

    for (;;) {
        /* a first frame later than t is the earliest there will be */
        if (s->second_cur && second_time(s, s->second_cur->pts) >= t)
            return 1;
        if (ff_inlink_queued_frames(secondlink)) {
            const AVFrame *next = ff_inlink_peek_frame(secondlink, 0);
            if (s->second_cur && next->pts != AV_NOPTS_VALUE &&
                second_time(s, to_out(ctx, 1, next->pts) + s->in_shift[1]) > t)
                return 1;
            if ((ret = consume_second(ctx)) < 0)
                return ret;
            continue;
        }
        check_second_eof(ctx);
        if (s->second_eof)
            return s->second_cur ? 1 : AVERROR_EOF;
        ff_inlink_request_frame(secondlink);
        return 0;
    }
}

/** Next frame of the second input: 1 if taken, 0 if requested, AVERROR_EOF. */
static int next_second(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    int ret;

    if (!s->second_eof) {
        ret = consume_second(ctx);
        if (ret)
            return ret;
        check_second_eof(ctx);
    }
    if (s->second_eof)
        return AVERROR_EOF;
    ff_inlink_request_frame(ctx->inputs[1]);
    return 0;
}

/**
 * Before the transition, as main passes at time pts. align=pts: the second
 * input's frames up to then are dropped as they come, but for the latest,
 * which the transition's first frame may pair with; so memory stays bounded
 * however long the wait. align=start: the second input waits for the
 * transition; a queue that keeps growing is worth a warning.
 */
static int wait_second(AVFilterContext *ctx, int64_t pts)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *secondlink = ctx->inputs[1];
    size_t queued = ff_inlink_queued_frames(secondlink);
    int ret;

    if (s->align == ALIGN_START) {
        if (!s->queue_warned && queued > 1) {
            const AVFrame *first = ff_inlink_peek_frame(secondlink, 0);
            const AVFrame *last  = ff_inlink_peek_frame(secondlink, queued - 1);
            double span = seconds(ctx, to_out(ctx, 1, last->pts - first->pts));

            if (span > QUEUE_WARN_SECONDS) {
                av_log(ctx, AV_LOG_WARNING, "%zu frames (%.1f s) of the "
                       "second input are queued for the transition and the "
                       "queue grows with the wait; for a live feed or a copy "
                       "of the main input use align=pts\n", queued, span);
                s->queue_warned = 1;
            }
        }
        return 0;
    }

    while ((queued = ff_inlink_queued_frames(secondlink))) {
        const AVFrame *next = ff_inlink_peek_frame(secondlink, 0);
        const AVFrame *last = ff_inlink_peek_frame(secondlink, queued - 1);
        int64_t ahead = to_out(ctx, 1, next->pts) + s->in_shift[1] - pts;

        if (s->second_cur && ahead > 0) {
            /* frames ahead of main wait for it, within bounds */
            int64_t lead = to_out(ctx, 1, last->pts) + s->in_shift[1] - pts;
            if (seconds(ctx, lead) <= QUEUE_WARN_SECONDS)
                return 0;
            if (!s->queue_warned)
                av_log(ctx, AV_LOG_WARNING, "The second input runs more than "
                       "%d s ahead of the main input; align=pts pairs them by "
                       "timestamp, so its early frames are dropped\n",
                       QUEUE_WARN_SECONDS);
            s->queue_warned = 1;
        }
        if ((ret = consume_second(ctx)) < 0)
            return ret;
    }
    check_second_eof(ctx);
    if (!s->second_eof)
        ff_inlink_request_frame(secondlink);
    return 0;
}

static int64_t end_pts(const PolarOvertureContext *s)
{
    int64_t end = s->start_pts + s->pass_from;

    if (s->second_first_pts != AV_NOPTS_VALUE)
        end = FFMAX(end, s->start_pts + second_time(s, s->second_eof_pts));
    return end;
}

static int pass_second(AVFilterContext *ctx, AVFrame *frame)
{
    PolarOvertureContext *s = ctx->priv;
    int64_t t = second_time(s, frame->pts);

    if (t < s->pass_from) {
        av_frame_free(&frame);
        return 0;
    }
    frame->pts = s->start_pts + t;
    s->last_out_pts = frame->pts;
    return ff_filter_frame(ctx->outputs[0], frame);
}

static int activate_after(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[0];
    int ret;

    if (!s->second_cur && !s->second_eof) {
        if ((ret = consume_second(ctx)) < 0)
            return ret;
        if (!ret)
            check_second_eof(ctx);
    }
    if (s->second_cur) {
        AVFrame *frame = s->second_cur;
        s->second_cur = NULL;
        ff_filter_set_ready(ctx, 100);
        return pass_second(ctx, frame);
    }
    if (s->second_eof) {
        ff_outlink_set_status(outlink, AVERROR_EOF, end_pts(s));
        return 0;
    }
    FF_FILTER_FORWARD_WANTED(outlink, ctx->inputs[1]);
    return FFERROR_NOT_READY;
}

static int enter_after(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    s->phase = PHASE_AFTER;
    av_frame_free(&s->main_pending);
    av_frame_free(&s->main_last);
    ff_inlink_set_status(ctx->inputs[0], AVERROR_EOF);
    ff_filter_set_ready(ctx, 100);
    return 0;
}

/** Time step of held frames once both inputs have ended. */
static int64_t hold_step(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVRational rate = ff_filter_link(ctx->inputs[0])->frame_rate;

    /* main's own step, from its last frame or its rate, if it has one */
    if (PO_DURATION(s->main_last) > 0 || (rate.num > 0 && rate.den > 0))
        return frame_step(ctx, 0);
    return FFMAX(1, s->duration_pts / 25);
}

/** The main input has ended: the second input's frames drive the transition. */
static int activate_main_ended(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[0];
    int64_t t, duration;
    int ret;

    if (!s->main_last) {
        /* no main frame at all: the output is the second input */
        ret = next_second(ctx);
        if (ret == AVERROR_EOF) {
            ff_outlink_set_status(outlink, AVERROR_EOF, s->main_eof_pts);
            return 0;
        }
        if (ret <= 0)
            return ret;
        s->pass_from = 0;
        s->start_pts = s->second_first_pts;
        return enter_after(ctx);
    }

    /* a main input shorter than the offset starts the transition at its end */
    if (s->start_pts == AV_NOPTS_VALUE || s->start_pts > s->main_eof_pts)
        s->start_pts = s->main_eof_pts;
    /* a main input that lasted to the transition's end did not end early */
    if (s->main_eof_pts - s->start_pts >= s->duration_pts)
        return enter_after(ctx);
    s->phase = PHASE_TRANSITION;

    if (s->second_cur &&
        s->start_pts + second_time(s, s->second_cur->pts) > s->last_out_pts) {
        t = second_time(s, s->second_cur->pts);
        duration = PO_DURATION(s->second_cur);
    } else {
        ret = next_second(ctx);
        if (ret == 1) {
            ff_filter_set_ready(ctx, 100);
            return 0;
        }
        if (ret != AVERROR_EOF)
            return ret;
        if (!s->second_cur) {
            av_log(ctx, AV_LOG_WARNING,
                   "The second input ended without any frame\n");
            ff_outlink_set_status(outlink, AVERROR_EOF, s->main_eof_pts);
            return 0;
        }
        /* both inputs have ended: hold both last frames to finish, up to
         * the p = 1 frame, as the output asks for them (a source's frames:
         * made ahead, they would fill the memory for a long transition) */
        if (s->last_out_pts - s->start_pts >= s->duration_pts)
            return enter_after(ctx);
        if (!ff_outlink_frame_wanted(outlink))
            return FFERROR_NOT_READY;
        duration = hold_step(ctx);
        t = s->last_out_pts - s->start_pts + duration;
        return output_blend(ctx, s->main_last, s->second_cur, t,
                            s->start_pts + t, duration);
    }

    if (t >= s->duration_pts)
        return enter_after(ctx);
    ret = output_blend(ctx, s->main_last, s->second_cur, t, s->start_pts + t,
                       duration);
    ff_filter_set_ready(ctx, 100);
    return ret;
}

static int activate(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *mainlink = ctx->inputs[0];
    AVFilterLink *outlink = ctx->outputs[0];
    AVFrame *frame;
    int64_t t, pts;
    int ret, status;

    FF_FILTER_FORWARD_STATUS_BACK_ALL(outlink, ctx);

    if (s->phase == PHASE_AFTER)
        return activate_after(ctx);

    if (!s->main_pending && !s->main_eof) {
        ret = ff_inlink_consume_frame(mainlink, &s->main_pending);
        if (ret < 0)
            return ret;
        if (ret > 0 && (ret = take_frame(ctx, 0, s->main_pending)) < 0)
            return ret;
        if (!s->main_pending &&
            ff_inlink_acknowledge_status(mainlink, &status, &pts)) {
            s->main_eof = 1;
            s->main_eof_pts = to_out(ctx, 0, pts) + s->in_shift[0];
        }
    }

    if (s->main_pending) {
        frame = s->main_pending;
        if (s->phase == PHASE_BEFORE) {
            if (s->start_requested)
                s->start_pts = frame->pts;
            else if (s->start_pts == AV_NOPTS_VALUE && s->offset != OFFSET_WAIT)
                s->start_pts = frame->pts + s->offset_pts;
        }

        if (s->phase == PHASE_BEFORE &&
            (s->start_pts == AV_NOPTS_VALUE || frame->pts < s->start_pts)) {
            if ((ret = wait_second(ctx, frame->pts)) < 0)
                return ret;
            av_frame_free(&s->main_last);
            s->main_last = av_frame_clone(frame);
            if (!s->main_last)
                return AVERROR(ENOMEM);
            s->main_pending = NULL;
            s->last_out_pts = frame->pts;
            ff_filter_set_ready(ctx, 100);
            return ff_filter_frame(outlink, frame);
        }

        s->phase = PHASE_TRANSITION;
        t = frame->pts - s->start_pts;
        /* at the end, only up to the frame before the second takes over */
        ret = sync_second(ctx, FFMIN(t, s->pass_from - 1));
        if (ret == AVERROR_EOF) {
            av_log(ctx, AV_LOG_WARNING,
                   "The second input ended without any frame\n");
            ff_outlink_set_status(outlink, AVERROR_EOF, frame->pts);
            return 0;
        }
        if (ret <= 0)
            return ret;
        if (t >= s->duration_pts) {
            /* a second input that has ended is held for the p = 1 frame */
            if (s->second_eof && !ff_inlink_queued_frames(ctx->inputs[1]) &&
                second_time(s, s->second_cur->pts) < s->pass_from &&
                (ret = output_blend(ctx, frame, s->second_cur, t, frame->pts,
                                    PO_DURATION(frame))) < 0)
                return ret;
            return enter_after(ctx);
        }

        ret = output_blend(ctx, frame, s->second_cur, t, frame->pts,
                           PO_DURATION(frame));
        av_frame_free(&s->main_last);
        s->main_last = frame;
        s->main_pending = NULL;
        ff_filter_set_ready(ctx, 100);
        return ret;
    }

    if (s->main_eof)
        return activate_main_ended(ctx);

    FF_FILTER_FORWARD_WANTED(outlink, mainlink);
    return FFERROR_NOT_READY;
}

#define LIVE_COMMANDS \
    "curve, x0, y0, reach, softness, easing, invert, spin and start"

/**
 * Check a geometry option just set by a command; the masks are built at
 * the next frame.
 */
static int check_geometry(AVFilterContext *ctx, const char *option)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[0];
    AVExpr *curve = NULL;
    double value;
    int ret = 0;

    if (!strcmp(option, "curve")) {
        if ((ret = ff_polaroverture_curve_parse(&curve, s->curve_str, ctx)) < 0)
            return ret;
        FFSWAP(AVExpr *, s->curve, curve);
        av_expr_free(curve);
        s->curve_changed = 1;
    } else if (outlink->w && (!strcmp(option, "x0") || !strcmp(option, "y0"))) {
        /* before configuration, config_output evaluates them */
        ret = ff_polaroverture_eval_center(ctx, option,
                                           option[0] == 'x' ? s->x0_str
                                                            : s->y0_str,
                                           outlink->w, outlink->h, &value);
    }
    s->masks_stale |= ret >= 0;
    return ret;
}

static int process_command(AVFilterContext *ctx, const char *cmd,
                           const char *args, char *res, int res_len, int flags)
{
    PolarOvertureContext *s = ctx->priv;
    const AVOption *opt;
    char *previous = NULL;
    int ret;

    if (!strcmp(cmd, "start")) {
        if (s->phase != PHASE_BEFORE) {
            av_log(ctx, AV_LOG_ERROR, "Command 'start' refused: the "
                   "transition has already begun\n");
            return AVERROR(EINVAL);
        }
        s->start_requested = 1;
        return 0;
    }

    opt = av_opt_find(s, cmd, NULL, 0, 0);
    if (!opt || !(opt->flags & AV_OPT_FLAG_RUNTIME_PARAM)) {
        av_log(ctx, AV_LOG_ERROR, "Command '%s %s' refused: %s; the commands "
               "are " LIVE_COMMANDS "\n", cmd, args ? args : "",
               opt ? "this option cannot change at run time"
                   : "no such command");
        return AVERROR(ENOSYS);
    }

    if ((ret = av_opt_get(s, cmd, 0, (uint8_t **)&previous)) < 0)
        return ret;
    ret = ff_filter_process_command(ctx, cmd, args, res, res_len, flags);
    if (ret >= 0 && changes_geometry(cmd) &&
        (ret = check_geometry(ctx, cmd)) < 0)
        av_opt_set(s, cmd, previous, 0);
    av_free(previous);
    if (ret < 0)
        av_log(ctx, AV_LOG_ERROR,
               "Command '%s %s' refused (%s); the previous value is kept\n",
               cmd, args ? args : "", av_err2str(ret));
    return ret;
}

static const AVFilterPad polaroverture_inputs[] = {
    {
        .name = "main",
        .type = AVMEDIA_TYPE_VIDEO,
    },
    {
        .name = "second",
        .type = AVMEDIA_TYPE_VIDEO,
    },
};

static const AVFilterPad polaroverture_outputs[] = {
    {
        .name         = "default",
        .type         = AVMEDIA_TYPE_VIDEO,
        .config_props = config_output,
    },
};

const PO_FILTER ff_vf_polaroverture = {
    PO_PUBLIC(name)        = "polaroverture",
    PO_PUBLIC(description) = NULL_IF_CONFIG_SMALL("Transition between two "
                                                  "videos along a polar curve."),
    PO_PUBLIC(priv_class)  = &polaroverture_class,
    PO_PUBLIC(flags)       = AVFILTER_FLAG_SLICE_THREADS,
    .priv_size             = sizeof(PolarOvertureContext),
    .init                  = init,
    .uninit                = uninit,
    .activate              = activate,
    .process_command       = process_command,
    FILTER_INPUTS(polaroverture_inputs),
    FILTER_OUTPUTS(polaroverture_outputs),
    FILTER_QUERY_FUNC2(query_formats),
};
