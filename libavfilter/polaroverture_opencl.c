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

#include <string.h>

#include "libavutil/mem.h"
#include "libavutil/pixdesc.h"

#include "opencl.h"
#include "opencl_source.h"
#include "polaroverture_compat.h"
#include "polaroverture_opencl.h"
#include "video.h"

int ff_polaroverture_opencl_supported(enum AVPixelFormat format)
{
    /* the CPU filter's planar formats, and luma with interleaved chroma,
     * as hardware decoders give it */
    return ff_polaroverture_render_supported(format) ||
           format == AV_PIX_FMT_NV12 || format == AV_PIX_FMT_P010 ||
           format == AV_PIX_FMT_P016;
}

int ff_polaroverture_opencl_two_channel(AVFilterContext *avctx)
{
    OpenCLFilterContext *ocf = avctx->priv;
    cl_image_format *formats;
    cl_uint nb_formats = 0;
    int rg8 = 0, rg16 = 0;
    cl_int cle;

    cle = clGetSupportedImageFormats(ocf->hwctx->context, CL_MEM_READ_WRITE,
                                     CL_MEM_OBJECT_IMAGE2D, 0, NULL,
                                     &nb_formats);
    if (cle != CL_SUCCESS || !nb_formats)
        return 0;
    formats = av_malloc_array(nb_formats, sizeof(*formats));
    if (!formats)
        return AVERROR(ENOMEM);
    cle = clGetSupportedImageFormats(ocf->hwctx->context, CL_MEM_READ_WRITE,
                                     CL_MEM_OBJECT_IMAGE2D, nb_formats,
                                     formats, NULL);
    for (cl_uint i = 0; cle == CL_SUCCESS && i < nb_formats; i++) {
        if (formats[i].image_channel_order != CL_RG)
            continue;
        rg8  |= formats[i].image_channel_data_type == CL_UNORM_INT8;
        rg16 |= formats[i].image_channel_data_type == CL_UNORM_INT16;
    }
    av_free(formats);
    return rg8 && rg16;
}

int ff_polaroverture_opencl_config(AVFilterContext *avctx, POOpenCL *g,
                                   const PORender *r)
{
    OpenCLFilterContext *ocf = avctx->priv;
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(r->format);
    cl_int cle;
    int err;

    if (!g->initialised) {
        err = ff_opencl_filter_load_program(avctx, &ff_source_polaroverture_cl, 1);
        if (err < 0)
            return err;
        g->queue = clCreateCommandQueue(ocf->hwctx->context,
                                        ocf->hwctx->device_id, 0, &cle);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to create OpenCL command "
                         "queue: %d.\n", cle);
        g->kernel_select = clCreateKernel(ocf->program, "polaroverture_select", &cle);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to create kernel: %d.\n", cle);
        g->kernel_ramp = clCreateKernel(ocf->program, "polaroverture_ramp", &cle);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to create kernel: %d.\n", cle);
        g->kernel_uniform = clCreateKernel(ocf->program, "polaroverture_uniform", &cle);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to create kernel: %d.\n", cle);
        g->initialised = 1;
    }

    /* OpenCL frames hold 8- or 16-bit samples (unorm) */
    g->max_sample = desc->comp[0].depth + desc->comp[0].shift > 8 ? 65535 : 255;
    for (int i = 0; i < 2; i++) {
        CL_RELEASE_MEMORY(g->codes[i]);
        g->codes[i] = NULL;
    }
    for (int i = 0; i < r->nb_masks; i++) {
        g->codes[i] = clCreateBuffer(ocf->hwctx->context, CL_MEM_READ_ONLY,
                                     (size_t)r->masks[i].width *
                                     r->masks[i].height * sizeof(uint16_t),
                                     NULL, &cle);
        CL_FAIL_ON_ERROR(AVERROR(ENOMEM), "Failed to create the %dx%d mask's "
                         "buffer: %d.\n", r->masks[i].width,
                         r->masks[i].height, cle);
    }
    /* the render unit's build just now changed codes_version */
    return 0;

fail:
    return err;
}

/** The masks' codes to the device, once each time they change. */
static int upload_codes(AVFilterContext *avctx, POOpenCL *g, const PORender *r)
{
    cl_int cle;
    int err;

    if (g->codes_version == r->codes_version)
        return 0;
    for (int i = 0; i < r->nb_masks; i++) {
        cle = clEnqueueWriteBuffer(g->queue, g->codes[i], CL_FALSE, 0,
                                   (size_t)r->masks[i].width *
                                   r->masks[i].height * sizeof(uint16_t),
                                   r->masks[i].codes, 0, NULL, NULL);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to upload the masks: %d.\n",
                         cle);
    }
    /* the host copy may change again at the next command */
    cle = clFinish(g->queue);
    CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to upload the masks: %d.\n", cle);
    g->codes_version = r->codes_version;
    return 0;

fail:
    /* the writes already enqueued may still read the host copy */
    clFinish(g->queue);
    return err;
}

