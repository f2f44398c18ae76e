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

#include "config_components.h"

#include "avfilter.h"
#include "filters.h"
#include "formats.h"
#include "video.h"

#include "polaroverture_compat.h"
#include "polaroverture_render.h"
#include "polaroverture_timeline.h"
#if CONFIG_POLAROVERTURE_OPENCL_FILTER
#include "opencl.h"
#include "polaroverture_opencl.h"
#endif

enum Phase {
    PHASE_BEFORE,       ///< main passes through until the transition starts
    PHASE_TRANSITION,   ///< blended frames
    PHASE_AFTER,        ///< the second input passes through
};

enum Align { ALIGN_START, ALIGN_PTS };

/* the second input's queue in align=start beyond this is warned about */
#define QUEUE_WARN_SECONDS 5

/* offset=-1: wait for the start command */
#define OFFSET_WAIT (-AV_TIME_BASE)

typedef struct PolarOvertureContext {
#if CONFIG_POLAROVERTURE_OPENCL_FILTER
    /* first: ff_opencl_filter_*() take the private context as theirs (its
     * first member is the AVClass); polaroverture leaves them unused */
    OpenCLFilterContext ocf;
    POOpenCL gpu;
    int opencl;                 ///< polaroverture_opencl: OpenCL frames
#else
    const AVClass *class;
#endif

    PORender render;            ///< the shaping options, masks and kernels
    int64_t duration;           ///< microseconds
    int64_t offset;             ///< microseconds; negative: wait for "start"
    int align;                  ///< enum Align

    /* timeline, all in the output time base */
    POInput in[2];              ///< main, second
    enum Phase phase;
    AVRational progress_step;   ///< p per tick
    int start_requested;        ///< "start" command: begin at the next frame
    int64_t start_pts;          ///< transition start, or AV_NOPTS_VALUE
    int64_t duration_pts;
    int64_t offset_pts;
    int64_t pass_from;          ///< second frames from this relative time pass
    int64_t second_first_pts;
    AVFrame *main_pending;      ///< main frame waiting for its output
    int pending_passes;         ///< main_pending goes out as it is, before the transition
    AVFrame *main_last;         ///< last main frame, held if main ends early
    AVFrame *second_cur;        ///< second frame paired with the current time
    int main_eof, second_eof;
    int main_status, second_status; ///< as the inputs ended (AVERROR_EOF or an error)
    int64_t main_eof_pts;
    int64_t second_eof_pts;
    int64_t last_out_pts;
    int queue_warned;
} PolarOvertureContext;

#define OFFSET(x) offsetof(PolarOvertureContext, x)
#define FLAGS (AV_OPT_FLAG_FILTERING_PARAM | AV_OPT_FLAG_VIDEO_PARAM)
#define TFLAGS (FLAGS | AV_OPT_FLAG_RUNTIME_PARAM)

static const AVOption polaroverture_options[] = {
    PO_RENDER_CENTER_OPTIONS(PolarOvertureContext, TFLAGS),
    PO_DURATION_OPTION(OFFSET(duration), FLAGS),
    { "offset", "start of the transition after the main input's first frame; "
                "-1: wait for the start command",
      OFFSET(offset), AV_OPT_TYPE_DURATION, { .i64 = 0 }, -1000000,
      INT64_MAX / 2, FLAGS },
    PO_RENDER_SHAPE_OPTIONS(PolarOvertureContext, FLAGS, TFLAGS),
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
    s->render.a_name = "main";
    return ff_polaroverture_render_init(ctx, &s->render);
}

static av_cold void uninit(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    ff_polaroverture_render_uninit(&s->render);
    av_frame_free(&s->main_pending);
    av_frame_free(&s->main_last);
    av_frame_free(&s->second_cur);
}

#if CONFIG_POLAROVERTURE_OPENCL_FILTER
/** The OpenCL frames' software format, the same on both inputs. */
static int opencl_config_output(AVFilterLink *outlink,
                                enum AVPixelFormat *format)
{
    AVFilterContext *ctx = outlink->src;
    const AVHWFramesContext *frames[2];

