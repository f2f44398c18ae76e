/*
 * polaroverture: x86 SIMD kernel selection (SSE2, AVX2)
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

#include <assert.h>
#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "libavutil/attributes.h"
#include "libavutil/cpu.h"
#include "libavutil/x86/cpu.h"
#include "libavfilter/polaroverture.h"
#include "libavfilter/polaroverture_mask.h"

/* the offsets of the struc definitions in vf_polaroverture.asm */
#define ASM_OFFSET(type, field, offset) \
    static_assert(offsetof(type, field) == offset, #type "." #field " as the asm reads it")
ASM_OFFSET(PORamp, k,             0);
ASM_OFFSET(PORamp, d,             4);
ASM_OFFSET(PORamp, m,             8);
ASM_OFFSET(PORamp, scale,        12);
ASM_OFFSET(PORamp, shift,        16);
ASM_OFFSET(PORamp, invert,       20);
ASM_OFFSET(PORamp, start_above,  24);
ASM_OFFSET(PORamp, start_below,  28);
ASM_OFFSET(POCodeRow, dx0,        0);
ASM_OFFSET(POCodeRow, step,       4);
ASM_OFFSET(POCodeRow, dy2,        8);
ASM_OFFSET(POCodeRow, ady,       12);
ASM_OFFSET(POCodeRow, num_x,     16);
ASM_OFFSET(POCodeRow, num_y,     20);
ASM_OFFSET(POCodeRow, inv_radius, 24);
ASM_OFFSET(POCodeRow, base,      28);
ASM_OFFSET(POCodeRow, quarter,   32);
ASM_OFFSET(POCodeRow, rho_scale, 36);
ASM_OFFSET(POCodeRow, rho_last,  40);
ASM_OFFSET(POCodeRow, rho_stride, 44);
ASM_OFFSET(POCodeRow, finite,    48);
ASM_OFFSET(POSpinSteps, u0,       0);
ASM_OFFSET(POSpinSteps, turn,    64);
ASM_OFFSET(POSpinSteps, steps,   72);
ASM_OFFSET(POSpinSteps, size,    76);
ASM_OFFSET(POSpinSteps, enough,  80);
ASM_OFFSET(POSpinSteps, rho_step, 88);
ASM_OFFSET(POSpinSteps, rhos,    96);
ASM_OFFSET(POSpinSteps, lanes,  100);

#define SELECT_CODES(bits, opt)                                             \
void ff_polaroverture_select_codes_##bits##_##opt(uint8_t *dst,             \
                                                  const uint8_t *a,         \
                                                  const uint8_t *b,         \
                                                  const uint16_t *codes,    \
                                                  unsigned cut,             \
                                                  ptrdiff_t width);
#define BLEND_UNIFORM(bits, opt)                                            \
void ff_polaroverture_blend_uniform_##bits##_##opt(uint8_t *dst,            \
                                                   const uint8_t *a,        \
                                                   const uint8_t *b,        \
                                                   unsigned weight,         \
                                                   ptrdiff_t width);
#define BLEND_RAMP(bits, opt)                                               \
void ff_polaroverture_blend_ramp_##bits##_##opt(uint8_t *dst,               \
                                                const uint8_t *a,           \
                                                const uint8_t *b,           \
                                                const uint16_t *codes,      \
                                                const PORamp *ramp,         \
                                                ptrdiff_t width);

SELECT_CODES(8, sse2)
SELECT_CODES(16, sse2)
SELECT_CODES(8, avx2)
SELECT_CODES(16, avx2)
BLEND_UNIFORM(8, avx2)
BLEND_UNIFORM(14, avx2)
BLEND_UNIFORM(16, avx2)
BLEND_RAMP(8, avx2)
BLEND_RAMP(14, avx2)
BLEND_RAMP(16, avx2)

