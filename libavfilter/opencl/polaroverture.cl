/*
 * polaroverture_opencl: the kernels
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

/*
 * The edge of a polar transition applied to a plane: the arithmetic of the
 * C kernels (polaroverture.h, vf_polaroverture_init.h) on the samples'
 * integer values, so that the frames equal the CPU filter's. Samples are
 * read as unorm floats and turned back into their integers (exact for 8
 * and 16 bits); an interleaved chroma plane (nv12, p010) is two channels
 * of the chroma mask's codes.
 */

const sampler_t sampler = (CLK_NORMALIZED_COORDS_FALSE |
                           CLK_ADDRESS_NONE |
                           CLK_FILTER_NEAREST);

#define WEIGHT_BITS 15
#define WEIGHT_ONE  (1 << WEIGHT_BITS)

static uint4 sample_values(float4 v, float max_sample)
{
    return convert_uint4_sat_rte(v * max_sample);
}

/* PO_MIX: B's weight w of WEIGHT_ONE, rounded to nearest */
static float4 mix_samples(float4 a, float4 b, uint w, float max_sample)
{
    uint4 m = (sample_values(a, max_sample) * (WEIGHT_ONE - w) +
               sample_values(b, max_sample) * w + WEIGHT_ONE / 2) >> WEIGHT_BITS;
    return convert_float4(m) / max_sample;
}

/* ff_polaroverture_ramp_weight() */
static uint ramp_weight(int k, uint d, uint m, uint scale, int invert,
                        uint code)
{
    uint u  = clamp(k - (int)code, 0, (int)d);
    uint x  = (u * scale * m) >> 16;
    uint x2 = (x * x + (1 << 14)) >> 15;
    uint x3 = (x2 * x + (1 << 14)) >> 15;
    uint w  = 3 * x2 - 2 * x3;

    return invert ? WEIGHT_ONE - w : w;
}

/* a hard edge: where the code is below cut, b */
__kernel void polaroverture_select(__write_only image2d_t dst,
                                   __read_only  image2d_t a,
                                   __read_only  image2d_t b,
                                   __global const ushort *codes,
                                   int codes_stride,
                                   uint cut)
{
    int2  p  = (int2)(get_global_id(0), get_global_id(1));
    uint code = codes[p.y * codes_stride + p.x];
    float4 va = read_imagef(a, sampler, p);
    float4 vb = read_imagef(b, sampler, p);

    write_imagef(dst, p, code < cut ? vb : va);
}

/* the soft edge: b's weight from the code's place on the ramp */
__kernel void polaroverture_ramp(__write_only image2d_t dst,
                                 __read_only  image2d_t a,
                                 __read_only  image2d_t b,
                                 __global const ushort *codes,
                                 int codes_stride,
                                 int k, uint d, uint m, uint scale,
                                 int invert, float max_sample)
{
    int2 p = (int2)(get_global_id(0), get_global_id(1));
    uint w = ramp_weight(k, d, m, scale, invert,
                         codes[p.y * codes_stride + p.x]);

    write_imagef(dst, p, mix_samples(read_imagef(a, sampler, p),
                                     read_imagef(b, sampler, p),
                                     w, max_sample));
}

/* a fade: every sample at b's weight w */
__kernel void polaroverture_uniform(__write_only image2d_t dst,
                                    __read_only  image2d_t a,
                                    __read_only  image2d_t b,
                                    uint w, float max_sample)
{
    int2 p = (int2)(get_global_id(0), get_global_id(1));

    write_imagef(dst, p, mix_samples(read_imagef(a, sampler, p),
                                     read_imagef(b, sampler, p),
                                     w, max_sample));
}
