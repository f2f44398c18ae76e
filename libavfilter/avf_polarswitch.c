/*
 * polarswitch: switch among live inputs with polar transitions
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
 * A vision mixer for live inputs: one of them is shown, "switch K" makes a
 * transition to input K along a polar curve (polaroverture's masks,
 * kernels and timeline rules), "cut K" shows K at once. The inputs that are
 * not shown are read and dropped as their frames arrive. The audio follows
 * the video: the shown input's, crossfaded with equal power over exactly
 * the transition.
 */

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "libavutil/audio_fifo.h"
#include "libavutil/avassert.h"
#include "libavutil/avstring.h"
#include "libavutil/bprint.h"
#include "libavutil/channel_layout.h"
#include "libavutil/common.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavutil/opt.h"
#include "libavutil/samplefmt.h"
#include "libavutil/time.h"

#include "audio.h"
#include "avfilter.h"
#include "filters.h"
#include "formats.h"
#include "video.h"

#include "polaroverture_compat.h"
#include "polaroverture_render.h"
#include "polaroverture_timeline.h"

#define MAX_INPUTS 16

/* the audio output's frames, in samples (the last one may be shorter) */
#define AUDIO_CHUNK 1024
/* a cut's audio crossfade: short, against a click */
#define CUT_FADE_US 5000
/* an input's audio that lags the video by more than this is silence, so
 * that the output does not stall for it */
#define AUDIO_LAG_US 500000
/* the most an input's audio is kept ahead of the output */
#define AUDIO_AHEAD_US 10000000
/* a jump in an input's audio timestamps beyond this is a gap (silence) */
#define AUDIO_GAP_US 100000
/* an incoming input this far from the outgoing one's clock is rebased */
#define CLOCK_APART_US 1000000
#define MAX_EVENTS 32
#define MAX_CHANNELS 64
/* an input is alive in the status while its last frame came this recently */
#define ALIVE_US 1000000

typedef struct PSInput {
    POInput v;                  ///< the video's timestamps
    char name[16];
    /**
     * the newest video frame taken: dropped for the next one if the input
     * is not shown, paired if it is incoming, held when it ends
     */
    AVFrame *frame;
    int64_t offset;             ///< from its times to the output's
    int refused;                ///< its last frame could not be shown
    int64_t arrival;            ///< av_gettime_relative() of its last frame
    /**
     * the time it has sent frames for: the sum of its frames' steps, a gap
     * counting for two at the most
     */
    int64_t active;
    /**
     * each input's active at this one's last frame, or at its first after
     * that: how long the others have sent frames since
     */
    int64_t seen_at[MAX_INPUTS];
    int was_lost;               ///< lost since its last frame
    int64_t back_active;        ///< active at its first frame after that
    int ended;                  ///< its video has ended and is drained
    int status;                 ///< with this status
    int64_t status_pts;

    /* audio */
    AVAudioFifo *fifo;
    int64_t a_pos;              ///< output sample of the fifo's first one
    int a_ended;
    int a_status;               ///< the status its audio ended with
    /* the gain's ramp: from g0 at sample at to g1 over len */
    double g0, g1;
    int64_t g_at, g_len;
    int g_up;                   ///< sin-shaped up, else cos-shaped down
} PSInput;

/** A change of the audio's sources, at an output sample. */
typedef struct PSEvent {
    int64_t at;
    int64_t len;                ///< samples of the crossfade
    int to;                     ///< the input that is shown after it
} PSEvent;

typedef struct PolarSwitchContext {
    const AVClass *class;

    int nb_inputs;
    int audio;
    int map;
    int64_t duration;           ///< microseconds
    int64_t timeout;            ///< microseconds, 0: never lost
    int fallback;               ///< the input taken when the shown is lost
    int autoreturn;
    PORender render;            ///< the shaping options, masks and kernels

    PSInput in[MAX_INPUTS];
    AVRational tb;              ///< the video output's
    int64_t duration_pts;
    int64_t timeout_pts;
    int lost_shown;             ///< the shown input is lost: its frame held
    int return_to;              ///< the lost input autoreturn goes back to
    AVRational progress_step;
    int shown;                  ///< on show (the outgoing one in a transition)
    int incoming;               ///< the input a transition goes to, or -1
    int64_t start;              ///< the transition's, AV_NOPTS_VALUE: the
                                ///< next frame of the shown input starts it
    /**
     * the takes commands asked for, applied before the next step: a command
     * queued by time runs inside ff_inlink_consume_frame(), in the middle of
     * a step; -1 none; a cut first, then a switch
     */
    int cut_to, switch_to;
    int preview;                ///< the input a take without one goes to
    double progress;            ///< of the last output frame, 0 outside a
                                ///< transition
    /**
     * the shown input takes over the timeline at its next frame: after a
     * cut (HANDOVER_CUT, the audio cuts there too) or a transition
     */
    int handover;
    int waiting;                ///< the shown input's frame waits for output
    /**
     * the inputs that count were not asked in the last activation (held
     * back), or are not in this one (holding), for the lagging video and
     * audio inputs asked instead; one round for the video and the audio
     */
    int held_back, holding;
    AVFilterLink *asked[2];
    int audio_at_video;         ///< the audio waits for the video to go on
    int64_t last_out;           ///< the last output frame's pts
    int64_t out_end;            ///< and its end
    int out_ended;
    int out_status;             ///< the video output's final status
    enum AVSampleFormat sample_fmt; ///< FLTP or S16
    uint8_t *raw;               ///< an input's chunk as it is
    uint8_t *zeros;             ///< a chunk of silence
    float *mix[2];              ///< an input's chunk and the sum, planar

    /* audio */
    int sample_rate, channels;
    int64_t a_next;             ///< the next output sample, or AV_NOPTS_VALUE
    PSEvent events[MAX_EVENTS];
    int nb_events;
    int a_done;
} PolarSwitchContext;

#define OFFSET(x) offsetof(PolarSwitchContext, x)
#define FLAGS (AV_OPT_FLAG_FILTERING_PARAM | AV_OPT_FLAG_VIDEO_PARAM)
#define AFLAGS (FLAGS | AV_OPT_FLAG_AUDIO_PARAM)
#define TFLAGS (FLAGS | AV_OPT_FLAG_RUNTIME_PARAM)

static const AVOption polarswitch_options[] = {
    { "inputs", "number of inputs",
      OFFSET(nb_inputs), AV_OPT_TYPE_INT, { .i64 = 2 }, 2, MAX_INPUTS, FLAGS },
    { "audio", "each input has an audio pad after its video one, and the "
               "output one",
      OFFSET(audio), AV_OPT_TYPE_BOOL, { .i64 = 0 }, 0, 1, AFLAGS },
    { "map", "the input shown first",
      OFFSET(map), AV_OPT_TYPE_INT, { .i64 = 0 }, 0, MAX_INPUTS - 1, FLAGS },
    { "fallback", "the input shown when the shown one is lost (-1: none)",
      OFFSET(fallback), AV_OPT_TYPE_INT, { .i64 = -1 }, -1, MAX_INPUTS - 1, FLAGS },
    { "timeout", "how long an input may send no frame while another does "
                 "before it is lost (0: never)",
      OFFSET(timeout), AV_OPT_TYPE_DURATION, { .i64 = 1000000 }, 0,
      INT64_C(3600000000), FLAGS },
    { "autoreturn", "switch back to a lost input once it has sent frames "
                    "for the timeout again",
      OFFSET(autoreturn), AV_OPT_TYPE_BOOL, { .i64 = 0 }, 0, 1, FLAGS },
    PO_RENDER_CENTER_OPTIONS(PolarSwitchContext, TFLAGS),
    PO_DURATION_OPTION(OFFSET(duration), FLAGS),
    PO_RENDER_SHAPE_OPTIONS(PolarSwitchContext, FLAGS, TFLAGS),
    { NULL }
};

AVFILTER_DEFINE_CLASS(polarswitch);

static AVFilterLink *video_link(AVFilterContext *ctx, int i)
{
    const PolarSwitchContext *s = ctx->priv;
    return ctx->inputs[s->audio ? 2 * i : i];
}

static AVFilterLink *audio_link(AVFilterContext *ctx, int i)
{
    return ctx->inputs[2 * i + 1];
}

static double seconds(const PolarSwitchContext *s, int64_t ts)
{
    return ts * av_q2d(s->tb);
}

