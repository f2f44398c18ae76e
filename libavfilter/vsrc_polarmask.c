/*
 * polarmask: the threshold map of polaroverture as a video source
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
 * Outputs the switching thresholds of polaroverture's luma plane as gray16
 * frames: 0 switches first, 65535 last (or never before the end). Written to
 * a 16-bit PGM it is a custom luma wipe for MLT (Kdenlive, Shotcut) and OBS,
 * and it can drive FFmpeg's own filters.
 */

#include "libavutil/common.h"
#include "libavutil/eval.h"
#include "libavutil/mem.h"
#include "libavutil/opt.h"

#include "avfilter.h"
#include "filters.h"
#include "formats.h"
#include "video.h"

#include "polaroverture_compat.h"
#include "polaroverture_mask.h"

typedef struct PolarMaskContext {
    const AVClass *class;
    int w, h;
    AVRational frame_rate;
    int64_t duration;           ///< microseconds, negative: no end
    char *curve_str, *x0_str, *y0_str;
    double reach;
    int timing;                 ///< enum POTiming
    int angle;                  ///< enum POAngle

    AVExpr *curve;
    AVFrame *map;
    int64_t pts, end_pts;
} PolarMaskContext;

#define OFFSET(x) offsetof(PolarMaskContext, x)
#define FLAGS (AV_OPT_FLAG_FILTERING_PARAM | AV_OPT_FLAG_VIDEO_PARAM)

static const AVOption polarmask_options[] = {
    { "size", "frame size",
      OFFSET(w), AV_OPT_TYPE_IMAGE_SIZE, { .str = "1920x1080" }, 0, 0, FLAGS },
    { "s", "frame size",
      OFFSET(w), AV_OPT_TYPE_IMAGE_SIZE, { .str = "1920x1080" }, 0, 0, FLAGS },
    { "rate", "frame rate",
      OFFSET(frame_rate), AV_OPT_TYPE_VIDEO_RATE, { .str = "25" }, 1, INT_MAX,
      FLAGS },
    { "r", "frame rate",
      OFFSET(frame_rate), AV_OPT_TYPE_VIDEO_RATE, { .str = "25" }, 1, INT_MAX,
      FLAGS },
    /* any negative duration, not only the default of -1 us: d=-1 is -1 s */
    { "duration", "length of the output; negative (the default): no end",
      OFFSET(duration), AV_OPT_TYPE_DURATION, { .i64 = -1 }, INT64_MIN,
      INT64_MAX, FLAGS },
    { "d", "length of the output; negative (the default): no end",
      OFFSET(duration), AV_OPT_TYPE_DURATION, { .i64 = -1 }, INT64_MIN,
      INT64_MAX, FLAGS },
    { "curve", "polar curve f(theta): an expression in theta, W, H, or a "
               "preset of polaroverture",
      OFFSET(curve_str), AV_OPT_TYPE_STRING, { .str = "cos" }, 0, 0, FLAGS },
    { "x0", "start point column, expression in W, H",
      OFFSET(x0_str), AV_OPT_TYPE_STRING, { .str = "(W-1)/2" }, 0, 0, FLAGS },
    { "y0", "start point row, expression in W, H",
      OFFSET(y0_str), AV_OPT_TYPE_STRING, { .str = "(H-1)/2" }, 0, 0, FLAGS },
    { "reach", "curve scale: R = reach * max(W, H)",
      OFFSET(reach), AV_OPT_TYPE_DOUBLE, { .dbl = 1 }, 1e-6, 1e6, FLAGS },
    PO_TIMING_OPTION(OFFSET(timing), FLAGS),
    PO_ANGLE_OPTION(OFFSET(angle), FLAGS),
    { NULL }
};

AVFILTER_DEFINE_CLASS(polarmask);

static av_cold int init(AVFilterContext *ctx)
{
    PolarMaskContext *s = ctx->priv;

    return ff_polaroverture_shape_parse(&s->curve, ctx, s->curve_str,
                                        s->x0_str, s->y0_str);
}

static av_cold void uninit(AVFilterContext *ctx)
{
    PolarMaskContext *s = ctx->priv;

    av_expr_free(s->curve);
    s->curve = NULL;
    av_frame_free(&s->map);
}

