/*
 * polaroverture: the timeline of a transition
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

#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>

#include "libavutil/avutil.h"
#include "libavutil/log.h"
#include "libavutil/mathematics.h"
#include "libavutil/pixdesc.h"

#include "avfilter.h"
#include "filters.h"

#include "polaroverture_compat.h"
#include "polaroverture_timeline.h"

/* MPEG-4 Part 2 takes time base denominators up to 65535, the strictest
 * limit of the common encoders; the output's stays within it when the
 * inputs' differ. 1/60000 holds 24, 25, 30, 50 and 60 fps and 29.97 exactly,
 * any other timestamp within 8 us. */
#define TB_MAX_DEN      65535
#define TB_FALLBACK_DEN 60000

/* a gap in an input's timestamps beyond both of these is a jump */
#define JUMP_MIN_SECONDS 1
#define JUMP_MIN_FRAMES  10

static int known_rate(AVRational rate)
{
    return rate.num > 0 && rate.den > 0;
}

AVRational ff_polaroverture_time_base(AVFilterLink *const *inputs, int n)
{
    AVRational first = inputs[0]->time_base, tb = first;
    int same = 1, apart = first.den <= TB_MAX_DEN;

    for (int i = 1; i < n; i++)
        same &= !av_cmp_q(inputs[i]->time_base, first);
    if (same)
        return first;
    for (int i = 1; i < n && tb.num; i++)
        tb = av_gcd_q(tb, inputs[i]->time_base, TB_MAX_DEN,
                      (AVRational){ 0, 1 });
    if (tb.num)
        return tb;
    for (int i = 1; i < n; i++) {
        AVRational rate = ff_filter_link(inputs[i])->frame_rate;
        apart &= known_rate(rate) && av_cmp_q(av_inv_q(rate), first) >= 0;
    }
    return apart ? first : (AVRational){ 1, TB_FALLBACK_DEN };
}

AVRational ff_polaroverture_frame_rate(AVFilterLink *const *inputs, int n)
{
    AVRational fastest = ff_filter_link(inputs[0])->frame_rate;
    int same = 1;

    for (int i = 1; i < n; i++)
        same &= !av_cmp_q(ff_filter_link(inputs[i])->frame_rate, fastest);
    if (same)
        return fastest;
    for (int i = 0; i < n; i++) {
        AVRational rate = ff_filter_link(inputs[i])->frame_rate;
        if (!known_rate(rate))
            return (AVRational){ 0, 1 };
        if (av_cmp_q(rate, fastest) > 0)
            fastest = rate;
    }
    return fastest;
}

int ff_polaroverture_ticks(void *log_ctx, const char *option, int64_t us,
                           AVRational tb, int64_t *ticks)
{
    *ticks = av_rescale_q(us, AV_TIME_BASE_Q, tb);
    if (*ticks < 0 || *ticks > PO_MAX_TICKS) {
        av_log(log_ctx, AV_LOG_ERROR, "Invalid %s %g s: in the output time "
               "base %d/%d it must be at most %g s\n", option,
               us / (double)AV_TIME_BASE, tb.num, tb.den,
               (double)PO_MAX_TICKS * tb.num / tb.den);
        return AVERROR(EINVAL);
    }
    return 0;
}

AVRational ff_polaroverture_progress_step(int64_t us, AVRational tb)
{
    AVRational duration;

    /* a fraction, so that p = k / n is exact */
    av_reduce(&duration.num, &duration.den, us, AV_TIME_BASE, INT_MAX);
    return av_div_q(tb, duration);
}

void ff_polaroverture_input_init(POInput *in, AVFilterLink *link,
                                 const char *name)
{
    const int number = name[0] >= '0' && name[0] <= '9';

    *in = (POInput){
        .link         = link,
        .name         = name,
        .refuse_level = AV_LOG_ERROR,
        .last_pts     = AV_NOPTS_VALUE,
    };
    snprintf(in->noun, sizeof(in->noun), number ? "Input %s" : "The %s input",
             name);
}

/** Refuse a frame: why (after the input's noun) logged and kept. */
static av_printf_format(3, 4)
int refuse_frame(AVFilterContext *ctx, POInput *in, const char *fmt, ...)
{
    va_list vl;

    va_start(vl, fmt);
    vsnprintf(in->error, sizeof(in->error), fmt, vl);
    va_end(vl);
    av_log(ctx, in->refuse_level, "%s%s\n", in->noun, in->error);
    return AVERROR(EINVAL);
}

int64_t ff_polaroverture_input_step(const POInput *in, AVRational tb)
{
    AVRational rate = ff_filter_link(in->link)->frame_rate;

    if (in->last_duration > 0)
        return in->last_duration;
    if (known_rate(rate))
        return FFMAX(1, av_rescale_q(1, av_inv_q(rate), tb));
    /* no duration and no rate (setpts clears both): the last distance */
    return in->last_gap > 0 ? in->last_gap : 1;
}