static int query_formats(const AVFilterContext *ctx,
                         AVFilterFormatsConfig **cfg_in,
                         AVFilterFormatsConfig **cfg_out)
{
    /* float for filters, s16 for what decoders and sources give */
    static const int sample_fmts[] = { AV_SAMPLE_FMT_FLTP, AV_SAMPLE_FMT_S16,
                                       -1 };
    const PolarSwitchContext *s = ctx->priv;
    AVFilterFormatsConfig *vout = PO_CFG_OUT(ctx, cfg_out, 0), *aout;
    AVFilterFormats *pix_fmts = NULL;
    int ret;

    /* one list for every pad of a kind: what they negotiate is common; each
     * is referenced by an output as it is made, which frees it if that
     * fails, and the output's reference frees it otherwise */
    if ((ret = ff_polaroverture_render_formats(&pix_fmts)) < 0 ||
        (ret = ff_formats_ref(pix_fmts, &vout->formats)) < 0)
        return ret;
    for (int i = 0; i < s->nb_inputs; i++) {
        int v = s->audio ? 2 * i : i;
        if ((ret = ff_formats_ref(vout->formats, &PO_CFG_IN(ctx, cfg_in, v)->formats)) < 0)
            return ret;
    }
    if (!s->audio)
        return 0;
    aout = PO_CFG_OUT(ctx, cfg_out, 1);
    if ((ret = ff_formats_ref(ff_make_format_list(sample_fmts), &aout->formats)) < 0 ||
        (ret = ff_formats_ref(ff_all_samplerates(), &aout->samplerates)) < 0 ||
        (ret = ff_channel_layouts_ref(ff_all_channel_layouts(),
                                      &aout->channel_layouts)) < 0)
        return ret;
    for (int i = 0; i < s->nb_inputs; i++) {
        AVFilterFormatsConfig *cfg = PO_CFG_IN(ctx, cfg_in, 2 * i + 1);
        if ((ret = ff_formats_ref(aout->formats, &cfg->formats)) < 0 ||
            (ret = ff_formats_ref(aout->samplerates, &cfg->samplerates)) < 0 ||
            (ret = ff_channel_layouts_ref(aout->channel_layouts,
                                          &cfg->channel_layouts)) < 0)
            return ret;
    }
    return 0;
}
PO_QUERY_FORMATS_CTX(query_formats)

static int config_video(AVFilterLink *outlink)
{
    AVFilterContext *ctx = outlink->src;
    PolarSwitchContext *s = ctx->priv;
    AVFilterLink *links[MAX_INPUTS];
    int ret;

    for (int i = 0; i < s->nb_inputs; i++) {
        links[i] = video_link(ctx, i);
        if (links[i]->w != links[0]->w || links[i]->h != links[0]->h) {
            av_log(ctx, AV_LOG_ERROR, "Input %d is %dx%d but input 0 is "
                   "%dx%d: all inputs must have the same size (insert a "
                   "scale filter)\n", i, links[i]->w, links[i]->h,
                   links[0]->w, links[0]->h);
            return AVERROR(EINVAL);
        }
    }
    outlink->w = links[0]->w;
    outlink->h = links[0]->h;
    outlink->time_base = s->tb =
        ff_polaroverture_time_base(links, s->nb_inputs);
    outlink->sample_aspect_ratio = links[s->map]->sample_aspect_ratio;
    ff_filter_link(outlink)->frame_rate =
        ff_polaroverture_frame_rate(links, s->nb_inputs);
    for (int i = 0; i < s->nb_inputs; i++) {
        ff_polaroverture_input_init(&s->in[i].v, links[i], s->in[i].name);
    }
    ret = ff_polaroverture_render_config(ctx, &s->render, outlink->w,
                                         outlink->h, outlink->format);
    if (ret < 0)
        return ret;
    s->progress_step = ff_polaroverture_progress_step(s->duration, s->tb);
    if ((ret = ff_polaroverture_ticks(ctx, "timeout", s->timeout, s->tb,
                                      &s->timeout_pts)) < 0)
        return ret;
    return ff_polaroverture_ticks(ctx, "duration", s->duration, s->tb,
                                  &s->duration_pts);
}

static void free_audio(PolarSwitchContext *s)
{
    av_freep(&s->raw);
    av_freep(&s->zeros);
    av_freep(&s->mix[0]);
    av_freep(&s->mix[1]);
    for (int i = 0; i < s->nb_inputs; i++) {
        av_audio_fifo_free(s->in[i].fifo);
        s->in[i].fifo = NULL;
    }
}

static int config_audio(AVFilterLink *outlink)
{
    AVFilterContext *ctx = outlink->src;
    PolarSwitchContext *s = ctx->priv;

    s->sample_rate = outlink->sample_rate;
    s->channels = outlink->ch_layout.nb_channels;
    if (s->channels > MAX_CHANNELS) {
        av_log(ctx, AV_LOG_ERROR, "The audio has %d channels; at most %d "
               "are mixed\n", s->channels, MAX_CHANNELS);
        return AVERROR(EINVAL);
    }
    outlink->time_base = (AVRational){ 1, s->sample_rate };
    s->sample_fmt = outlink->format;
    /* a graph configured again (ffmpeg reinitialises filters) keeps none of
     * the previous buffers */
    free_audio(s);
    s->raw   = av_malloc_array((size_t)s->channels * AUDIO_CHUNK, sizeof(float));
    s->zeros = av_calloc((size_t)s->channels * AUDIO_CHUNK, sizeof(float));
    for (int i = 0; i < 2; i++)
        s->mix[i] = av_malloc_array((size_t)s->channels * AUDIO_CHUNK,
                                    sizeof(*s->mix[i]));
    if (!s->raw || !s->zeros || !s->mix[0] || !s->mix[1])
        return AVERROR(ENOMEM);
    for (int i = 0; i < s->nb_inputs; i++) {
        s->in[i].fifo = av_audio_fifo_alloc(s->sample_fmt, s->channels,
                                            AUDIO_CHUNK);
        if (!s->in[i].fifo)
            return AVERROR(ENOMEM);
    }
    return 0;
}

static av_cold int init(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    int ret;

    if (s->map >= s->nb_inputs) {
        av_log(ctx, AV_LOG_ERROR, "Invalid map %d: there are inputs 0 to "
               "%d\n", s->map, s->nb_inputs - 1);
        return AVERROR(EINVAL);
    }
    if (s->fallback >= s->nb_inputs) {
        av_log(ctx, AV_LOG_ERROR, "Invalid fallback %d: there are inputs 0 "
               "to %d (-1: none)\n", s->fallback, s->nb_inputs - 1);
        return AVERROR(EINVAL);
    }
    for (int i = 0; i < s->nb_inputs; i++) {
        AVFilterPad pad = { .type = AVMEDIA_TYPE_VIDEO };

        if (!(pad.name = av_asprintf("in%d", i)) ||
            (ret = ff_append_inpad_free_name(ctx, &pad)) < 0)
            return pad.name ? ret : AVERROR(ENOMEM);
        if (s->audio) {
            pad.type = AVMEDIA_TYPE_AUDIO;
            if (!(pad.name = av_asprintf("in%d_audio", i)) ||
                (ret = ff_append_inpad_free_name(ctx, &pad)) < 0)
                return pad.name ? ret : AVERROR(ENOMEM);
        }
        snprintf(s->in[i].name, sizeof(s->in[i].name), "%d", i);
        s->in[i].a_pos = AV_NOPTS_VALUE;
        s->in[i].back_active = AV_NOPTS_VALUE;
        for (int j = 0; j < MAX_INPUTS; j++)
            s->in[i].seen_at[j] = AV_NOPTS_VALUE;
        s->in[i].g0 = s->in[i].g1 = i == s->map;
    }
    {
        AVFilterPad pad = { .name = "v", .type = AVMEDIA_TYPE_VIDEO,
                            .config_props = config_video };
        if ((ret = ff_append_outpad(ctx, &pad)) < 0)
            return ret;
    }
    if (s->audio) {
        AVFilterPad pad = { .name = "a", .type = AVMEDIA_TYPE_AUDIO,
                            .config_props = config_audio };
        if ((ret = ff_append_outpad(ctx, &pad)) < 0)
            return ret;
    }
    s->shown = s->map;
    s->incoming = -1;
    s->cut_to = s->switch_to = -1;
    s->preview = (s->map + 1) % s->nb_inputs;
    s->return_to = -1;
    s->start = AV_NOPTS_VALUE;
    s->last_out = AV_NOPTS_VALUE;
    s->a_next = AV_NOPTS_VALUE;
    s->render.a_name = "outgoing";
    return ff_polaroverture_render_init(ctx, &s->render);
}