static int config_output(AVFilterLink *outlink)
{
    AVFilterContext *ctx = outlink->src;
    PolarMaskContext *s = ctx->priv;
    POPolarParams pp = { .radius = s->reach * FFMAX(s->w, s->h),
                         .half_angle = s->angle == PO_ANGLE_HALF };
    POCurve *curve = NULL;
    POMask mask = { 0 };
    POMaskDSPContext dsp;
    int ret;

    outlink->w = s->w;
    outlink->h = s->h;
    outlink->time_base = av_inv_q(s->frame_rate);
    outlink->sample_aspect_ratio = (AVRational){ 1, 1 };
    ff_filter_link(outlink)->frame_rate = s->frame_rate;
    s->end_pts = s->duration < 0 ? INT64_MAX :
                 av_rescale_q(s->duration, AV_TIME_BASE_Q, outlink->time_base);

    ret = ff_polaroverture_eval_center(ctx, "x0", s->x0_str, s->w, s->h,
                                       &pp.x0, NULL, 0);
    if (ret < 0)
        return ret;
    ret = ff_polaroverture_eval_center(ctx, "y0", s->y0_str, s->w, s->h,
                                       &pp.y0, NULL, 0);
    if (ret < 0)
        return ret;
    curve = av_malloc(sizeof(*curve));
    if (curve)
        ret = ff_polaroverture_mask_alloc(&mask, s->w, s->h);
    if (!curve || ret < 0) {
        av_log(ctx, AV_LOG_ERROR,
               "Cannot allocate the %dx%d mask: out of memory\n", s->w, s->h);
        ret = AVERROR(ENOMEM);
        goto end;
    }
    ff_polaroverture_curve_sample(curve, s->curve, s->w, s->h, 0);
    ff_polaroverture_mask_dsp_init(&dsp);
    ff_polaroverture_mask_build(&mask, curve, &pp, &dsp,
                                s->timing == PO_TIMING_AREA ? PO_CODES_SPREAD
                                                            : PO_CODES_LINEAR);
    if (s->timing == PO_TIMING_AREA) {
        uint32_t *scratch = av_malloc_array(PO_NB_CODES, sizeof(*scratch));
        if (!scratch) {
            ret = AVERROR(ENOMEM);
            goto end;
        }
        ff_polaroverture_area_remap(&mask, 1, scratch);
        av_free(scratch);
    }

    av_frame_free(&s->map);
    s->map = ff_get_video_buffer(outlink, s->w, s->h);
    if (!s->map) {
        ret = AVERROR(ENOMEM);
        goto end;
    }
    /* T = 1 (code PO_CODE_ONE) is the end of the wipe, 65535 */
    for (int y = 0; y < s->h; y++) {
        uint16_t *row = (uint16_t *)(s->map->data[0] + y * s->map->linesize[0]);
        for (int x = 0; x < s->w; x++) {
            unsigned c = mask.codes[(size_t)y * s->w + x];
            row[x] = c >= PO_CODE_ONE ? 65535 :
                     (c * 65535 + PO_CODE_ONE / 2) / PO_CODE_ONE;
        }
    }
    ret = 0;
end:
    ff_polaroverture_mask_free(&mask);
    av_free(curve);
    return ret;
}

static int activate(AVFilterContext *ctx)
{
    PolarMaskContext *s = ctx->priv;
    AVFilterLink *outlink = ctx->outputs[0];
    AVFrame *frame;

    if (!ff_outlink_frame_wanted(outlink))
        return FFERROR_NOT_READY;
    if (s->pts >= s->end_pts) {
        ff_outlink_set_status(outlink, AVERROR_EOF, s->pts);
        return 0;
    }
    frame = av_frame_clone(s->map);
    if (!frame)
        return AVERROR(ENOMEM);
    frame->pts = s->pts++;
    PO_DURATION(frame) = 1;
    return ff_filter_frame(outlink, frame);
}

static const AVFilterPad polarmask_outputs[] = {
    {
        .name         = "default",
        .type         = AVMEDIA_TYPE_VIDEO,
        .config_props = config_output,
    },
};

const PO_FILTER ff_vsrc_polarmask = {
    PO_PUBLIC(name)        = "polarmask",
    PO_PUBLIC(description) = NULL_IF_CONFIG_SMALL("Output polaroverture's "
                                                  "threshold map as a gray16 "
                                                  "luma wipe."),
    PO_PUBLIC(priv_class)  = &polarmask_class,
    .priv_size             = sizeof(PolarMaskContext),
    .init                  = init,
    .uninit                = uninit,
    .activate              = activate,
    FILTER_OUTPUTS(polarmask_outputs),
    FILTER_SINGLE_PIXFMT(AV_PIX_FMT_GRAY16),
};
