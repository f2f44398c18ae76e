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
    *in = (POInput){
        .link     = link,
        .name     = name,
        .last_pts = AV_NOPTS_VALUE,
    };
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

/**
 * Timestamp discontinuities: a frame that goes back (or repeats a
 * timestamp) is moved, with all that follow, to come one frame after the
 * previous one: the output's timestamps must increase. A jump forward keeps
 * its timestamps and is logged.
 */
static void follow_on(AVFilterContext *ctx, POInput *in, AVFrame *f,
                      const char *jump_note, int64_t *jump)
{
    AVRational tb = ctx->outputs[0]->time_base;
    int64_t last = in->last_pts, step, gap;

    *jump = 0;
    f->pts += in->shift;
    if (last != AV_NOPTS_VALUE) {
        step = ff_polaroverture_input_step(in, tb);
        gap  = f->pts - last;
        if (gap <= 0) {
            av_log(ctx, AV_LOG_WARNING, "The %s input's timestamps go back by "
                   "%.3f s at %.3f s; its frames are moved on to follow the "
                   "previous one\n", in->name, seconds(tb, step - gap),
                   seconds(tb, last));
            in->shift += last + step - f->pts;
            f->pts = last + step;
        } else if (gap > step * JUMP_MIN_FRAMES &&
                   seconds(tb, gap) > JUMP_MIN_SECONDS) {
            av_log(ctx, AV_LOG_WARNING, "The %s input's timestamps jump "
                   "forward by %.3f s at %.3f s%s\n", in->name,
                   seconds(tb, gap - step), seconds(tb, last), jump_note);
            *jump = gap - step;
        } else {
            in->last_gap = gap;
        }
    }
    in->last_pts = f->pts;
    in->last_duration = PO_DURATION(f);
}

int ff_polaroverture_input_take(AVFilterContext *ctx, POInput *in, AVFrame *f,
                                const char *jump_note, int64_t *jump)
{
    AVFilterLink *outlink = ctx->outputs[0];
    int64_t in_pts;

    if (f->pts == AV_NOPTS_VALUE) {
        av_log(ctx, AV_LOG_ERROR,
               "The %s input has a frame without timestamp\n", in->name);
        return AVERROR(EINVAL);
    }
    if (f->width != outlink->w || f->height != outlink->h) {
        av_log(ctx, AV_LOG_ERROR, "The %s input changed size from %dx%d to "
               "%dx%d mid-stream; insert a scale filter to keep it constant\n",
               in->name, outlink->w, outlink->h, f->width, f->height);
        return AVERROR(EINVAL);
    }
    /* the masks and kernels are laid out for the configured format */
    if (f->format != outlink->format) {
        av_log(ctx, AV_LOG_ERROR, "The %s input changed pixel format from %s "
               "to %s mid-stream; convert it before this filter "
               "(scale,format=%s) to keep it constant\n",
               in->name, av_get_pix_fmt_name(outlink->format),
               av_get_pix_fmt_name(f->format),
               av_get_pix_fmt_name(outlink->format));
        return AVERROR(EINVAL);
    }
    in_pts = f->pts;
    f->pts = av_rescale_q(f->pts, in->link->time_base, outlink->time_base);
    PO_DURATION(f) = av_rescale_q(PO_DURATION(f), in->link->time_base,
                                  outlink->time_base);
    if (f->pts < -PO_MAX_TICKS || f->pts > PO_MAX_TICKS) {
        av_log(ctx, AV_LOG_ERROR, "The %s input has a timestamp "
               "(%"PRId64" in %d/%d) too large for the output time base\n",
               in->name, in_pts, in->link->time_base.num,
               in->link->time_base.den);
        return AVERROR(EINVAL);
    }
    follow_on(ctx, in, f, jump_note, jump);
    return 0;
}