static av_cold void uninit(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;

    ff_polaroverture_render_uninit(&s->render);
    free_audio(s);
    for (int i = 0; i < s->nb_inputs; i++)
        av_frame_free(&s->in[i].frame);
}

/* ---- the video ---- */

enum { HANDOVER_NONE, HANDOVER_CUT, HANDOVER_SWITCH };

/**
 * The output waits for input next's next frame. Inputs that are not
 * behind the output are not asked: the frames of ffmpeg's inputs (live
 * ones) are pushed and come unasked. Of the inputs that are behind, only
 * the one furthest behind is asked, and the shown one not in that round:
 * the sources of a filter graph give frames only when asked, and ffmpeg
 * reads the input asked most often, the first of a tie, so that two
 * asked at once kept the later one from ever running. A round in which
 * the lagging input has not answered (a pushed one that stalls) asks the
 * shown input too, at the next activation (a frame that came, or the
 * output's demand).
 */
static void request_all(AVFilterContext *ctx, int next, int force)
{
    PolarSwitchContext *s = ctx->priv;
    AVFilterLink *wanted = s->in[next].v.link;
    int lagging = -1;

    /* the video is asked for as the output asks for it (or the audio
     * waits for it): the audio's sources get their turn */
    if (!force && !ff_outlink_frame_wanted(ctx->outputs[0]))
        return;

    for (int i = 0; i < s->nb_inputs; i++) {
        const AVFrame *frame = s->in[i].frame;
        if (i == next || s->in[i].status || ff_inlink_queued_frames(s->in[i].v.link) ||
            (frame && frame->pts >= s->last_out))
            continue;
        /* no frame yet is furthest behind */
        if (lagging < 0 || (s->in[lagging].frame &&
                            (!frame || frame->pts < s->in[lagging].frame->pts)))
            lagging = i;
    }
    if (lagging >= 0) {
        ff_inlink_request_frame(s->in[lagging].v.link);
        if (!s->held_back) {
            s->holding  = 1;
            s->asked[0] = s->in[lagging].v.link;
            return;
        }
    }
    if (!s->in[next].status && !ff_inlink_queued_frames(wanted))
        ff_inlink_request_frame(wanted);
}

/** The time from one frame of input i to the next, in output ticks. */
static int64_t frame_step(PolarSwitchContext *s, int i)
{
    return ff_polaroverture_input_step(&s->in[i].v, s->tb);
}

/** The duration of frame of input i: its own, or else its input's step. */
static int64_t duration_of(PolarSwitchContext *s, int i, const AVFrame *frame)
{
    return PO_DURATION(frame) > 0 ? PO_DURATION(frame) : frame_step(s, i);
}

/** Whether input i has ended: its status taken and no frame left. */
static int input_ended(const PolarSwitchContext *s, int i)
{
    return s->in[i].status && !ff_inlink_queued_frames(s->in[i].v.link);
}

/**
 * Input i's frame was taken: from here its silence is measured by how far
 * the others go; for the others that waited for it, from here on too.
 */
static void note_arrival(PolarSwitchContext *s, int i, int64_t prev_pts)
{
    PSInput *in = &s->in[i];

    in->arrival = av_gettime_relative();
    if (prev_pts != AV_NOPTS_VALUE)
        in->active += FFMIN(in->v.last_pts - prev_pts, 2 * frame_step(s, i));
    for (int j = 0; j < s->nb_inputs; j++) {
        in->seen_at[j] = s->in[j].v.last_pts == AV_NOPTS_VALUE ? AV_NOPTS_VALUE :
                         s->in[j].active;
        if (s->in[j].seen_at[i] == AV_NOPTS_VALUE)
            s->in[j].seen_at[i] = in->active;
    }
    if (in->was_lost) {
        in->was_lost = 0;
        in->back_active = in->active;
    }
}

/**
 * How long (in output ticks) another input has sent frames since input i's
 * last frame. Measured by the others' own timestamps, so that inputs on
 * other clocks count the same.
 */
static int64_t silence_of(const PolarSwitchContext *s, int i, int *by)
{
    const PSInput *in = &s->in[i];
    int64_t most = 0;

    for (int j = 0; j < s->nb_inputs; j++) {
        const PSInput *other = &s->in[j];
        if (j == i || other->v.last_pts == AV_NOPTS_VALUE ||
            in->seen_at[j] == AV_NOPTS_VALUE || input_ended(s, j) ||
            other->active - in->seen_at[j] <= most)
            continue;
        most = other->active - in->seen_at[j];
        *by = j;
    }
    return most;
}

/**
 * Whether input i is lost: it has sent no frame while another sent the
 * timeout's worth of them, and for the timeout of real time (files read
 * faster than real time, one ahead of another, are not lost).
 */
static int input_lost(const PolarSwitchContext *s, int i)
{
    int by;

    return s->timeout_pts && !s->in[i].status && s->in[i].arrival &&
           av_gettime_relative() - s->in[i].arrival > s->timeout &&
           silence_of(s, i, &by) > s->timeout_pts;
}

/**
 * Whether input i's frame, rebased onto the output's timeline, stays within
 * the timeline unit's range, and its offset within twice that: no sum of
 * them overflows. Else it is refused, as the timeline unit refuses one.
 */
static int offset_in_range(AVFilterContext *ctx, int i, const AVFrame *frame)
{
    PolarSwitchContext *s = ctx->priv;
    POInput *v = &s->in[i].v;
    int64_t offset = s->in[i].offset;

    if (FFABS(offset) <= 2 * PO_MAX_TICKS &&
        FFABS(frame->pts + offset) <= PO_MAX_TICKS)
        return 1;
    snprintf(v->error, sizeof(v->error), ": its frame at %g s goes to %g s "
             "on the output, beyond the limit of %g s", seconds(s, frame->pts),
             (frame->pts + (double)offset) * av_q2d(s->tb),
             seconds(s, PO_MAX_TICKS));
    av_log(ctx, v->refuse_level, "%s%s\n", v->noun, v->error);
    return 0;
}

/**
 * Take the next video frame of input i into its frame slot, the one before
 * dropped; its status once it has ended. A frame that cannot be shown (no
 * timestamp, another size) ends the output if the input is shown; else it
 * is dropped, and the input cannot be switched to until a frame can.
 * @return 1 if taken, 0 if there is none, or an error
 */
static int take_video(AVFilterContext *ctx, int i)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *in = &s->in[i];
    AVFrame *frame;
    int64_t jump, pts, prev_pts;
    int ret;

    for (;;) {
        if ((ret = ff_inlink_consume_frame(in->v.link, &frame)) <= 0) {
            if (!ret && !in->status &&
                ff_inlink_acknowledge_status(in->v.link, &in->status, &pts))
                in->status_pts = av_rescale_q(pts, in->v.link->time_base, s->tb);
            return ret;
        }
        in->v.refuse_level = i == s->shown ? AV_LOG_ERROR :
                             in->refused   ? AV_LOG_DEBUG : AV_LOG_WARNING;
        prev_pts = in->v.last_pts;
        ret = ff_polaroverture_input_take(ctx, &in->v, frame, "", &jump);
        if (ret >= 0 && !offset_in_range(ctx, i, frame))
            ret = AVERROR(EINVAL);
        if (ret >= 0)
            break;
        av_frame_free(&frame);
        if (i == s->shown || ret != AVERROR(EINVAL))
            return ret;
        if (!in->refused)
            av_log(ctx, AV_LOG_WARNING, "Input %d is not shown: its frames "
                   "are dropped, and a switch to it refused, until one can "
                   "be shown\n", i);
        in->refused = 1;
    }
    if (in->refused)
        av_log(ctx, AV_LOG_WARNING, "Input %d: its frames can be shown "
               "again\n", i);
    in->refused = 0;
    note_arrival(s, i, prev_pts);
    frame->pts += in->offset;
    av_frame_free(&in->frame);
    in->frame = frame;
    return 1;
}