    for (int i = 0; i < 2; i++)
        frames[i] = (const AVHWFramesContext *)
                    ff_filter_link(ctx->inputs[i])->hw_frames_ctx->data;
    if (outlink->format != AV_PIX_FMT_OPENCL) {
        av_log(ctx, AV_LOG_ERROR, "The output's frames are OpenCL frames "
               "but what follows takes %s frames: download them with "
               "hwdownload (hwdownload,format=%s)\n",
               av_get_pix_fmt_name(outlink->format),
               av_get_pix_fmt_name(frames[0]->sw_format));
        return AVERROR(EINVAL);
    }
    if (frames[0]->sw_format != frames[1]->sw_format) {
        av_log(ctx, AV_LOG_ERROR, "The main input's OpenCL frames hold %s "
               "but the second input's hold %s: both must hold the same "
               "format (a format filter before hwupload)\n",
               av_get_pix_fmt_name(frames[0]->sw_format),
               av_get_pix_fmt_name(frames[1]->sw_format));
        return AVERROR(EINVAL);
    }
    if (!ff_polaroverture_opencl_supported(frames[0]->sw_format)) {
        int two_channel = ff_polaroverture_opencl_two_channel(ctx);

        if (two_channel < 0)
            return two_channel;
        /* without two-channel images, hwupload converts nv12 and p010 to
         * a format the device has (9.0: p010 to yuv444p10msb): say why */
        av_log(ctx, AV_LOG_ERROR, "OpenCL frames of %s cannot be blended: "
               "the formats are polaroverture's (8- and 16-bit planar YUV, "
               "with alpha, GBR(A)P, gray)%s\n",
               av_get_pix_fmt_name(frames[0]->sw_format), two_channel ?
               ", nv12, p010 and p016" :
               "; nv12, p010 and p016 need two-channel (CL_RG) images, which "
               "this OpenCL device has not, so hwupload converts them to a "
               "format it has: convert to one of polaroverture's before "
               "hwupload (e.g. format=yuv420p16 for p010)");
        return AVERROR(EINVAL);
    }
    *format = frames[0]->sw_format;
    return ff_polaroverture_opencl_output_frames(outlink);
}
#endif

