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

/**
 * @file
 * The frames of a polar transition, for every filter that makes them
 * (polaroverture, polarswitch): the options that shape the transition, the
 * masks they give for a frame geometry, built once and again only when a
 * command changes the shape, and the frame at a time of the transition.
 */

#ifndef AVFILTER_POLAROVERTURE_RENDER_H
#define AVFILTER_POLAROVERTURE_RENDER_H

#include <stdint.h>

#include "libavutil/eval.h"
#include "libavutil/frame.h"
#include "libavutil/opt.h"
#include "libavutil/pixfmt.h"
#include "libavutil/rational.h"

#include "avfilter.h"
#include "formats.h"
#include "polaroverture.h"
#include "polaroverture_mask.h"

enum POEasing     { PO_EASING_LINEAR, PO_EASING_IN, PO_EASING_OUT,
                    PO_EASING_INOUT };
enum POTransition { PO_TRANSITION_POLAR, PO_TRANSITION_FADE };

/** the geometry options: a change of one needs new masks */
#define PO_NB_GEOMETRY 5

typedef struct PORender {
    /* the options that shape the transition (AVOptions of the filter) */
    char *curve_str;
    char *x0_str, *y0_str;
    double reach;
    int timing;                 ///< enum POTiming
    double softness;
    int easing;                 ///< enum POEasing
    int invert;
    int angle;                  ///< enum POAngle
    double spin;
    int transition;             ///< enum POTransition

    AVExpr *curve;
    PolarOvertureDSPContext dsp;
    POMaskDSPContext mask_dsp;

    int w, h;
    enum AVPixelFormat format;
    int nb_planes;
    int bytes_per_sample;
    int plane_mask[4];          ///< index into masks[] of each plane
    int nb_masks;
    POMask masks[2];            ///< full resolution, subsampled chroma
    int nb_builds;              ///< of the masks, since configuration
    /* scratch of the mask builds, kept so that a command does not map
     * fresh memory */
    POCurve *curve_tab;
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
    unsigned codes_version;     ///< changes when the codes do (a copy of them is stale)
    /* commands since the last frame: new masks are needed (and the curve
     * must be sampled again) */
    int masks_stale, curve_changed;
    char *built[PO_NB_GEOMETRY]; ///< the geometry options the masks are of

    /* per frame */
    PORamp ramp;                ///< the soft edge
    int32_t *tile_weight[2];    ///< uniform weight of a tile, or -1
    int *tile_run_end[2];       ///< the next tile of another weight
    int hard;                   ///< a hard switch at hard_cut
    unsigned hard_cut;          ///< codes below it show B (A if hard_swap)
    int hard_swap;
    int fade;                   ///< not hard: every sample at fade_weight
    unsigned fade_weight;       ///< B's weight (neither: the soft edge, ramp)
    int props_checked;          ///< the inputs' properties were compared
    const char *a_name;         ///< of the input A is, in messages
} PORender;

/**
 * The AVOptions of a PORender that is the member 'render' of the filter
 * context 'type': the start point's first, then the others (a filter puts
 * its own in between). flags for all, tflags for the runtime commands.
 */
#define PO_RENDER_OFFSET(type, field) offsetof(type, render.field)

#define PO_RENDER_CENTER_OPTIONS(type, tflags)                                \
    { "curve", "polar curve f(theta): an expression in theta, W, H, or a "     \
               "preset: cos=cos(theta) sin2=sin(2*theta) cos2=cos(2*theta) "   \
               "cossin=cos(theta)+sin(theta) cosec3=0.25/sin(3*theta) "        \
               "circle=1 cardioid=1+cos(theta) rose3=cos(3*theta) "            \
               "rose4=cos(2*theta) lemniscate=sqrt(max(cos(2*theta),0))",      \
      PO_RENDER_OFFSET(type, curve_str), AV_OPT_TYPE_STRING, { .str = "cos" }, \
      0, 0, tflags },                                                          \
    { "x0", "start point column, expression in W, H (may lie outside the "     \
            "frame)",                                                          \
      PO_RENDER_OFFSET(type, x0_str), AV_OPT_TYPE_STRING,                      \
      { .str = "(W-1)/2" }, 0, 0, tflags },                                    \
    { "y0", "start point row, expression in W, H (may lie outside the "        \
            "frame)",                                                          \
      PO_RENDER_OFFSET(type, y0_str), AV_OPT_TYPE_STRING,                      \
      { .str = "(H-1)/2" }, 0, 0, tflags }