/** Whether input k cannot be taken to now, and why. */
static int cannot_take(const PolarSwitchContext *s, int k, char *why,
                       size_t size)
{
    int by = -1;
    int64_t silence = silence_of(s, k, &by);

    if (input_ended(s, k))
        snprintf(why, size, "input %d has ended", k);
    else if (input_lost(s, k))
        snprintf(why, size, "input %d is lost: no frame while input %d sent "
                 "%.3f s of them", k, by, seconds(s, silence));
    else if (s->in[k].refused)
        snprintf(why, size, "input %d%s", k, s->in[k].v.error);
    else if (!s->in[k].frame && !ff_inlink_queued_frames(s->in[k].v.link))
        snprintf(why, size, "input %d has no frame yet", k);
    else
        return 0;
    return 1;
}

/** Move input i's times on the output's timeline by delta, its audio too. */
static void rebase(PolarSwitchContext *s, int i, int64_t delta)
{
    PSInput *in = &s->in[i];

    in->offset += delta;
    if (in->frame)
        in->frame->pts += delta;
    if (in->a_pos != AV_NOPTS_VALUE && s->sample_rate)
        in->a_pos += av_rescale_q(delta, s->tb,
                                  (AVRational){ 1, s->sample_rate });
}

/**
 * Input i's frame is about to continue the output's timeline. Its own
 * timestamps are kept if it follows on within a frame and a half of the
 * last output frame; a frame behind it, but by less than CLOCK_APART_US,
 * is of an input on the same clock catching up, and is dropped; else (a
 * gap, or another clock) the input is rebased to follow on.
 * @return 0 if the frame is dropped (the next one follows on)
 */
static int follow_timeline(PolarSwitchContext *s, int i)
{
    PSInput *in = &s->in[i];
    int64_t step = frame_step(s, i), pts = in->frame->pts;
    int64_t apart = av_rescale_q(CLOCK_APART_US, AV_TIME_BASE_Q, s->tb);

    if (s->last_out == AV_NOPTS_VALUE ||
        (pts > s->last_out && pts <= s->last_out + step * 3 / 2))
        return 1;
    if (pts <= s->last_out && pts > s->last_out - apart)
        return 0;
    rebase(s, i, s->last_out + step - pts);
    return 1;
}

static void add_event(AVFilterContext *ctx, int64_t pts, int64_t len_us,
                      int to)
{
    PolarSwitchContext *s = ctx->priv;

    if (!s->audio)
        return;
    if (s->nb_events == MAX_EVENTS) {
        /* switches far faster than the audio follows: the oldest goes */
        memmove(s->events, s->events + 1,
                (MAX_EVENTS - 1) * sizeof(*s->events));
        s->nb_events--;
        av_log(ctx, AV_LOG_WARNING, "More than %d switches ahead of the "
               "audio: the audio skips one\n", MAX_EVENTS);
    }
    s->events[s->nb_events++] = (PSEvent){
        .at  = av_rescale_q(pts, s->tb, (AVRational){ 1, s->sample_rate }),
        .len = FFMAX(1, av_rescale(len_us, s->sample_rate, AV_TIME_BASE)),
        .to  = to,
    };
}

/** Whether a transition runs: its start is known. */
static int in_transition(const PolarSwitchContext *s)
{
    return s->incoming >= 0 && s->start != AV_NOPTS_VALUE;
}

/**
 * The tally of an output frame at its pts, in its metadata: what is on the
 * programme, the preview, and the transition with its progress.
 */
static int set_tally(PolarSwitchContext *s, AVFrame *frame)
{
    char value[32];
    int ret;

    s->progress = in_transition(s) ?
        av_clipd((frame->pts - s->start) * av_q2d(s->progress_step), 0, 1) : 0;
    snprintf(value, sizeof(value), "%d", s->shown);
    if ((ret = av_dict_set(&frame->metadata, "lavfi.polarswitch.program", value, 0)) < 0)
        return ret;
    snprintf(value, sizeof(value), "%d", s->preview);
    if ((ret = av_dict_set(&frame->metadata, "lavfi.polarswitch.preview", value, 0)) < 0)
        return ret;
    if (in_transition(s))
        snprintf(value, sizeof(value), "%d>%d", s->shown, s->incoming);
    else
        snprintf(value, sizeof(value), "none");
    if ((ret = av_dict_set(&frame->metadata, "lavfi.polarswitch.transition", value, 0)) < 0)
        return ret;
    snprintf(value, sizeof(value), "%.6f", s->progress);
    return av_dict_set(&frame->metadata, "lavfi.polarswitch.progress", value, 0);
}

/** Send frame (owned) stamped pts as the next output frame. */
static int output(AVFilterContext *ctx, AVFrame *frame, int64_t pts,
                  int64_t duration)
{
    PolarSwitchContext *s = ctx->priv;
    int ret;

    if (s->a_next == AV_NOPTS_VALUE && s->audio)
        s->a_next = av_rescale_q(pts, s->tb,
                                 (AVRational){ 1, s->sample_rate });
    /* ffmpeg starts its inputs at 0; a filter graph that it rebuilt
     * mid-stream starts later, and this instance knows nothing of the mix
     * its predecessor ran */
    if (s->last_out == AV_NOPTS_VALUE && seconds(s, pts) >= 1)
        av_log(ctx, AV_LOG_WARNING, "The output starts at %.3f s, showing "
               "input %d. If ffmpeg reconfigured the filter graph because an "
               "input changed size or format, the mix starts over here: keep "
               "the inputs constant with -reinit_filter 0 and scale, fps and "
               "format filters on each input\n", seconds(s, pts), s->shown);
    frame->pts = pts;
    PO_DURATION(frame) = duration;
    s->last_out = pts;
    s->out_end = pts + FFMAX(duration, 1);
    if ((ret = set_tally(s, frame)) < 0) {
        av_frame_free(&frame);
        return ret;
    }
    return ff_filter_frame(ctx->outputs[0], frame);
}

/**
 * Pass frame on by reference, stamped pts; a reference stays for the
 * input to hold if it ends.
 */
static int output_ref(AVFilterContext *ctx, const AVFrame *frame, int64_t pts,
                      int64_t duration)
{
    AVFrame *out = av_frame_clone(frame);

    if (!out)
        return AVERROR(ENOMEM);
    return output(ctx, out, pts, duration);
}

/**
 * Make the incoming input's frame slot hold its frame for the outgoing
 * frame at pts: the last at or before pts, by the live pairing rule.
 * @return 1 if it does, 0 if it must be waited for (requested)
 */
static int pair_incoming(AVFilterContext *ctx, int64_t pts, int outgoing_next)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *in = &s->in[s->incoming];
    AVFilterLink *link = in->v.link;
    int ret;

    for (;;) {
        if (in->frame && in->frame->pts >= pts)
            return 1;
        if (ff_inlink_queued_frames(link)) {
            const AVFrame *next = ff_inlink_peek_frame(link, 0);
            int64_t next_pts = av_rescale_q(next->pts, link->time_base, s->tb) +
                               in->v.shift + in->offset;
            if (in->frame && next_pts > pts)
                return 1;
            if ((ret = take_video(ctx, s->incoming)) < 0)
                return ret;
            continue;
        }
        if ((ret = take_video(ctx, s->incoming)) < 0)
            return ret;
        if (in->frame &&
            ff_polaroverture_pair_now(in->frame->pts, PO_DURATION(in->frame),
                                      pts, outgoing_next, !!in->status))
            return 1;
        if (!in->status && ff_outlink_frame_wanted(ctx->outputs[0]))
            ff_inlink_request_frame(link);
        return 0;
    }
}

/** A frame of the transition: the outgoing frame a at time pts. */
static int output_transition(AVFilterContext *ctx, const AVFrame *a,
                             int64_t pts, int64_t duration)
{
    PolarSwitchContext *s = ctx->priv;
    AVFrame *out;
    int ret;

    ret = ff_polaroverture_render_frame(ctx, &s->render, a,
                                        s->in[s->incoming].frame,
                                        pts - s->start, s->duration_pts,
                                        s->progress_step, &out);
    if (ret < 0)
        return ret;
    return output(ctx, out, pts, duration);
}

