/*
 * polaroverture: differences between the supported FFmpeg versions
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

#ifndef AVFILTER_POLAROVERTURE_COMPAT_H
#define AVFILTER_POLAROVERTURE_COMPAT_H

#include "libavutil/version.h"

#include "version.h"

/* FFmpeg 8.0 (libavfilter 11) wrapped the public AVFilter in FFFilter. */
#if LIBAVFILTER_VERSION_MAJOR >= 11
#define PO_FILTER            FFFilter
#define PO_PUBLIC(field)     .p.field
#else
#define PO_FILTER            AVFilter
#define PO_PUBLIC(field)     .field
#endif

/* FFmpeg 6.0 (libavutil 58.2) renamed AVFrame.pkt_duration to duration. */
#if LIBAVUTIL_VERSION_INT >= AV_VERSION_INT(58, 2, 100)
#define PO_DURATION(frame)   ((frame)->duration)
#else
#define PO_DURATION(frame)   ((frame)->pkt_duration)
#endif

/*
 * FFmpeg 7.1 (libavfilter 10) moved the link's frame rate into the
 * internal FilterLink, gave query_formats the const context and the format
 * configurations (before, both were on the context and its links) and
 * added ff_slice_pos().
 */
#if LIBAVFILTER_VERSION_MAJOR < 10
#include "avfilter.h"
#include "formats.h"
#include "internal.h"

typedef AVFilterLink FilterLink;

static inline FilterLink *ff_filter_link(AVFilterLink *link)
{
    return link;
}

/* the first index of slice jobnr of nb_jobs over [0, total) */
static inline int ff_slice_pos(int total, int jobnr, int nb_jobs)
{
    return (int)((int64_t)total * jobnr / nb_jobs);
}

#define ff_set_common_formats2(ctx, cfg_in, cfg_out, formats) \
    ff_set_common_formats((AVFilterContext *)(ctx), formats)

/* the format configurations of pads, where the links hold them */
#define PO_CFG_IN(ctx, cfg_in, i)   (&(ctx)->inputs[i]->outcfg)
#define PO_CFG_OUT(ctx, cfg_out, i) (&(ctx)->outputs[i]->incfg)

/* query_formats() is the filter's own, with the later signature */
#define FILTER_QUERY_FUNC2(func)                                        \
    .formats.query_func = func ## _ctx,                                 \
    .formats_state      = FF_FILTER_FORMATS_QUERY_FUNC
#define PO_QUERY_FORMATS_CTX(func)                                      \
static int func ## _ctx(AVFilterContext *ctx)                           \
{                                                                       \
    return func(ctx, NULL, NULL);                                       \
}
#else
#define PO_QUERY_FORMATS_CTX(func)
#define PO_CFG_IN(ctx, cfg_in, i)   ((cfg_in)[i])
#define PO_CFG_OUT(ctx, cfg_out, i) ((cfg_out)[i])
#endif

/* FFmpeg 7.1 (libavfilter 10) negotiates the links' color spaces and ranges */
#define PO_COLOR_NEGOTIATION (LIBAVFILTER_VERSION_MAJOR >= 10)

/*
 * Before FFmpeg 6.0 (libavfilter 9), an OpenCL program's source was
 * ff_opencl_source_<name>, and filters that take a device were not flagged.
 */
#if LIBAVFILTER_VERSION_MAJOR < 9
#define ff_source_polaroverture_cl ff_opencl_source_polaroverture
#endif
#ifndef AVFILTER_FLAG_HWDEVICE
#define AVFILTER_FLAG_HWDEVICE 0
#endif

#endif /* AVFILTER_POLAROVERTURE_COMPAT_H */
