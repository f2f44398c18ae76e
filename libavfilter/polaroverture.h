/*
 * polaroverture: pixel kernels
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

#include <stdint.h>

/** B's weight in a blend: 0 shows A, PO_WEIGHT_ONE shows B. */
#define PO_WEIGHT_BITS  15
#define PO_WEIGHT_ONE   (1 << PO_WEIGHT_BITS)

typedef struct PolarOvertureDSPContext {
    /**
     * dst[x] = A and B mixed by weights[codes[x]], rounded to nearest.
     * Samples are 1 byte for depth 8, else 2 bytes; width is in samples.
     */
    void (*blend_codes)(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                        const uint16_t *codes, const uint16_t *weights,
                        int width);
    /** The same with one weight for the whole row (0 < weight < PO_WEIGHT_ONE). */
    void (*blend_uniform)(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                          unsigned weight, int width);
} PolarOvertureDSPContext;

#endif /* AVFILTER_POLAROVERTURE_H */