/**
 * Start the transition at the output time pts. An incoming input far ahead
 * of the outgoing one's clock is rebased onto it (its first frame would be
 * paired all through); one behind is paired by the live rule, its newest
 * frame, or catches up if it is a source of the graph.
 */
static void start_transition(AVFilterContext *ctx, int64_t pts)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *in = &s->in[s->incoming];
    int64_t apart = av_rescale_q(CLOCK_APART_US, AV_TIME_BASE_Q, s->tb);

    if (in->frame && in->frame->pts - pts > apart)
        rebase(s, s->incoming, pts - in->frame->pts);
    s->start = pts;
    add_event(ctx, pts, s->duration, s->incoming);
    av_log(ctx, AV_LOG_VERBOSE, "Switch from input %d to %d at %.3f s\n",
           s->shown, s->incoming, seconds(s, pts));
}

/** The incoming input is shown from its next frame on. */
static void end_transition(PolarSwitchContext *s)
{
    PSInput *in = &s->in[s->incoming];

    s->shown      = s->incoming;
    s->incoming   = -1;
    s->start      = AV_NOPTS_VALUE;
    s->handover   = HANDOVER_SWITCH;
    s->lost_shown = 0;
    /* a frame it has that was not output yet comes first */
    s->waiting  = in->frame && in->frame->pts > s->last_out;
}

/**
 * The input whose next frame moves the video on: the shown one; once it
 * has ended or is lost, the incoming one or the first that goes on (the
 * incoming one's last frame is then held); -1 if none.
 */
static int video_driver(const PolarSwitchContext *s)
{
    if (!input_ended(s, s->shown) && !s->lost_shown)
        return s->shown;
    if (s->incoming >= 0 && !input_ended(s, s->incoming) &&
        !input_lost(s, s->incoming))
        return s->incoming;
    for (int i = 0; i < s->nb_inputs; i++)
        if (!input_ended(s, i) && !input_lost(s, i) &&
            (i != s->shown || !s->lost_shown))
            return i;
    for (int i = 0; i < s->nb_inputs; i++)
        if (!input_ended(s, i))
            return i;
    return -1;
}

/** Every input has ended: so does the output, with the status of an error. */
static int finish(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    int status = AVERROR_EOF;

    for (int i = 0; i < s->nb_inputs; i++)
        if (s->in[i].status != AVERROR_EOF)
            status = s->in[i].status;
    s->out_ended = 1;
    s->out_status = status;
    ff_outlink_set_status(ctx->outputs[0], status,
                          s->last_out == AV_NOPTS_VALUE ? 0 : s->out_end);
    return 0;
}

/**
 * The shown input has ended: its last frame is held, timed by the frames
 * of the incoming input, or else of the first input that goes on.
 */
static int step_held(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    const AVFrame *held = s->in[s->shown].frame;
    int pacer = video_driver(s), ret;
    int64_t pts;

    if (pacer < 0)
        return finish(ctx);
    if (!held) {
        /* nothing to hold: the first frame of another input takes over */
        s->shown = pacer;
        s->incoming = -1;
        s->handover = HANDOVER_SWITCH;
        return 1;
    }
    /* for a lost input, the pacer's newest frame may not be out yet (it
     * was taken while the shown input was not lost yet) */
    if (s->lost_shown && s->in[pacer].frame &&
        s->in[pacer].frame->pts > s->last_out)
        ret = 1;
    else
        ret = take_video(ctx, pacer);
    if (ret <= 0) {
        /* it may have just ended: then look again */
        if (!ret && s->in[pacer].status)
            return 1;
        if (!ret)
            request_all(ctx, pacer, 0);
        return ret;
    }
    pts = s->in[pacer].frame->pts;
    if (s->incoming < 0) {
        /* a lost input's gap is real time, kept; an ended input's next
         * frames follow on */
        if (s->lost_shown ? pts <= s->last_out : !follow_timeline(s, pacer))
            return 1;
        pts = s->in[pacer].frame->pts;
        return output_ref(ctx, held, pts,
                          duration_of(s, pacer, s->in[pacer].frame));
    }
    if (pts <= s->last_out)
        return 1;
    if (s->start == AV_NOPTS_VALUE)
        start_transition(ctx, pts);
    if (pts - s->start >= s->duration_pts) {
        end_transition(s);
        return 1;
    }
    ret = output_transition(ctx, held, pts,
                            duration_of(s, pacer, s->in[pacer].frame));
    return ret < 0 ? ret : 1;
}

/**
 * The shown input is lost: its last frame is held (by step_held()), and a
 * transition goes to the fallback if there is one to go to.
 */
static void lose_shown(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    char why[256];
    int by = -1;
    int64_t silence = silence_of(s, s->shown, &by);

    if (s->lost_shown)
        return;
    s->lost_shown = 1;
    s->in[s->shown].was_lost = 1;
    s->in[s->shown].back_active = AV_NOPTS_VALUE;
    av_log(ctx, AV_LOG_WARNING, "Input %d, shown, is lost: no frame while "
           "input %d sent %.3f s of them; its last frame is held\n", s->shown,
           by, seconds(s, silence));
    if (s->fallback < 0 || s->fallback == s->shown || s->incoming >= 0)
        return;
    if (cannot_take(s, s->fallback, why, sizeof(why))) {
        av_log(ctx, AV_LOG_WARNING, "The fallback cannot be switched to: "
               "%s\n", why);
        return;
    }
    av_log(ctx, AV_LOG_WARNING, "Switch to the fallback, input %d\n",
           s->fallback);
    s->return_to = s->shown;
    s->incoming  = s->fallback;
    s->start     = AV_NOPTS_VALUE;
}

/**
 * autoreturn: back to the input lost from once it has sent frames for the
 * timeout again, if nothing else was taken since.
 */
static void auto_return(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *in;

    if (!s->autoreturn || s->return_to < 0 || s->incoming >= 0 ||
        s->cut_to >= 0 || s->switch_to >= 0)
        return;
    in = &s->in[s->return_to];
    if (input_ended(s, s->return_to)) {
        s->return_to = -1;
        return;
    }
    if (input_lost(s, s->return_to)) {
        in->was_lost = 1;
        in->back_active = AV_NOPTS_VALUE;
        return;
    }
    if (in->back_active == AV_NOPTS_VALUE ||
        in->active - in->back_active < s->timeout_pts)
        return;
    av_log(ctx, AV_LOG_WARNING, "Input %d sends frames again: switch back "
           "to it\n", s->return_to);
    s->switch_to = s->return_to;
    s->return_to = -1;
}

/**
 * Apply the takes the commands asked for since the last step: the one
 * place where they change what is shown. One that can no longer be made
 * (its input ended meanwhile) is dropped.
 */
static void apply_takes(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    int cut, to;
    char why[256];

    auto_return(ctx);
    cut = s->cut_to;
    to  = s->switch_to;
    s->cut_to = s->switch_to = -1;
    if (cut >= 0 && cannot_take(s, cut, why, sizeof(why))) {
        av_log(ctx, AV_LOG_WARNING, "The cut to input %d is dropped: %s\n",
               cut, why);
    } else if (cut >= 0) {
        s->incoming   = -1;
        s->start      = AV_NOPTS_VALUE;
        s->lost_shown = 0;
        s->shown      = cut;
        s->handover = HANDOVER_CUT;
        s->waiting  = !!s->in[cut].frame;
    }
    if (to < 0 || to == s->shown || s->incoming >= 0)
        return;
    if (cannot_take(s, to, why, sizeof(why))) {
        av_log(ctx, AV_LOG_WARNING, "The switch to input %d is dropped: "
               "%s\n", to, why);
        return;
    }
    s->incoming = to;
    s->start    = AV_NOPTS_VALUE;
}

/**
 * Move the video on by a frame of the shown input, the outgoing one in a
 * transition.
 * @return 1 if it moved, 0 if it waits for input, or an error
 */