static int config_output(AVFilterLink *outlink)
{
    AVFilterContext *ctx = outlink->src;
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *mainlink = ctx->inputs[0];
    AVFilterLink *secondlink = ctx->inputs[1];
    enum AVPixelFormat format = outlink->format;
    int ret;

    if (mainlink->w != secondlink->w || mainlink->h != secondlink->h) {
        av_log(ctx, AV_LOG_ERROR, "The main input is %dx%d but the second "
               "input is %dx%d: both must have the same size (insert a scale "
               "filter)\n", mainlink->w, mainlink->h, secondlink->w,
               secondlink->h);
        return AVERROR(EINVAL);
    }

    outlink->w = mainlink->w;
    outlink->h = mainlink->h;
    outlink->time_base = ff_polaroverture_time_base(ctx->inputs, 2);
    outlink->sample_aspect_ratio = mainlink->sample_aspect_ratio;
    ff_filter_link(outlink)->frame_rate =
        ff_polaroverture_frame_rate(ctx->inputs, 2);
    ff_polaroverture_input_init(&s->in[0], mainlink, "main");
    ff_polaroverture_input_init(&s->in[1], secondlink, "second");

#if CONFIG_POLAROVERTURE_OPENCL_FILTER
    if (s->opencl && (ret = opencl_config_output(outlink, &format)) < 0)
        return ret;
#endif
    ret = ff_polaroverture_render_config(ctx, &s->render, outlink->w,
                                         outlink->h, format);
    if (ret < 0)
        return ret;
#if CONFIG_POLAROVERTURE_OPENCL_FILTER
    if (s->opencl &&
        (ret = ff_polaroverture_opencl_config(ctx, &s->gpu, &s->render)) < 0)
        return ret;
#endif
    s->progress_step = ff_polaroverture_progress_step(s->duration,
                                                      outlink->time_base);
    if ((ret = ff_polaroverture_ticks(ctx, "duration", s->duration,
                                      outlink->time_base,
                                      &s->duration_pts)) < 0 ||
        (ret = ff_polaroverture_ticks(ctx, "offset", FFMAX(s->offset, 0),
                                      outlink->time_base, &s->offset_pts)) < 0)
        return ret;
    s->pass_from = s->duration_pts;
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

/**
 * Check a frame just taken from input 'in' and move its timestamps to the
 * output time base. A jump forward of the main input is not counted as
 * time of the timeline: the transition starts and advances as if the
 * frames had followed on, and does not turn into a cut.
 */
static int take_frame(AVFilterContext *ctx, int in, AVFrame *f)
{
    PolarOvertureContext *s = ctx->priv;
    int main_timeline = !in && s->phase != PHASE_AFTER;
    int first = s->in[in].last_pts == AV_NOPTS_VALUE;
    int64_t jump;
    int ret;

    ret = ff_polaroverture_input_take(ctx, &s->in[in], f, main_timeline ?
                                      "; the jump does not count as time of "
                                      "the transition" : "", &jump);
    if (ret < 0)
        return ret;
    /* ffmpeg starts inputs at 0; a filter graph that ffmpeg rebuilt
     * mid-stream starts later, and this instance knows nothing of the
     * timeline its predecessor ran */
    if (first && s->align == ALIGN_START &&
        seconds(ctx, f->pts) >= 1)
        av_log(ctx, AV_LOG_WARNING, "The %s input starts at %.3f s. If "
               "ffmpeg reconfigured the filter graph because an input "
               "changed size or format, the transition's timeline starts "
               "over here: keep the inputs constant with -reinit_filter 0 "
               "and scale,format filters before this one\n", s->in[in].name,
               seconds(ctx, f->pts));
    if (jump && main_timeline && s->start_pts != AV_NOPTS_VALUE)
        s->start_pts += jump;
    return 0;
}

/** Output a blend of a and b at time t of the transition, stamped pts. */
static int output_blend(AVFilterContext *ctx, const AVFrame *a,
                        const AVFrame *b, int64_t t, int64_t pts,
                        int64_t duration)
{
    PolarOvertureContext *s = ctx->priv;
    AVFrame *out;
    int ret;

#if CONFIG_POLAROVERTURE_OPENCL_FILTER
    if (s->opencl)
        ret = ff_polaroverture_opencl_frame(ctx, &s->gpu, &s->render, a, b, t,
                                            s->duration_pts, s->progress_step,
                                            &out);
    else
#endif
    ret = ff_polaroverture_render_frame(ctx, &s->render, a, b, t,
                                        s->duration_pts, s->progress_step,
                                        &out);
    if (ret < 0)
        return ret;
    out->pts = pts;
    PO_DURATION(out) = duration;
    s->last_out_pts = pts;
    return ff_filter_frame(ctx->outputs[0], out);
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
        s->second_status = status;
        s->second_eof_pts = to_out(ctx, 1, pts) + s->in[1].shift;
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
 * Make second_cur the last second frame at or before relative time t; with
 * align=pts by the live pairing rule (ff_polaroverture_pair_now()).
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
                second_time(s, to_out(ctx, 1, next->pts) + s->in[1].shift) > t)
                return 1;
            if ((ret = consume_second(ctx)) < 0)
                return ret;
            continue;
        }
        check_second_eof(ctx);
        if (s->second_eof)
            return s->second_cur ? 1 : AVERROR_EOF;
        /* a live second input: the main frame does not wait for it longer
         * than until the next main frame has come */
        if (s->align == ALIGN_PTS && s->second_cur &&
            ff_polaroverture_pair_now(second_time(s, s->second_cur->pts),
                                      PO_DURATION(s->second_cur), t,
                                      ff_inlink_queued_frames(ctx->inputs[0]) > 0,
                                      0))
            return 1;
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
 * The output's status once it ends: an input's error, if one ended with an
 * error (as xfade forwards it), else EOF.
 */