static double seconds(AVRational tb, int64_t ts)
{
    return ts * av_q2d(tb);
}

/** Refuse a frame whose timestamp in_pts moves to pts on the output. */
static int out_of_range(AVFilterContext *ctx, POInput *in, int64_t in_pts,
                        int64_t pts)
{
    AVRational tb = ctx->outputs[0]->time_base;

    return refuse_frame(ctx, in, "'s timestamp %"PRId64" (in %d/%d) goes to "
                        "%g s on the output, after its timestamps went back "
                        "by %g s, beyond the limit of %g s", in_pts,
                        in->link->time_base.num, in->link->time_base.den,
                        seconds(tb, pts), seconds(tb, in->shift),
                        seconds(tb, PO_MAX_TICKS));
}

/**
 * Timestamp discontinuities: a frame that goes back (or repeats a
 * timestamp) is moved, with all that follow, to come one frame after the
 * previous one: the output's timestamps must increase. A jump forward keeps
 * its timestamps and is logged. Timestamps, steps and last_pts stay within
 * PO_MAX_TICKS, and so the shift within twice that: no sum here overflows.
 */
static int follow_on(AVFilterContext *ctx, POInput *in, AVFrame *f,
                     int64_t in_pts, const char *jump_note, int64_t *jump)
{
    AVRational tb = ctx->outputs[0]->time_base;
    int64_t last = in->last_pts, step, gap;

    *jump = 0;
    if (FFABS(f->pts + in->shift) > PO_MAX_TICKS)
        return out_of_range(ctx, in, in_pts, f->pts + in->shift);
    f->pts += in->shift;
    if (last != AV_NOPTS_VALUE) {
        step = ff_polaroverture_input_step(in, tb);
        gap  = f->pts - last;
        if (gap <= 0) {
            if (last + step > PO_MAX_TICKS)
                return out_of_range(ctx, in, in_pts, last + step);
            av_log(ctx, AV_LOG_WARNING, "%s's timestamps go back by "
                   "%.3f s at %.3f s; its frames are moved on to follow the "
                   "previous one\n", in->noun, seconds(tb, step - gap),
                   seconds(tb, last));
            in->shift += last + step - f->pts;
            f->pts = last + step;
        } else if ((gap - 1) / JUMP_MIN_FRAMES >= step && /* gap > 10 steps */
                   seconds(tb, gap) > JUMP_MIN_SECONDS) {
            av_log(ctx, AV_LOG_WARNING, "%s's timestamps jump "
                   "forward by %.3f s at %.3f s%s\n", in->noun,
                   seconds(tb, gap - step), seconds(tb, last), jump_note);
            *jump = gap - step;
        } else {
            in->last_gap = gap;
        }
    }
    in->last_pts = f->pts;
    in->last_duration = PO_DURATION(f);
    return 0;
}

int ff_polaroverture_input_take(AVFilterContext *ctx, POInput *in, AVFrame *f,
                                const char *jump_note, int64_t *jump)
{
    AVFilterLink *outlink = ctx->outputs[0];
    int64_t in_pts;

    if (f->pts == AV_NOPTS_VALUE)
        return refuse_frame(ctx, in, " has a frame without timestamp");
    if (f->width != outlink->w || f->height != outlink->h)
        return refuse_frame(ctx, in, " changed size from %dx%d to %dx%d "
                            "mid-stream; insert a scale filter to keep it "
                            "constant", outlink->w, outlink->h, f->width,
                            f->height);
    /* the masks and kernels are laid out for the configured format */
    if (f->format != outlink->format)
        return refuse_frame(ctx, in, " changed pixel format from %s to %s "
                            "mid-stream; convert it before this filter "
                            "(scale,format=%s) to keep it constant",
                            av_get_pix_fmt_name(outlink->format),
                            av_get_pix_fmt_name(f->format),
                            av_get_pix_fmt_name(outlink->format));
    in_pts = f->pts;
    f->pts = av_rescale_q(f->pts, in->link->time_base, outlink->time_base);
    PO_DURATION(f) = av_rescale_q(PO_DURATION(f), in->link->time_base,
                                  outlink->time_base);
    /* a duration that does not fit (av_rescale_q() gives INT64_MIN) is
     * none: the step comes from the rate */
    if (PO_DURATION(f) < 0 || PO_DURATION(f) > PO_MAX_TICKS)
        PO_DURATION(f) = 0;
    if (f->pts < -PO_MAX_TICKS || f->pts > PO_MAX_TICKS)
        return refuse_frame(ctx, in, " has a timestamp (%"PRId64" in %d/%d) "
                            "too large for the output time base", in_pts,
                            in->link->time_base.num, in->link->time_base.den);
    return follow_on(ctx, in, f, in_pts, jump_note, jump);
}