static int step_video(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *shown;
    const AVFrame *frame;
    int ret;

    apply_takes(ctx);
    shown = &s->in[s->shown];
    if (!s->waiting) {
        if ((ret = take_video(ctx, s->shown)) < 0)
            return ret;
        if (!ret) {
            if (input_ended(s, s->shown))
                return step_held(ctx);
            if (s->lost_shown || input_lost(s, s->shown)) {
                lose_shown(ctx);
                return step_held(ctx);
            }
            request_all(ctx, s->shown, 0);
            return 0;
        }
        if (s->lost_shown) {
            /* back: its frames follow on from the frames held meanwhile */
            av_log(ctx, AV_LOG_WARNING, "Input %d, shown, sends frames "
                   "again\n", s->shown);
            s->lost_shown = 0;
            if (!s->handover)
                s->handover = HANDOVER_SWITCH;
        }
        s->waiting = 1;
    }
    frame = shown->frame;

    if (s->handover) {
        if (!follow_timeline(s, s->shown)) {
            s->waiting = 0;
            return 1;
        }
        if (s->handover == HANDOVER_CUT) {
            add_event(ctx, frame->pts, CUT_FADE_US, s->shown);
            av_log(ctx, AV_LOG_VERBOSE, "Cut to input %d at %.3f s\n",
                   s->shown, seconds(s, frame->pts));
        }
        s->handover = HANDOVER_NONE;
    }
    if (frame->pts <= s->last_out) {
        av_log(ctx, AV_LOG_DEBUG, "Input %d: a frame at %.3f s, not after "
               "the last output frame, dropped\n", s->shown,
               seconds(s, frame->pts));
        s->waiting = 0;
        return 1;
    }
    if (s->incoming < 0) {
        s->waiting = 0;
        ret = output_ref(ctx, frame, frame->pts,
                         duration_of(s, s->shown, frame));
        return ret < 0 ? ret : 1;
    }

    if (s->start == AV_NOPTS_VALUE)
        start_transition(ctx, frame->pts);
    if (frame->pts - s->start >= s->duration_pts) {
        end_transition(s);
        return 1;
    }
    ret = pair_incoming(ctx, frame->pts,
                        ff_inlink_queued_frames(shown->v.link) > 0 ||
                        shown->status);
    if (ret <= 0)
        return ret;
    s->waiting = 0;
    ret = output_transition(ctx, frame, frame->pts,
                            duration_of(s, s->shown, frame));
    return ret < 0 ? ret : 1;
}

/**
 * The inputs not on show: their frames are taken as they arrive and all
 * but the newest dropped, so that no source backs up.
 */
static int drain_others(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    int ret;

    for (int i = 0; i < s->nb_inputs; i++) {
        if (i == s->shown || i == s->incoming)
            continue;
        while ((ret = take_video(ctx, i)) > 0)
            ;
        if (ret < 0)
            return ret;
    }
    return 0;
}

/* ---- the audio ---- */

static double gain_at(const PSInput *in, int64_t n)
{
    double p;

    if (n < in->g_at)
        return in->g0;
    if (n >= in->g_at + in->g_len)
        return in->g1;
    p = (double)(n - in->g_at) / in->g_len;
    /* equal power: cos down, sin up */
    return in->g_up ? in->g0 + (1 - in->g0) * sin(p * M_PI_2)
                    : in->g0 * cos(p * M_PI_2);
}

/** From sample ev->at, the audio goes to input ev->to over ev->len. */
static void apply_event(PolarSwitchContext *s, const PSEvent *ev)
{
    for (int i = 0; i < s->nb_inputs; i++) {
        PSInput *in = &s->in[i];
        double g = gain_at(in, ev->at);

        in->g0    = g;
        in->g1    = i == ev->to;
        in->g_at  = ev->at;
        in->g_len = ev->len;
        in->g_up  = i == ev->to;
    }
}

/** Write n samples of silence to a fifo. */
/**
 * The planes of a chunk at buf in the audio's format: a plane a channel
 * (FLTP), or one for all (S16).
 */
static void chunk_planes(const PolarSwitchContext *s, uint8_t *buf,
                         void **planes)
{
    for (int c = 0; c < s->channels; c++)
        planes[c] = s->sample_fmt == AV_SAMPLE_FMT_FLTP ?
                    buf + (size_t)c * AUDIO_CHUNK * sizeof(float) : buf;
}

static int write_silence(PolarSwitchContext *s, AVAudioFifo *fifo, int64_t n)
{
    while (n > 0) {
        int k = FFMIN(n, AUDIO_CHUNK);
        void *planes[MAX_CHANNELS];

        chunk_planes(s, s->zeros, planes);
        if (av_audio_fifo_write(fifo, planes, k) < k)
            return AVERROR(ENOMEM);
        n -= k;
    }
    return 0;
}

/**
 * Take input i's audio into its fifo, at its place on the output's
 * timeline: contiguous through jitter and jumps back, a gap forward is
 * silence.
 */
static int take_audio(AVFilterContext *ctx, int i)
{
    PolarSwitchContext *s = ctx->priv;
    PSInput *in = &s->in[i];
    AVFilterLink *link = audio_link(ctx, i);
    const AVRational rate = { 1, s->sample_rate };
    const int64_t gap = av_rescale(AUDIO_GAP_US, s->sample_rate, AV_TIME_BASE);
    const int64_t ahead = av_rescale(AUDIO_AHEAD_US, s->sample_rate,
                                     AV_TIME_BASE);
    AVFrame *frame;
    int64_t pts;
    int ret, status;

    while ((ret = ff_inlink_consume_frame(link, &frame)) > 0) {
        int64_t pos = av_rescale_q(frame->pts, link->time_base, rate) +
                      av_rescale_q(in->offset, s->tb, rate);
        int64_t end = in->a_pos + av_audio_fifo_size(in->fifo);

        if (in->a_pos == AV_NOPTS_VALUE || frame->pts == AV_NOPTS_VALUE) {
            if (in->a_pos == AV_NOPTS_VALUE)
                in->a_pos = frame->pts == AV_NOPTS_VALUE ? 0 : pos;
        } else if (pos - end > gap) {
            ret = write_silence(s, in->fifo, FFMIN(pos - end, ahead));
            if (ret < 0) {
                av_frame_free(&frame);
                return ret;
            }
        }
        ret = av_audio_fifo_write(in->fifo, (void **)frame->extended_data,
                                  frame->nb_samples);
        av_frame_free(&frame);
        if (ret < 0)
            return ret;
        /* bounded: what runs this far ahead goes */
        if (av_audio_fifo_size(in->fifo) > ahead) {
            int64_t drop = av_audio_fifo_size(in->fifo) - ahead;
            av_audio_fifo_drain(in->fifo, drop);
            in->a_pos += drop;
        }
    }
    if (ret < 0)
        return ret;
    if (!in->a_ended && ff_inlink_acknowledge_status(link, &status, &pts)) {
        in->a_ended = 1;
        in->a_status = status;
    }
    return 0;
}

/** Drop input i's audio before the output's next sample. */
static void drop_audio(PolarSwitchContext *s, int i)
{
    PSInput *in = &s->in[i];
    int64_t old;

    if (in->a_pos == AV_NOPTS_VALUE || in->a_pos >= s->a_next)
        return;
    old = FFMIN(s->a_next - in->a_pos, av_audio_fifo_size(in->fifo));
    av_audio_fifo_drain(in->fifo, old);
    in->a_pos = av_audio_fifo_size(in->fifo) ? in->a_pos + old : s->a_next;
}

/** Whether input i's audio counts in samples [a, b). */
static int audio_counts(const PSInput *in, int64_t a, int64_t b)
{
    return gain_at(in, a) > 0 || gain_at(in, b - 1) > 0;
}

/**
 * Ask for the audio up to sample need, as request_all() does for the
 * video: the input furthest behind of those that do not count is asked
 * first; those that count once it has answered (or has not, in a round).
 */
static void request_audio(AVFilterContext *ctx, int64_t need)
{
    PolarSwitchContext *s = ctx->priv;

    for (int pass = 0; pass < 2; pass++) {
        int64_t least = INT64_MAX;
        int lagging = -1;

        for (int i = 0; i < s->nb_inputs; i++) {
            const PSInput *in = &s->in[i];
            AVFilterLink *link = audio_link(ctx, i);
            int64_t have = in->a_pos == AV_NOPTS_VALUE ? INT64_MIN :
                           in->a_pos + av_audio_fifo_size(in->fifo);

            if (in->a_ended || ff_inlink_queued_frames(link) || have >= need ||
                audio_counts(in, s->a_next, need) != pass)
                continue;
            if (pass) {
                ff_inlink_request_frame(link);
            } else if (have < least) {
                least   = have;
                lagging = i;
            }
        }
        if (lagging >= 0) {
            ff_inlink_request_frame(audio_link(ctx, lagging));
            if (!s->held_back) {
                s->holding  = 1;
                s->asked[1] = audio_link(ctx, lagging);
                return;
            }
        }
    }
}