/** Enqueue the kernel of r's edge for one plane. */
static int blend_plane(AVFilterContext *avctx, POOpenCL *g, const PORender *r,
                       AVFrame *out, const AVFrame *a, const AVFrame *b,
                       int plane)
{
    const int mask = r->plane_mask[plane];
    const cl_mem dst = (cl_mem)out->data[plane];
    /* a hard edge that shows A below the cut swaps the inputs */
    const cl_mem src_a = (cl_mem)(r->hard && r->hard_swap ? b : a)->data[plane];
    const cl_mem src_b = (cl_mem)(r->hard && r->hard_swap ? a : b)->data[plane];
    const cl_int stride = r->masks[mask].width;
    const cl_float max_sample = g->max_sample;
    cl_kernel kernel;
    size_t global_work[2];
    cl_int cle;
    int err, arg = 0;

    kernel = r->hard ? g->kernel_select :
             r->fade ? g->kernel_uniform : g->kernel_ramp;
    CL_SET_KERNEL_ARG(kernel, arg++, cl_mem, &dst);
    CL_SET_KERNEL_ARG(kernel, arg++, cl_mem, &src_a);
    CL_SET_KERNEL_ARG(kernel, arg++, cl_mem, &src_b);
    if (r->hard) {
        const cl_uint cut = r->hard_cut;
        CL_SET_KERNEL_ARG(kernel, arg++, cl_mem, &g->codes[mask]);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_int, &stride);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_uint, &cut);
    } else if (r->fade) {
        const cl_uint w = r->fade_weight;
        CL_SET_KERNEL_ARG(kernel, arg++, cl_uint, &w);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_float, &max_sample);
    } else {
        const cl_int k = r->ramp.k, invert = r->ramp.invert;
        const cl_uint d = r->ramp.d, m = r->ramp.m, scale = r->ramp.scale;
        CL_SET_KERNEL_ARG(kernel, arg++, cl_mem, &g->codes[mask]);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_int, &stride);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_int, &k);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_uint, &d);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_uint, &m);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_uint, &scale);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_int, &invert);
        CL_SET_KERNEL_ARG(kernel, arg++, cl_float, &max_sample);
    }
    err = ff_opencl_filter_work_size_from_image(avctx, global_work, out,
                                                plane, 0);
    if (err < 0)
        return err;
    cle = clEnqueueNDRangeKernel(g->queue, kernel, 2, NULL, global_work,
                                 NULL, 0, NULL, NULL);
    CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to enqueue the kernel for plane "
                     "%d: %d.\n", plane, cle);
    return 0;

fail:
    return err;
}

int ff_polaroverture_opencl_frame(AVFilterContext *avctx, POOpenCL *g,
                                  PORender *r, const AVFrame *a,
                                  const AVFrame *b, int64_t t, int64_t end,
                                  AVRational step, AVFrame **out)
{
    AVFilterLink *outlink = avctx->outputs[0];
    AVFrame *frame;
    cl_int cle;
    int err;

    if ((err = ff_polaroverture_render_edge(avctx, r, a, b, t, end, step)) < 0 ||
        (err = upload_codes(avctx, g, r)) < 0)
        return err;
    frame = ff_get_video_buffer(outlink, outlink->w, outlink->h);
    if (!frame)
        return AVERROR(ENOMEM);
    if ((err = av_frame_copy_props(frame, a)) < 0)
        goto fail;
    for (int p = 0; p < r->nb_planes; p++)
        if ((err = blend_plane(avctx, g, r, frame, a, b, p)) < 0)
            goto fail;
    cle = clFinish(g->queue);
    CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to finish the command queue: "
                     "%d.\n", cle);
    *out = frame;
    return 0;

fail:
    /* the kernels already enqueued may still use the frames */
    clFinish(g->queue);
    av_frame_free(&frame);
    return err;
}

int ff_polaroverture_opencl_output_frames(AVFilterLink *outlink)
{
    FilterLink *out = ff_filter_link(outlink);
    FilterLink *main = ff_filter_link(outlink->src->inputs[0]);

    av_buffer_unref(&out->hw_frames_ctx);
    out->hw_frames_ctx = av_buffer_ref(main->hw_frames_ctx);
    return out->hw_frames_ctx ? 0 : AVERROR(ENOMEM);
}

int ff_polaroverture_opencl_adopt(AVFilterContext *avctx, POOpenCL *g,
                                  const PORender *r, AVFrame **frame)
{
    AVFilterLink *outlink = avctx->outputs[0];
    const AVBufferRef *frames = ff_filter_link(outlink)->hw_frames_ctx;
    AVFrame *copy;
    cl_int cle;
    int err;

    if ((*frame)->hw_frames_ctx && (*frame)->hw_frames_ctx->data == frames->data)
        return 0;
    copy = ff_get_video_buffer(outlink, outlink->w, outlink->h);
    if (!copy)
        return AVERROR(ENOMEM);
    for (int p = 0; p < r->nb_planes; p++) {
        size_t origin[3] = { 0, 0, 0 }, region[3] = { 0, 0, 1 };

        if ((err = ff_opencl_filter_work_size_from_image(avctx, region, copy,
                                                         p, 0)) < 0)
            goto fail;
        cle = clEnqueueCopyImage(g->queue, (cl_mem)(*frame)->data[p],
                                 (cl_mem)copy->data[p], origin, origin,
                                 region, 0, NULL, NULL);
        CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to copy plane %d: %d.\n",
                         p, cle);
    }
    cle = clFinish(g->queue);
    CL_FAIL_ON_ERROR(AVERROR(EIO), "Failed to finish the command queue: "
                     "%d.\n", cle);
    if ((err = av_frame_copy_props(copy, *frame)) < 0)
        goto fail;
    av_frame_free(frame);
    *frame = copy;
    return 0;

fail:
    /* the copies already enqueued may still use the frames */
    clFinish(g->queue);
    av_frame_free(&copy);
    return err;
}

void ff_polaroverture_opencl_uninit(AVFilterContext *avctx, POOpenCL *g)
{
    cl_int cle;

    CL_RELEASE_KERNEL(g->kernel_select);
    CL_RELEASE_KERNEL(g->kernel_ramp);
    CL_RELEASE_KERNEL(g->kernel_uniform);
    for (int i = 0; i < 2; i++)
        CL_RELEASE_MEMORY(g->codes[i]);
    CL_RELEASE_QUEUE(g->queue);
    memset(g, 0, sizeof(*g));
}
