/*
 * polaroverture_opencl: the edge of a transition applied on the GPU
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
 * polaroverture_opencl's frames: the masks of the CPU's mask unit, built by
 * the render unit once per configuration or command and uploaded, and the
 * edge of each frame (ff_polaroverture_render_edge()) applied to them by
 * the kernels of opencl/polaroverture.cl, with the arithmetic of the C
 * kernels: the frames equal polaroverture's bit for bit.
 */

#ifndef AVFILTER_POLAROVERTURE_OPENCL_H
#define AVFILTER_POLAROVERTURE_OPENCL_H

#include "libavutil/frame.h"
#include "libavutil/pixfmt.h"
#include "libavutil/rational.h"

#include "avfilter.h"
#include "opencl.h"
#include "polaroverture_render.h"

typedef struct POOpenCL {
    int initialised;
    cl_command_queue queue;
    cl_kernel kernel_select, kernel_ramp, kernel_uniform;
    cl_mem codes[2];            ///< the masks' codes, as r->masks[]
    unsigned codes_version;     ///< of the render unit, when uploaded
    float max_sample;           ///< of the format's containers: 255 or 65535
} POOpenCL;

/** Whether frames of a software format can be blended on the GPU. */
int ff_polaroverture_opencl_supported(enum AVPixelFormat format);

/**
 * Whether the device of ctx's OpenCL frames has the two-channel (CL_RG)
 * images of 8 and 16 bits that nv12, p010 and p016 frames need.
 * @return 1 or 0, or AVERROR(ENOMEM)
 */
int ff_polaroverture_opencl_two_channel(AVFilterContext *ctx);

/**
 * Build the kernels and the masks' buffers for frames of r's geometry
 * (after ff_polaroverture_render_config()). ctx's private context starts
 * with its OpenCLFilterContext.
 * @return 0 or a negative AVERROR code, logged
 */
int ff_polaroverture_opencl_config(AVFilterContext *ctx, POOpenCL *g,
                                   const PORender *r);

/**
 * The frame at time t of a transition of end ticks, as
 * ff_polaroverture_render_frame() makes it, of OpenCL frames.
 */
int ff_polaroverture_opencl_frame(AVFilterContext *ctx, POOpenCL *g,
                                  PORender *r, const AVFrame *a,
                                  const AVFrame *b, int64_t t, int64_t end,
                                  AVRational step, AVFrame **out);

/**
 * The output's frames context: the main input's, so that its frames pass
 * on as they are.
 */
int ff_polaroverture_opencl_output_frames(AVFilterLink *outlink);

/**
 * A frame that passes on to the output, copied into the output's frames
 * context if it is of another (the second input's): a link's frames are
 * of its context.
 */
int ff_polaroverture_opencl_adopt(AVFilterContext *ctx, POOpenCL *g,
                                  const PORender *r, AVFrame **frame);

void ff_polaroverture_opencl_uninit(AVFilterContext *ctx, POOpenCL *g);

#endif /* AVFILTER_POLAROVERTURE_OPENCL_H */