/**
 * Output the audio, in chunks, as far as the video has gone: the inputs
 * mixed by their gains, where the inputs that count have their audio there
 * (or have ended, or lag too far behind: silence).
 * @return 1 if a chunk was sent, 0 if none can be, or an error
 */
static int step_audio(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[1];
    const int64_t lag = av_rescale(AUDIO_LAG_US, s->sample_rate, AV_TIME_BASE);
    int64_t gate, n;
    void *planes[MAX_CHANNELS];
    AVFrame *out;
    int ret;

    /* the audio starts with the video */
    s->audio_at_video = s->a_next == AV_NOPTS_VALUE;
    if (s->audio_at_video || s->a_done)
        return 0;
    gate = av_rescale_q(s->out_end, s->tb, (AVRational){ 1, s->sample_rate });
    n = FFMIN(AUDIO_CHUNK, gate - s->a_next);
    s->audio_at_video = n <= 0 || (n < AUDIO_CHUNK && !s->out_ended);
    if (s->audio_at_video)
        return 0;
    /* all that are due: two switches on one frame must not leave n = 0 */
    while (s->nb_events && s->events[0].at <= s->a_next) {
        apply_event(s, &s->events[0]);
        memmove(s->events, s->events + 1, --s->nb_events * sizeof(*s->events));
    }
    if (s->nb_events)
        n = FFMIN(n, s->events[0].at - s->a_next);
    for (int i = 0; i < s->nb_inputs; i++) {
        const PSInput *in = &s->in[i];
        int64_t have;

        if (!audio_counts(in, s->a_next, s->a_next + n))
            continue;
        have = in->a_pos == AV_NOPTS_VALUE ? s->a_next :
               in->a_pos + av_audio_fifo_size(in->fifo);
        if (have < s->a_next + n && !in->a_ended && gate - have <= lag) {
            request_audio(ctx, s->a_next + n);
            return 0;
        }
    }

    out = ff_get_audio_buffer(outlink, n);
    if (!out)
        return AVERROR(ENOMEM);
    memset(s->mix[1], 0, (size_t)s->channels * AUDIO_CHUNK * sizeof(float));
    for (int i = 0; i < s->nb_inputs; i++) {
        PSInput *in = &s->in[i];
        int64_t lead, k;

        drop_audio(s, i);
        if (!audio_counts(in, s->a_next, s->a_next + n))
            continue;
        if (in->a_pos == AV_NOPTS_VALUE)
            continue;
        /* silence before its audio starts, and after what there is */
        lead = FFMIN(n, in->a_pos - s->a_next);
        k = FFMIN(n - lead, av_audio_fifo_size(in->fifo));
        if (k <= 0)
            continue;
        chunk_planes(s, s->raw, planes);
        if (av_audio_fifo_peek(in->fifo, planes, k) < k) {
            av_frame_free(&out);
            return AVERROR_BUG;
        }
        for (int c = 0; c < s->channels; c++) {
            float *dst = s->mix[0] + (size_t)c * AUDIO_CHUNK;
            if (s->sample_fmt == AV_SAMPLE_FMT_FLTP)
                memcpy(dst, planes[c], k * sizeof(float));
            else
                for (int j = 0; j < k; j++)
                    dst[j] = ((const int16_t *)s->raw)[j * s->channels + c] *
                             (1.0f / 32768);
        }
        for (int j = 0; j < k; j++) {
            float g = gain_at(in, s->a_next + lead + j);
            for (int c = 0; c < s->channels; c++) {
                /* two statements, each rounded to float: the same sums
                 * with x87's excess precision and where a * b + c would be
                 * contracted into an FMA */
                float part = g * s->mix[0][(size_t)c * AUDIO_CHUNK + j];
                s->mix[1][(size_t)c * AUDIO_CHUNK + lead + j] += part;
            }
        }
    }
    for (int c = 0; c < s->channels; c++) {
        const float *sum = s->mix[1] + (size_t)c * AUDIO_CHUNK;
        if (s->sample_fmt == AV_SAMPLE_FMT_FLTP)
            memcpy(out->extended_data[c], sum, n * sizeof(float));
        else
            for (int j = 0; j < n; j++)
                ((int16_t *)out->data[0])[j * s->channels + c] =
                    av_clip_int16(lrintf(sum[j] * 32768));
    }
    out->pts = s->a_next;
    s->a_next += n;
    for (int i = 0; i < s->nb_inputs; i++)
        drop_audio(s, i);
    ret = ff_filter_frame(outlink, out);
    return ret < 0 ? ret : 1;
}

/**
 * The audio output's final status: the video's error, or else an audio
 * input's (which did not stop the show: that input was silence since), or
 * else EOF.
 */
static int audio_status(const PolarSwitchContext *s)
{
    if (s->out_status < 0 && s->out_status != AVERROR_EOF)
        return s->out_status;
    for (int i = 0; i < s->nb_inputs; i++)
        if (s->in[i].a_status < 0 && s->in[i].a_status != AVERROR_EOF)
            return s->in[i].a_status;
    return AVERROR_EOF;
}

/* ---- the filter ---- */

static int step_all(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    AVFilterLink *vout = ctx->outputs[0];
    AVFilterLink *aout = s->audio ? ctx->outputs[1] : NULL;
    int status = s->out_ended ? 0 : ff_outlink_get_status(vout), ret, next;

    /* the video output closed downstream (its status, not one of ours):
     * so is everything */
    if (status) {
        for (int i = 0; i < ctx->nb_inputs; i++)
            ff_inlink_set_status(ctx->inputs[i], status);
        if (aout)
            ff_outlink_set_status(aout, status, s->a_next == AV_NOPTS_VALUE ?
                                                0 : s->a_next);
        return 0;
    }
    if (aout && !s->a_done && (status = ff_outlink_get_status(aout))) {
        s->a_done = 1;
        for (int i = 0; i < s->nb_inputs; i++)
            ff_inlink_set_status(audio_link(ctx, i), status);
    }

    while (!s->out_ended && (ret = step_video(ctx)) > 0)
        ;
    if (!s->out_ended && (ret < 0 || (ret = drain_others(ctx)) < 0))
        return ret;
    /* the frames just taken from the others may make the shown input lost */
    if (!s->out_ended && !s->lost_shown && input_lost(s, s->shown)) {
        while (!s->out_ended && (ret = step_video(ctx)) > 0)
            ;
        if (ret < 0)
            return ret;
    }

    if (aout && !s->a_done) {
        for (int i = 0; i < s->nb_inputs; i++)
            if ((ret = take_audio(ctx, i)) < 0)
                return ret;
        while ((ret = step_audio(ctx)) > 0)
            ;
        if (ret < 0)
            return ret;
        if (s->out_ended && (s->a_next == AV_NOPTS_VALUE ||
                             s->a_next >= av_rescale_q(s->out_end, s->tb,
                                          (AVRational){ 1, s->sample_rate }))) {
            ff_outlink_set_status(aout, audio_status(s), s->a_next ==
                                  AV_NOPTS_VALUE ? 0 : s->a_next);
            s->a_done = 1;
        }
    }

    /* the audio has caught up with the video: the video is asked for */
    if (!s->out_ended && aout && ff_outlink_frame_wanted(aout) &&
        s->audio_at_video && !ff_outlink_frame_wanted(vout) &&
        (next = video_driver(s)) >= 0)
        request_all(ctx, next, 1);
    return 0;
}

static int activate(AVFilterContext *ctx)
{
    PolarSwitchContext *s = ctx->priv;
    int ret;

    /* a lagging input that answered ends the round: the next may hold */
    for (int i = 0; i < 2; i++)
        if (s->asked[i] && ff_inlink_queued_frames(s->asked[i]))
            s->held_back = 0;
    s->asked[0] = s->asked[1] = NULL;
    ret = step_all(ctx);

    /* a round held back: the next activation asks the inputs that count
     * (not a ready of our own: ffmpeg must first read the lagging input) */
    s->held_back = s->holding;
    s->holding   = 0;
    return ret;
}