static int end_status(const PolarOvertureContext *s)
{
    if (s->main_eof && s->main_status != AVERROR_EOF)
        return s->main_status;
    if (s->second_eof && s->second_status != AVERROR_EOF)
        return s->second_status;
    return AVERROR_EOF;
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
        int64_t ahead = to_out(ctx, 1, next->pts) + s->in[1].shift - pts;

        if (s->second_cur && ahead > 0) {
            /* frames ahead of main wait for it, within bounds */
            int64_t lead = to_out(ctx, 1, last->pts) + s->in[1].shift - pts;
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

/** An input's frame on to the output as it is. */
static int pass_on(AVFilterContext *ctx, AVFrame *frame)
{
#if CONFIG_POLAROVERTURE_OPENCL_FILTER
    PolarOvertureContext *s = ctx->priv;
    int ret;

    if (s->opencl &&
        (ret = ff_polaroverture_opencl_adopt(ctx, &s->gpu, &s->render,
                                             &frame)) < 0) {
        av_frame_free(&frame);
        return ret;
    }
#endif
    return ff_filter_frame(ctx->outputs[0], frame);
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
    return pass_on(ctx, frame);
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
        ff_outlink_set_status(outlink, end_status(s), end_pts(s));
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
        return ff_polaroverture_input_step(&s->in[0],
                                           ctx->outputs[0]->time_base);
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
            ff_outlink_set_status(outlink, end_status(s), s->main_eof_pts);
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
            ff_outlink_set_status(outlink, end_status(s), s->main_eof_pts);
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

/** Takes the main input's end once its frames are all taken: 1 if it has ended. */
static int take_main_status(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    int64_t pts;
    int status;

    if (!ff_inlink_acknowledge_status(ctx->inputs[0], &status, &pts))
        return 0;
    s->main_eof = 1;
    s->main_status = status;
    s->main_eof_pts = to_out(ctx, 0, pts) + s->in[0].shift;
    return 1;
}

/*
 * A main frame before the transition goes out as it came, so that an
 * in-place filter after this one can write to it without a copy, unless it
 * may be the last: that one is also held, for a main input that ends before
 * the transition. align=start looks one frame ahead to know; align=pts,
 * live, cannot wait and holds every frame (an in-place filter after it
 * copies each).
 */
static int pass_main(AVFilterContext *ctx, AVFrame *frame)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *mainlink = ctx->inputs[0];

    if (s->align == ALIGN_START && !s->main_eof &&
        !ff_inlink_queued_frames(mainlink) && !take_main_status(ctx)) {
        ff_inlink_request_frame(mainlink);
        return 0;
    }
    av_frame_free(&s->main_last);
    if (s->align == ALIGN_PTS || s->main_eof) {
        s->main_last = av_frame_clone(frame);
        if (!s->main_last)
            return AVERROR(ENOMEM);
    }
    s->main_pending = NULL;
    s->pending_passes = 0;
    s->last_out_pts = frame->pts;
    ff_filter_set_ready(ctx, 100);
    return pass_on(ctx, frame);
}

static int activate(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    AVFilterLink *mainlink = ctx->inputs[0];
    AVFilterLink *outlink = ctx->outputs[0];
    AVFrame *frame;
    int64_t t;
    int ret;

    FF_FILTER_FORWARD_STATUS_BACK_ALL(outlink, ctx);

    if (s->phase == PHASE_AFTER)
        return activate_after(ctx);

    if (!s->main_pending && !s->main_eof) {
        ret = ff_inlink_consume_frame(mainlink, &s->main_pending);
        if (ret < 0)
            return ret;
        if (ret > 0 && (ret = take_frame(ctx, 0, s->main_pending)) < 0)
            return ret;
        if (!s->main_pending)
            take_main_status(ctx);
    }

    if (s->main_pending) {
        frame = s->main_pending;
        /* a frame found to pass stays so while it waits for the next one:
         * a "start" meanwhile begins at the next frame, as without the wait */
        if (s->pending_passes)
            return pass_main(ctx, frame);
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
            s->pending_passes = 1;
            return pass_main(ctx, frame);
        }

        s->phase = PHASE_TRANSITION;
        t = frame->pts - s->start_pts;
        /* at the end, only up to the frame before the second takes over */
        ret = sync_second(ctx, FFMIN(t, s->pass_from - 1));
        if (ret == AVERROR_EOF) {
            av_log(ctx, AV_LOG_WARNING,
                   "The second input ended without any frame\n");
            ff_outlink_set_status(outlink, end_status(s), frame->pts);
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

static int process_command(AVFilterContext *ctx, const char *cmd,
                           const char *args, char *res, int res_len, int flags)
{
    PolarOvertureContext *s = ctx->priv;

    if (!strcmp(cmd, "start")) {
        if (s->phase != PHASE_BEFORE) {
            av_log(ctx, AV_LOG_ERROR, "Command 'start' refused: the "
                   "transition has already begun\n");
            return AVERROR(EINVAL);
        }
        s->start_requested = 1;
        return 0;
    }
    return ff_polaroverture_render_command(ctx, &s->render, "start, ", cmd,
                                           args, res, res_len, flags);
}

#if CONFIG_POLAROVERTURE_FILTER
AVFILTER_DEFINE_CLASS(polaroverture);

static int query_formats(const AVFilterContext *ctx,
                         AVFilterFormatsConfig **cfg_in,
                         AVFilterFormatsConfig **cfg_out)
{
    AVFilterFormats *formats = NULL;
    int ret = ff_polaroverture_render_formats(&formats);

    if (ret < 0)
        return ret;
    return ff_set_common_formats2(ctx, cfg_in, cfg_out, formats);
}
PO_QUERY_FORMATS_CTX(query_formats)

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
#endif

#if CONFIG_POLAROVERTURE_OPENCL_FILTER
AVFILTER_DEFINE_CLASS_EXT(polaroverture_opencl, "polaroverture_opencl",
                          polaroverture_options);

/* software formats too, so that software frames get config_input's advice
 * rather than a failed format negotiation; a list of its own for each link,
 * so that one input's software frames do not fail the negotiation of the
 * other input, or of the output to hwdownload */
static int opencl_query_formats(const AVFilterContext *ctx,
                                AVFilterFormatsConfig **cfg_in,
                                AVFilterFormatsConfig **cfg_out)
{
    int ret;

    for (int i = 0; i < 3; i++) {
        AVFilterFormatsConfig *cfg = i < 2 ? PO_CFG_IN(ctx, cfg_in, i) :
                                             PO_CFG_OUT(ctx, cfg_out, 0);
        AVFilterFormats *formats = NULL;

        /* each call frees the list on failure */
        if ((ret = ff_polaroverture_render_formats(&formats)) < 0 ||
            (ret = ff_add_format(&formats, AV_PIX_FMT_OPENCL)) < 0 ||
            (ret = ff_formats_ref(formats, &cfg->formats)) < 0)
            return ret;
#if PO_COLOR_NEGOTIATION
        /* each link its own color space and range: between inputs that
         * differ, one for all would need a conversion, which OpenCL frames
         * cannot have (the output's frames have the main input's) */
        if ((ret = ff_formats_ref(ff_all_color_spaces(), &cfg->color_spaces)) < 0 ||
            (ret = ff_formats_ref(ff_all_color_ranges(), &cfg->color_ranges)) < 0)
            return ret;
#endif
    }
    return 0;
}
PO_QUERY_FORMATS_CTX(opencl_query_formats)

static av_cold int opencl_init(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;
    int ret = ff_opencl_filter_init(ctx);

    if (ret < 0)
        return ret;
    s->opencl = 1;
    return init(ctx);
}

static av_cold void opencl_uninit(AVFilterContext *ctx)
{
    PolarOvertureContext *s = ctx->priv;

    uninit(ctx);
    ff_polaroverture_opencl_uninit(ctx, &s->gpu);
    ff_opencl_filter_uninit(ctx);
}

static int opencl_config_input(AVFilterLink *inlink)
{
    AVFilterContext *ctx = inlink->dst;

    if (inlink->format != AV_PIX_FMT_OPENCL ||
        !ff_filter_link(inlink)->hw_frames_ctx) {
        av_log(ctx, AV_LOG_ERROR, "The %s input has %s frames, not OpenCL "
               "frames: upload them to an OpenCL device with hwupload (with "
               "-init_hw_device opencl=gpu -filter_hw_device gpu)\n",
               inlink == ctx->inputs[0] ? "main" : "second",
               av_get_pix_fmt_name(inlink->format));
        return AVERROR(EINVAL);
    }
    return ff_opencl_filter_config_input(inlink);
}

static const AVFilterPad polaroverture_opencl_inputs[] = {
    {
        .name         = "main",
        .type         = AVMEDIA_TYPE_VIDEO,
        .config_props = opencl_config_input,
    },
    {
        .name         = "second",
        .type         = AVMEDIA_TYPE_VIDEO,
        .config_props = opencl_config_input,
    },
};

static const AVFilterPad polaroverture_opencl_outputs[] = {
    {
        .name         = "default",
        .type         = AVMEDIA_TYPE_VIDEO,
        .config_props = config_output,
    },
};

const PO_FILTER ff_vf_polaroverture_opencl = {
    PO_PUBLIC(name)        = "polaroverture_opencl",
    PO_PUBLIC(description) = NULL_IF_CONFIG_SMALL("Transition between two "
                                                  "videos along a polar "
                                                  "curve, on OpenCL frames."),
    PO_PUBLIC(priv_class)  = &polaroverture_opencl_class,
    PO_PUBLIC(flags)       = AVFILTER_FLAG_HWDEVICE,
    .priv_size             = sizeof(PolarOvertureContext),
    .init                  = opencl_init,
    .uninit                = opencl_uninit,
    .activate              = activate,
    .process_command       = process_command,
    FILTER_INPUTS(polaroverture_opencl_inputs),
    FILTER_OUTPUTS(polaroverture_opencl_outputs),
    FILTER_QUERY_FUNC2(opencl_query_formats),
    .flags_internal        = FF_FILTER_FLAG_HWFRAME_AWARE,
};
#endif
