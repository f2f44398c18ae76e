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

/**
 * @file
 * The timeline rules of every filter that makes polar transitions
 * (polaroverture, polarswitch).
 *
 * A transition from an outgoing input to an incoming one is in one of
 * three states:
 *
 *  - waiting: it has not started. The outgoing input's frames pass as they
 *    are, each as soon as it arrives.
 *  - running, from the output time start for duration ticks: the output
 *    frame of an outgoing frame at time pts is that frame and the incoming
 *    frame of the same time on the transition's clock, t = pts - start,
 *    blended at progress p = t / duration (p = k / n exactly, as the
 *    paper's frames need).
 *  - done, from t = duration: the incoming input is shown; its frames pass,
 *    their timestamps continuing the outgoing input's.
 *
 * Timestamps: every input's are taken into the output time base, which
 * keeps the frames of all inputs apart (ff_polaroverture_time_base()). A
 * frame whose timestamp goes back is moved on, with all that follow it,
 * to come one frame after the one before; a forward jump is kept and
 * logged. The output's timestamps strictly increase.
 *
 * Pairing: the incoming frame of time t is the last one at or before t. In
 * a file the next one is read to know it; a live source (align=pts,
 * polarswitch) may be late, and an outgoing frame does not wait for it
 * longer than until the next outgoing frame arrives: then it takes the
 * newest incoming frame there is (ff_polaroverture_pair_now()).
 */

#ifndef AVFILTER_POLAROVERTURE_TIMELINE_H
#define AVFILTER_POLAROVERTURE_TIMELINE_H

#include <stdint.h>

#include "libavutil/frame.h"
#include "libavutil/rational.h"

#include "avfilter.h"

/** A duration AVOption of a transition: 1 us at the least. */
#define PO_DURATION_OPTION(offset, flags)                                     \
    { "duration", "length of the transition (> 0)",                            \
      offset, AV_OPT_TYPE_DURATION, { .i64 = 1000000 }, 1, INT64_MAX / 2,      \
      flags }

/** Largest timestamp distance used: sums of a few of them stay in int64_t. */
#define PO_MAX_TICKS (INT64_MAX / 8)

/** The timestamps of one input as they are taken. */
typedef struct POInput {
    AVFilterLink *link;
    const char *name;           ///< "main", "second", or an input's number
    char noun[24];              ///< in messages: "The main input", "Input 1"
    int refuse_level;           ///< the log level of a refused frame
    char error[160];            ///< why the last refused frame was, after noun
    int64_t last_pts;           ///< output time base, AV_NOPTS_VALUE at first
    int64_t last_duration;
    int64_t last_gap;           ///< from the frame before, when it went on
    int64_t shift;              ///< added after a backward jump
} POInput;

/**
 * The output time base for inputs: theirs if they share it; else the
 * finest in which all their timestamps are exact, if encoders take it;
 * else the first input's if the others' frames stay apart in it; else
 * 1/60000.
 */
AVRational ff_polaroverture_time_base(AVFilterLink *const *inputs, int n);

/**
 * The output frame rate: the inputs' if they share it; if they differ, the
 * fastest, on whose grid all frames stay apart (encoders take 1 / rate as
 * their time base); 0/1 if one is unknown.
 */
AVRational ff_polaroverture_frame_rate(AVFilterLink *const *inputs, int n);

/**
 * A duration option in ticks of tb.
 * @return 0, or AVERROR(EINVAL) (logged) if they cannot hold it
 */
int ff_polaroverture_ticks(void *log_ctx, const char *option, int64_t us,
                           AVRational tb, int64_t *ticks);

/** p per tick of tb, for a transition of us microseconds. */
AVRational ff_polaroverture_progress_step(int64_t us, AVRational tb);

void ff_polaroverture_input_init(POInput *in, AVFilterLink *link,
                                 const char *name);

/** The time from one frame of an input to the next, in ticks of tb. */
int64_t ff_polaroverture_input_step(const POInput *in, AVRational tb);

/**
 * Take a frame of an input: it must have a timestamp and the output's
 * size and format (else a clear error, logged at refuse_level and kept in
 * error, and AVERROR(EINVAL)); its timestamps go to the output's
 * time base, a backward jump is moved on and a forward one logged.
 * @param jump_note added to the message of a forward jump
 * @param jump      the forward jump, beyond the frame's step, or 0
 */
int ff_polaroverture_input_take(AVFilterContext *ctx, POInput *in, AVFrame *f,
                                const char *jump_note, int64_t *jump);

/**
 * The live pairing rule: whether the incoming frame at time cur_t (of
 * duration cur_duration, 0 if unknown) is the one for an outgoing frame at
 * time t without waiting for more of the incoming input. It is if it is
 * not before t or covers t; else once the outgoing input's next frame has
 * arrived or the incoming input has ended (it is then the newest there
 * will be in time).
 */
static inline int ff_polaroverture_pair_now(int64_t cur_t, int64_t cur_duration,
                                            int64_t t, int outgoing_next,
                                            int incoming_ended)
{
    return cur_t >= t || (cur_duration > 0 && t < cur_t + cur_duration) ||
           outgoing_next || incoming_ended;
}

#endif /* AVFILTER_POLAROVERTURE_TIMELINE_H */