/** Refuse a command, saying why in the log and in its reply. */
static int refuse(AVFilterContext *ctx, char *res, int res_len,
                  const char *cmd, const char *args, const char *why)
{
    av_log(ctx, AV_LOG_ERROR, "Command '%s %s' refused: %s\n", cmd,
           args ? args : "", why);
    if (res && res_len > 0)
        av_strlcpy(res, why, res_len);
    return AVERROR(EINVAL);
}

/** The input shown once the takes asked for are applied. */
static int next_shown(const PolarSwitchContext *s)
{
    return s->cut_to >= 0 ? s->cut_to : s->shown;
}

/** The input a transition goes to once they are, or -1. */
static int next_incoming(const PolarSwitchContext *s)
{
    if (s->switch_to >= 0)
        return s->switch_to;
    return s->cut_to >= 0 ? -1 : s->incoming;
}

/** An input's number in a command's argument, or a refusal. */
static int parse_input(AVFilterContext *ctx, const char *cmd, const char *args,
                       char *res, int res_len)
{
    const PolarSwitchContext *s = ctx->priv;
    char why[64], *end = NULL;
    long k = args ? strtol(args, &end, 10) : -1;

    if (!args || end == args || (*end && !av_isspace(*end)) || k < 0 ||
        k >= s->nb_inputs) {
        snprintf(why, sizeof(why), "expected an input from 0 to %d",
                 s->nb_inputs - 1);
        return refuse(ctx, res, res_len, cmd, args, why);
    }
    return k;
}

static int preview_command(AVFilterContext *ctx, const char *cmd,
                           const char *args, char *res, int res_len)
{
    PolarSwitchContext *s = ctx->priv;
    int k = parse_input(ctx, cmd, args, res, res_len);

    if (k < 0)
        return k;
    s->preview = k;
    return 0;
}

/** A JSON number of seconds with millisecond precision, or null. */
static void json_seconds(AVBPrint *bp, const char *key, int known, double t)
{
    if (known)
        av_bprintf(bp, "\"%s\":%.3f", key, t);
    else
        av_bprintf(bp, "\"%s\":null", key);
}

/**
 * The status, one line of JSON (doc/polarswitch.texi has its schema):
 * the programme, the preview, the transition, and each input's state.
 */
static int status_command(AVFilterContext *ctx, char *res, int res_len)
{
    PolarSwitchContext *s = ctx->priv;
    const int64_t now = av_gettime_relative();
    const int to = next_incoming(s);
    AVBPrint bp;
    int ret = 0;

    av_bprint_init(&bp, 0, AV_BPRINT_SIZE_UNLIMITED);
    av_bprintf(&bp, "{\"program\":%d,\"preview\":%d,\"transition\":",
               next_shown(s), s->preview);
    if (to < 0) {
        av_bprintf(&bp, "null");
    } else {
        const int started = s->switch_to < 0 && s->start != AV_NOPTS_VALUE;
        av_bprintf(&bp, "{\"from\":%d,\"to\":%d,\"p\":%.3f,", next_shown(s), to,
                   started ? s->progress : 0);
        json_seconds(&bp, "start", started, started ? seconds(s, s->start) : 0);
        av_bprintf(&bp, ",");
        json_seconds(&bp, "end", started, started ?
                     seconds(s, s->start + s->duration_pts) : 0);
        av_bprintf(&bp, "}");
    }
    av_bprintf(&bp, ",\"inputs\":[");
    for (int i = 0; i < s->nb_inputs; i++) {
        const PSInput *in = &s->in[i];
        const AVFilterLink *link = in->v.link;
        const AVRational rate = ff_filter_link((AVFilterLink *)link)->frame_rate;
        const int seen = in->arrival > 0, ended = input_ended(s, i);

        av_bprintf(&bp, "%s{\"alive\":%s,", i ? "," : "",
                   seen && !ended && !input_lost(s, i) &&
                   now - in->arrival <= ALIVE_US ? "true" : "false");
        json_seconds(&bp, "age", seen, (now - in->arrival) / 1e6);
        av_bprintf(&bp, ",\"ended\":%s,\"width\":%d,\"height\":%d,\"rate\":",
                   ended ? "true" : "false", in->frame ? in->frame->width : link->w,
                   in->frame ? in->frame->height : link->h);
        if (rate.num > 0 && rate.den > 0)
            av_bprintf(&bp, "%.3f", av_q2d(rate));
        else
            av_bprintf(&bp, "null");
        av_bprintf(&bp, ",\"audio\":%s}", s->audio && !in->a_ended ? "true" : "false");
    }
    av_bprintf(&bp, "]}");
    if (!av_bprint_is_complete(&bp)) {
        ret = AVERROR(ENOMEM);
    } else if (!res || bp.len >= (unsigned)res_len) {
        char why[96];
        snprintf(why, sizeof(why), "the status takes %u bytes, the reply has "
                 "room for %d", bp.len + 1, res ? res_len : 0);
        ret = refuse(ctx, res, res_len, "status", NULL, why);
        ret = AVERROR(ENOSPC);
    } else {
        memcpy(res, bp.str, bp.len + 1);
    }
    av_bprint_finalize(&bp, NULL);
    return ret;
}

static int switch_command(AVFilterContext *ctx, const char *cmd,
                          const char *args, char *res, int res_len)
{
    PolarSwitchContext *s = ctx->priv;
    const int cut = !strcmp(cmd, "cut");
    const int from = next_shown(s), to = next_incoming(s);
    char why[256];
    int k;

    /* without an input, as on a mixer: to the preview */
    if (!args || !*args)
        k = s->preview;
    else if ((k = parse_input(ctx, cmd, args, res, res_len)) < 0)
        return k;
    if (to >= 0 && !cut) {
        if (s->switch_to >= 0 || s->start == AV_NOPTS_VALUE)
            snprintf(why, sizeof(why), "a transition from input %d to %d "
                     "starts at the next frame", from, to);
        else
            snprintf(why, sizeof(why), "a transition from input %d to %d "
                     "runs until %.3f s", from, to,
                     seconds(s, s->start + s->duration_pts));
        return refuse(ctx, res, res_len, cmd, args, why);
    }
    if (k == from) {
        snprintf(why, sizeof(why), "input %d is already shown", k);
        return refuse(ctx, res, res_len, cmd, args, why);
    }
    if (cannot_take(s, k, why, sizeof(why)))
        return refuse(ctx, res, res_len, cmd, args, why);

    /* the operator's take: no automatic one back */
    s->return_to = -1;
    /* the programme taken from goes to the preview, as on a mixer */
    if (k == s->preview)
        s->preview = from;
    /* only asked for here: the next step takes it (apply_takes()) */
    if (cut) {
        s->cut_to    = k;
        s->switch_to = -1;
    } else {
        s->switch_to = k;
    }
    ff_filter_set_ready(ctx, 100);
    return 0;
}

static int process_command(AVFilterContext *ctx, const char *cmd,
                           const char *args, char *res, int res_len, int flags)
{
    PolarSwitchContext *s = ctx->priv;

    if (!strcmp(cmd, "switch") || !strcmp(cmd, "cut"))
        return switch_command(ctx, cmd, args, res, res_len);
    if (!strcmp(cmd, "preview"))
        return preview_command(ctx, cmd, args, res, res_len);
    if (!strcmp(cmd, "status"))
        return status_command(ctx, res, res_len);
    return ff_polaroverture_render_command(ctx, &s->render,
                                           "switch, cut, preview, status, ",
                                           cmd, args, res, res_len, flags);
}

const PO_FILTER ff_avf_polarswitch = {
    PO_PUBLIC(name)        = "polarswitch",
    PO_PUBLIC(description) = NULL_IF_CONFIG_SMALL("Switch among live inputs "
                                                  "with polar transitions."),
    PO_PUBLIC(priv_class)  = &polarswitch_class,
    PO_PUBLIC(inputs)      = NULL,
    PO_PUBLIC(outputs)     = NULL,
    PO_PUBLIC(flags)       = AVFILTER_FLAG_DYNAMIC_INPUTS |
                             AVFILTER_FLAG_DYNAMIC_OUTPUTS |
                             AVFILTER_FLAG_SLICE_THREADS,
    .priv_size             = sizeof(PolarSwitchContext),
    .init                  = init,
    .uninit                = uninit,
    .activate              = activate,
    .process_command       = process_command,
    FILTER_QUERY_FUNC2(query_formats),
};
