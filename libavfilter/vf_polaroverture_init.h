/*
 * polaroverture: C reference kernels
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

#ifndef AVFILTER_POLAROVERTURE_INIT_H
#define AVFILTER_POLAROVERTURE_INIT_H

#include <stdint.h>

#include "config.h"
#include "libavutil/attributes.h"
#include "polaroverture.h"

#define PO_MIX(a, b, w)                                                        \
    (((a) * (PO_WEIGHT_ONE - (w)) + (b) * (w) + PO_WEIGHT_ONE / 2) >>          \
     PO_WEIGHT_BITS)

static void blend_ramp_8_c(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                           const uint16_t *codes, const PORamp *ramp,
                           ptrdiff_t width)
{
    for (int x = 0; x < width; x++) {
        unsigned w = ff_polaroverture_ramp_weight(ramp, codes[x]);
        dst[x] = PO_MIX(a[x], b[x], w);
    }
}

static void blend_ramp_16_c(uint8_t *ddst, const uint8_t *aa, const uint8_t *bb,
                            const uint16_t *codes, const PORamp *ramp,
                            ptrdiff_t width)
{
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;

    for (int x = 0; x < width; x++) {
        unsigned w = ff_polaroverture_ramp_weight(ramp, codes[x]);
        dst[x] = PO_MIX((unsigned)a[x], (unsigned)b[x], w);
    }
}

static void blend_uniform_8_c(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                              unsigned weight, ptrdiff_t width)
{
    for (int x = 0; x < width; x++)
        dst[x] = PO_MIX(a[x], b[x], weight);
}

static void blend_uniform_16_c(uint8_t *ddst, const uint8_t *aa,
                               const uint8_t *bb, unsigned weight,
                               ptrdiff_t width)
{
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;

    for (int x = 0; x < width; x++)
        dst[x] = PO_MIX((unsigned)a[x], (unsigned)b[x], weight);
}

static void select_codes_8_c(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                             const uint16_t *codes, unsigned cut,
                             ptrdiff_t width)
{
    for (int x = 0; x < width; x++)
        dst[x] = codes[x] < cut ? b[x] : a[x];
}

static void select_codes_16_c(uint8_t *ddst, const uint8_t *aa,
                              const uint8_t *bb, const uint16_t *codes,
                              unsigned cut, ptrdiff_t width)
{
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;

    for (int x = 0; x < width; x++)
        dst[x] = codes[x] < cut ? b[x] : a[x];
}

static av_cold av_unused void
ff_polaroverture_dsp_init(PolarOvertureDSPContext *dsp, int depth)
{
    if (depth > 8) {
        dsp->blend_ramp    = blend_ramp_16_c;
        dsp->blend_uniform = blend_uniform_16_c;
        dsp->select_codes  = select_codes_16_c;
    } else {
        dsp->blend_ramp    = blend_ramp_8_c;
        dsp->blend_uniform = blend_uniform_8_c;
        dsp->select_codes  = select_codes_8_c;
    }

#if ARCH_X86 && HAVE_X86ASM
    ff_polaroverture_dsp_init_x86(dsp, depth);
#endif
}

#endif /* AVFILTER_POLAROVERTURE_INIT_H */