#define PO_RENDER_SHAPE_OPTIONS(type, flags, tflags)                          \
    { "reach", "curve scale: R = reach * max(W, H)",                           \
      PO_RENDER_OFFSET(type, reach), AV_OPT_TYPE_DOUBLE, { .dbl = 1 },         \
      1e-6, 1e6, tflags },                                                     \
    PO_TIMING_OPTION(PO_RENDER_OFFSET(type, timing), flags),                   \
    { "softness", "edge width as a fraction of the transition, 0 for a hard "  \
                  "edge",                                                      \
      PO_RENDER_OFFSET(type, softness), AV_OPT_TYPE_DOUBLE, { .dbl = 0 },      \
      0, 1, tflags },                                                          \
    { "easing", "curve applied to p",                                          \
      PO_RENDER_OFFSET(type, easing), AV_OPT_TYPE_INT,                         \
      { .i64 = PO_EASING_LINEAR }, 0, PO_EASING_INOUT, tflags,                 \
      .unit = "easing" },                                                      \
        { "linear", "p unchanged", 0, AV_OPT_TYPE_CONST,                       \
          { .i64 = PO_EASING_LINEAR }, 0, 0, tflags, .unit = "easing" },       \
        { "in", "p^3", 0, AV_OPT_TYPE_CONST,                                   \
          { .i64 = PO_EASING_IN }, 0, 0, tflags, .unit = "easing" },           \
        { "out", "1-(1-p)^3", 0, AV_OPT_TYPE_CONST,                            \
          { .i64 = PO_EASING_OUT }, 0, 0, tflags, .unit = "easing" },          \
        { "inout", "cubic in, then out", 0, AV_OPT_TYPE_CONST,                 \
          { .i64 = PO_EASING_INOUT }, 0, 0, tflags, .unit = "easing" },        \
    { "invert", "closing wipe: weight 1 - w(1 - p), the main input shrinking " \
                "into the curve",                                              \
      PO_RENDER_OFFSET(type, invert), AV_OPT_TYPE_BOOL, { .i64 = 0 }, 0, 1,    \
      tflags },                                                                \
    PO_ANGLE_OPTION(PO_RENDER_OFFSET(type, angle), flags),                     \
    { "spin", "rotational overture: radians the curve turns over the "         \
              "transition",                                                    \
      PO_RENDER_OFFSET(type, spin), AV_OPT_TYPE_DOUBLE, { .dbl = 0 },          \
      -1000, 1000, tflags },                                                   \
    { "transition", "what is revealed",                                        \
      PO_RENDER_OFFSET(type, transition), AV_OPT_TYPE_INT,                     \
      { .i64 = PO_TRANSITION_POLAR }, 0, PO_TRANSITION_FADE, flags,            \
      .unit = "transition" },                                                  \
        { "polar", "B grows along the curve", 0, AV_OPT_TYPE_CONST,            \
          { .i64 = PO_TRANSITION_POLAR }, 0, 0, flags, .unit = "transition" }, \
        { "fade", "the paper's linear fade of every sample", 0,                \
          AV_OPT_TYPE_CONST, { .i64 = PO_TRANSITION_FADE }, 0, 0, flags,       \
          .unit = "transition" }

/** the runtime commands of the options above */
#define PO_RENDER_COMMANDS "curve, x0, y0, reach, softness, easing, invert, spin"

/** Parse the curve option and check x0 and y0 (at the filter's init). */
int ff_polaroverture_render_init(AVFilterContext *ctx, PORender *r);

void ff_polaroverture_render_uninit(PORender *r);

/** Add the pixel formats the kernels take to a list. */
int ff_polaroverture_render_formats(AVFilterFormats **formats);

/** Whether the kernels take a pixel format. */
int ff_polaroverture_render_supported(enum AVPixelFormat format);

/**
 * Set up the kernels and build the masks for frames of a size and format.
 * @return 0 or a negative AVERROR code, logged
 */
int ff_polaroverture_render_config(AVFilterContext *ctx, PORender *r, int w,
                                   int h, enum AVPixelFormat format);

/**
 * The frame at time t of a transition of end ticks, p = t * step: A
 * entirely for t <= 0, B entirely for t >= end, with A's properties. The
 * commands received since the last frame take effect first.
 * @param out a new frame of the output link's buffers
 */
int ff_polaroverture_render_frame(AVFilterContext *ctx, PORender *r,
                                  const AVFrame *a, const AVFrame *b,
                                  int64_t t, int64_t end, AVRational step,
                                  AVFrame **out);

/**
 * The edge of the frame at time t of a transition (as
 * ff_polaroverture_render_frame() makes it), for a filter that applies it
 * to the masks' codes itself: a hard switch (hard, hard_cut, hard_swap), a
 * fade (fade, fade_weight) or the soft edge (ramp), the kernels'
 * arithmetic. The commands received since the last frame take effect
 * first; codes_version tells when the codes changed.
 * @return 0 or a negative AVERROR code
 */
int ff_polaroverture_render_edge(AVFilterContext *ctx, PORender *r,
                                 const AVFrame *a, const AVFrame *b,
                                 int64_t t, int64_t end, AVRational step);

/**
 * A runtime command for the shaping options, taken for the next frame.
 * @param own the filter's own commands, for the message of an unknown
 *            one: "start, " makes "the commands are start, curve, ..."
 * @return AVERROR(ENOSYS) (logged) if cmd is not one of them, else the
 *         command's result (a refused value is logged and undone)
 */
int ff_polaroverture_render_command(AVFilterContext *ctx, PORender *r,
                                    const char *own, const char *cmd,
                                    const char *args, char *res, int res_len,
                                    int flags);

#endif /* AVFILTER_POLAROVERTURE_RENDER_H */