av_cold void ff_polaroverture_dsp_init_x86(PolarOvertureDSPContext *dsp,
                                           int depth)
{
#if ARCH_X86_64
    int cpu_flags = av_get_cpu_flags();

    if (EXTERNAL_SSE2(cpu_flags))
        dsp->select_codes = depth > 8 ? ff_polaroverture_select_codes_16_sse2
                                      : ff_polaroverture_select_codes_8_sse2;
    if (EXTERNAL_AVX2_FAST(cpu_flags)) {
        if (depth > 14) {
            dsp->select_codes  = ff_polaroverture_select_codes_16_avx2;
            dsp->blend_uniform = ff_polaroverture_blend_uniform_16_avx2;
            dsp->blend_ramp    = ff_polaroverture_blend_ramp_16_avx2;
        } else if (depth > 8) {
            /* the mix in 16-bit lanes: samples below 2^14 */
            dsp->select_codes  = ff_polaroverture_select_codes_16_avx2;
            dsp->blend_uniform = ff_polaroverture_blend_uniform_14_avx2;
            dsp->blend_ramp    = ff_polaroverture_blend_ramp_14_avx2;
        } else {
            dsp->select_codes  = ff_polaroverture_select_codes_8_avx2;
            dsp->blend_uniform = ff_polaroverture_blend_uniform_8_avx2;
            dsp->blend_ramp    = ff_polaroverture_blend_ramp_8_avx2;
        }
    }
#endif
}

#define THRESHOLD_CODES(name, type, opt)                                    \
void ff_polaroverture_codes_##name##_##opt(uint16_t *codes, const type *table, \
                                           const POCodeRow *row,             \
                                           ptrdiff_t start, ptrdiff_t end);

#define THRESHOLD_CODES_ALL(opt)                                            \
    THRESHOLD_CODES(linear,      float,    opt)                             \
    THRESHOLD_CODES(spread,      float,    opt)                             \
    THRESHOLD_CODES(spin_linear, uint16_t, opt)                             \
    THRESHOLD_CODES(spin_spread, uint16_t, opt)

THRESHOLD_CODES_ALL(avx2)
THRESHOLD_CODES_ALL(avx512)

void ff_polaroverture_tile_range_avx2(uint16_t *lo, uint16_t *hi,
                                      const uint16_t *codes, ptrdiff_t stride,
                                      ptrdiff_t rows, ptrdiff_t tiles);

void ff_polaroverture_spin_reach_avx2(float *reach, const float *theta,
                                      const POSpinSteps *s);
void ff_polaroverture_spin_reach_avx512(float *reach, const float *theta,
                                        const POSpinSteps *s);

av_cold void ff_polaroverture_mask_dsp_init_x86(POMaskDSPContext *dsp)
{
#if ARCH_X86_64
    int cpu_flags = av_get_cpu_flags();

    if (EXTERNAL_AVX2_FAST(cpu_flags)) {
        dsp->codes_linear      = ff_polaroverture_codes_linear_avx2;
        dsp->codes_spread      = ff_polaroverture_codes_spread_avx2;
        dsp->codes_spin_linear = ff_polaroverture_codes_spin_linear_avx2;
        dsp->codes_spin_spread = ff_polaroverture_codes_spin_spread_avx2;
        dsp->tile_range        = ff_polaroverture_tile_range_avx2;
        dsp->spin_reach        = ff_polaroverture_spin_reach_avx2;
        dsp->spin_lanes        = 4;
    }
    if (EXTERNAL_AVX512(cpu_flags)) {
        dsp->codes_linear      = ff_polaroverture_codes_linear_avx512;
        dsp->codes_spread      = ff_polaroverture_codes_spread_avx512;
        dsp->codes_spin_linear = ff_polaroverture_codes_spin_linear_avx512;
        dsp->codes_spin_spread = ff_polaroverture_codes_spin_spread_avx512;
        dsp->spin_reach        = ff_polaroverture_spin_reach_avx512;
        dsp->spin_lanes        = 8;
    }
#endif
}
