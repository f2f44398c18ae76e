/*
 * polaroverture: pixel kernels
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

#ifndef AVFILTER_POLAROVERTURE_H
#define AVFILTER_POLAROVERTURE_H

#include <stddef.h>
#include <stdint.h>

#include "libavutil/common.h"

/** B's weight in a blend: 0 shows A, PO_WEIGHT_ONE shows B. */
#define PO_WEIGHT_BITS  15
#define PO_WEIGHT_ONE   (1 << PO_WEIGHT_BITS)

/**
 * A soft edge as integer arithmetic on the codes, the same in C and SIMD:
 * B's weight is smoothstep((k - code) / d), that is
 * smoothstep((q (1 + s) - T) / s) with k = q (1 + s) and d = s in code
 * units; invert gives 1 - that. Every step fits 16-bit lanes.
 * x86/vf_polaroverture.asm reads it (its struc PORamp).
 */
typedef struct PORamp {
    int k;              ///< code at which the weight reaches 0
    unsigned d;         ///< ramp width in codes, 1 .. 65535
    /**
     * ramp position in Q15: ((u << shift) m) >> 16, with d << shift in
     * [2^15, 2^16) so that m, about 2^31 / (d << shift), has 16 bits
     */
    unsigned m;
    unsigned scale;     ///< 1 << shift
    int shift;
    int invert;
    /** k - d clipped to 16 bits, above and below 0, for saturating SIMD */
    unsigned start_above, start_below;
} PORamp;

static inline void ff_polaroverture_ramp_init(PORamp *r, int k, unsigned d,
                                              int invert)
{
    unsigned span;

    r->k      = k;
    r->d      = d;
    r->shift  = 0;
    while ((d << r->shift) < 32768)
        r->shift++;
    r->scale  = 1u << r->shift;
    span      = d << r->shift;
    r->m      = ((32767u << 16) + span / 2) / span;
    r->invert = invert;
    r->start_above = av_clip(k - (int)d, 0, 65535);
    r->start_below = av_clip((int)d - k, 0, 65535);
}

static inline unsigned ff_polaroverture_ramp_weight(const PORamp *r,
                                                    unsigned code)
{
    unsigned u = av_clip(r->k - (int)code, 0, r->d);
    unsigned x, x2, x3, w;

    /* x in Q15, 0..32767; w = 3x^2 - 2x^3, 0..32768 */
    x  = (u * r->scale * r->m) >> 16;
    x2 = (x * x + (1 << 14)) >> 15;
    x3 = (x2 * x + (1 << 14)) >> 15;
    w  = 3 * x2 - 2 * x3;
    return r->invert ? PO_WEIGHT_ONE - w : w;
}

typedef struct PolarOvertureDSPContext {
    /**
     * A soft edge: dst[x] = A and B mixed by
     * ff_polaroverture_ramp_weight(codes[x]), rounded to nearest. Samples
     * are 1 byte for depth 8, else 2 bytes, within the format's depth (the
     * SIMD for depths up to 14 mixes in 16-bit lanes); width is in samples.
     */
    void (*blend_ramp)(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                       const uint16_t *codes, const PORamp *ramp,
                       ptrdiff_t width);
    /** One weight for the whole row (0 < weight < PO_WEIGHT_ONE). */
    void (*blend_uniform)(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                          unsigned weight, ptrdiff_t width);
    /** A hard edge: dst[x] = codes[x] < cut ? b[x] : a[x]. */
    void (*select_codes)(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                         const uint16_t *codes, unsigned cut, ptrdiff_t width);
} PolarOvertureDSPContext;

void ff_polaroverture_dsp_init_x86(PolarOvertureDSPContext *dsp, int depth);

#endif /* AVFILTER_POLAROVERTURE_H */
