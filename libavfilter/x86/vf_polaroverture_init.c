/*
 * polaroverture: x86 SIMD kernels (SSE2, AVX2)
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
 * Intrinsics in functions compiled for their own target, chosen at run time
 * by av_get_cpu_flags(), so the rest of the build needs no -mavx2. Each
 * kernel returns exactly what the C reference in vf_polaroverture_init.h
 * returns.
 */

#include <immintrin.h>
#include <stdint.h>

#include "config.h"
#include "libavutil/attributes.h"
#include "libavutil/cpu.h"
#include "libavfilter/polaroverture.h"

#define PO_MIX(a, b, w) \
    (((a) * (PO_WEIGHT_ONE - (w)) + (b) * (w) + PO_WEIGHT_ONE / 2) >> PO_WEIGHT_BITS)

/* Only mixed tiles reach the select kernels, so 1 <= cut <= 65535 and
 * "code < cut" is "code <= cut - 1", a saturating subtraction to zero. */

#define SSE2 av_unused __attribute__((target("sse2")))

static SSE2 void select_codes_8_sse2(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                                     const uint16_t *codes, unsigned cut, int width)
{
    const __m128i last = _mm_set1_epi16((int16_t)(cut - 1)), zero = _mm_setzero_si128();
    int x = 0;

    for (; x + 16 <= width; x += 16) {
        __m128i c0 = _mm_loadu_si128((const __m128i *)(codes + x));
        __m128i c1 = _mm_loadu_si128((const __m128i *)(codes + x + 8));
        __m128i m0 = _mm_cmpeq_epi16(_mm_subs_epu16(c0, last), zero);
        __m128i m1 = _mm_cmpeq_epi16(_mm_subs_epu16(c1, last), zero);
        __m128i m  = _mm_packs_epi16(m0, m1);
        __m128i va = _mm_loadu_si128((const __m128i *)(a + x));
        __m128i vb = _mm_loadu_si128((const __m128i *)(b + x));
        _mm_storeu_si128((__m128i *)(dst + x),
                         _mm_or_si128(_mm_and_si128(m, vb), _mm_andnot_si128(m, va)));
    }
    for (; x < width; x++)
        dst[x] = codes[x] < cut ? b[x] : a[x];
}

static SSE2 void select_codes_16_sse2(uint8_t *ddst, const uint8_t *aa, const uint8_t *bb,
                                      const uint16_t *codes, unsigned cut, int width)
{
    const __m128i last = _mm_set1_epi16((int16_t)(cut - 1)), zero = _mm_setzero_si128();
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;
    int x = 0;

    for (; x + 8 <= width; x += 8) {
        __m128i c  = _mm_loadu_si128((const __m128i *)(codes + x));
        __m128i m  = _mm_cmpeq_epi16(_mm_subs_epu16(c, last), zero);
        __m128i va = _mm_loadu_si128((const __m128i *)(a + x));
        __m128i vb = _mm_loadu_si128((const __m128i *)(b + x));
        _mm_storeu_si128((__m128i *)(dst + x),
                         _mm_or_si128(_mm_and_si128(m, vb), _mm_andnot_si128(m, va)));
    }
    for (; x < width; x++)
        dst[x] = codes[x] < cut ? b[x] : a[x];
}

#define AVX2 av_unused __attribute__((target("avx2")))

static AVX2 void select_codes_8_avx2(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                                     const uint16_t *codes, unsigned cut, int width)
{
    const __m256i last = _mm256_set1_epi16((int16_t)(cut - 1)), zero = _mm256_setzero_si256();
    int x = 0;

    for (; x + 32 <= width; x += 32) {
        __m256i c0 = _mm256_loadu_si256((const __m256i *)(codes + x));
        __m256i c1 = _mm256_loadu_si256((const __m256i *)(codes + x + 16));
        __m256i m0 = _mm256_cmpeq_epi16(_mm256_subs_epu16(c0, last), zero);
        __m256i m1 = _mm256_cmpeq_epi16(_mm256_subs_epu16(c1, last), zero);
        /* packs works within 128-bit lanes: put the quarters back in order */
        __m256i m  = _mm256_permute4x64_epi64(_mm256_packs_epi16(m0, m1), 0xD8);
        __m256i va = _mm256_loadu_si256((const __m256i *)(a + x));
        __m256i vb = _mm256_loadu_si256((const __m256i *)(b + x));
        _mm256_storeu_si256((__m256i *)(dst + x), _mm256_blendv_epi8(va, vb, m));
    }
    select_codes_8_sse2(dst + x, a + x, b + x, codes + x, cut, width - x);
}

static AVX2 void select_codes_16_avx2(uint8_t *ddst, const uint8_t *aa, const uint8_t *bb,
                                      const uint16_t *codes, unsigned cut, int width)
{
    const __m256i last = _mm256_set1_epi16((int16_t)(cut - 1)), zero = _mm256_setzero_si256();
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;
    int x = 0;

    for (; x + 16 <= width; x += 16) {
        __m256i c  = _mm256_loadu_si256((const __m256i *)(codes + x));
        __m256i m  = _mm256_cmpeq_epi16(_mm256_subs_epu16(c, last), zero);
        __m256i va = _mm256_loadu_si256((const __m256i *)(a + x));
        __m256i vb = _mm256_loadu_si256((const __m256i *)(b + x));
        _mm256_storeu_si256((__m256i *)(dst + x), _mm256_blendv_epi8(va, vb, m));
    }
    select_codes_16_sse2(ddst + 2 * x, aa + 2 * x, bb + 2 * x, codes + x, cut, width - x);
}

/*
 * 8-bit mix: a + ((b - a) * w + 2^14) >> 15 equals the C reference's
 * (a * (2^15 - w) + b * w + 2^14) >> 15, and pmulhrsw computes exactly that
 * rounding. w = 2^15 does not fit in 16 bits; 2^15 - 1 gives the same result
 * for every |b - a| <= 255.
 */
static AVX2 inline __m256i mix16x8(__m128i a8, __m128i b8, __m256i w)
{
    __m256i a = _mm256_cvtepu8_epi16(a8), b = _mm256_cvtepu8_epi16(b8);
    return _mm256_add_epi16(a, _mm256_mulhrs_epi16(_mm256_sub_epi16(b, a), w));
}

static AVX2 inline __m128i pack16to8(__m256i v)
{
    return _mm_packus_epi16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
}

/* 16-bit mix in 32-bit lanes: |b - a| * 2^15 + 2^14 stays below 2^31 */
static AVX2 inline __m256i mix32(__m256i a, __m256i b, __m256i w)
{
    __m256i d = _mm256_mullo_epi32(_mm256_sub_epi32(b, a), w);
    return _mm256_add_epi32(a, _mm256_srai_epi32(_mm256_add_epi32(d, _mm256_set1_epi32(1 << 14)), 15));
}

static AVX2 inline __m128i pack32to16(__m256i v)
{
    return _mm_packus_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
}

static AVX2 void blend_uniform_8_avx2(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                                      unsigned weight, int width)
{
    const __m256i w = _mm256_set1_epi16((int16_t)FFMIN(weight, PO_WEIGHT_ONE - 1));
    int x = 0;

    for (; x + 16 <= width; x += 16) {
        __m256i r = mix16x8(_mm_loadu_si128((const __m128i *)(a + x)),
                            _mm_loadu_si128((const __m128i *)(b + x)), w);
        _mm_storeu_si128((__m128i *)(dst + x), pack16to8(r));
    }
    for (; x < width; x++)
        dst[x] = PO_MIX(a[x], b[x], weight);
}

static AVX2 void blend_uniform_16_avx2(uint8_t *ddst, const uint8_t *aa, const uint8_t *bb,
                                       unsigned weight, int width)
{
    const __m256i w = _mm256_set1_epi32(weight);
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;
    int x = 0;

    for (; x + 8 <= width; x += 8) {
        __m256i va = _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(a + x)));
        __m256i vb = _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(b + x)));
        _mm_storeu_si128((__m128i *)(dst + x), pack32to16(mix32(va, vb, w)));
    }
    for (; x < width; x++)
        dst[x] = PO_MIX((unsigned)a[x], (unsigned)b[x], weight);
}

/* ff_polaroverture_ramp_weight() of eight codes, in 32-bit lanes */
static AVX2 inline __m256i ramp8(const uint16_t *codes, const PORamp *r)
{
    const __m256i half = _mm256_set1_epi32(1 << 14);
    __m256i c  = _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)codes));
    __m256i u  = _mm256_sub_epi32(_mm256_set1_epi32(r->k), c);
    __m256i x, x2, w;

    u  = _mm256_min_epi32(_mm256_max_epi32(u, _mm256_setzero_si256()), _mm256_set1_epi32(r->d));
    x  = _mm256_srli_epi32(_mm256_mullo_epi32(u, _mm256_set1_epi32(r->m)), 17);
    x2 = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(x, x), half), 15);
    w  = _mm256_sub_epi32(_mm256_set1_epi32(3 * PO_WEIGHT_ONE), _mm256_slli_epi32(x, 1));
    w  = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(x2, w), half), 15);
    return r->invert ? _mm256_sub_epi32(_mm256_set1_epi32(PO_WEIGHT_ONE), w) : w;
}

static AVX2 void blend_ramp_8_avx2(uint8_t *dst, const uint8_t *a, const uint8_t *b,
                                   const uint16_t *codes, const PORamp *ramp, int width)
{
    const __m256i top = _mm256_set1_epi32(PO_WEIGHT_ONE - 1);
    int x = 0;

    for (; x + 16 <= width; x += 16) {
        __m256i w0 = _mm256_min_epi32(ramp8(codes + x, ramp), top);
        __m256i w1 = _mm256_min_epi32(ramp8(codes + x + 8, ramp), top);
        __m256i w  = _mm256_permute4x64_epi64(_mm256_packs_epi32(w0, w1), 0xD8);
        __m256i r  = mix16x8(_mm_loadu_si128((const __m128i *)(a + x)),
                             _mm_loadu_si128((const __m128i *)(b + x)), w);
        _mm_storeu_si128((__m128i *)(dst + x), pack16to8(r));
    }
    for (; x < width; x++) {
        unsigned w = ff_polaroverture_ramp_weight(ramp, codes[x]);
        dst[x] = PO_MIX(a[x], b[x], w);
    }
}

static AVX2 void blend_ramp_16_avx2(uint8_t *ddst, const uint8_t *aa, const uint8_t *bb,
                                    const uint16_t *codes, const PORamp *ramp, int width)
{
    uint16_t *dst = (uint16_t *)ddst;
    const uint16_t *a = (const uint16_t *)aa, *b = (const uint16_t *)bb;
    int x = 0;

    for (; x + 8 <= width; x += 8) {
        __m256i va = _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(a + x)));
        __m256i vb = _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(b + x)));
        _mm_storeu_si128((__m128i *)(dst + x),
                         pack32to16(mix32(va, vb, ramp8(codes + x, ramp))));
    }
    for (; x < width; x++) {
        unsigned w = ff_polaroverture_ramp_weight(ramp, codes[x]);
        dst[x] = PO_MIX((unsigned)a[x], (unsigned)b[x], w);
    }
}

av_cold void ff_polaroverture_dsp_init_x86(PolarOvertureDSPContext *dsp, int depth)
{
    int flags = av_get_cpu_flags();

    if (flags & AV_CPU_FLAG_SSE2)
        dsp->select_codes = depth > 8 ? select_codes_16_sse2 : select_codes_8_sse2;
    if (flags & AV_CPU_FLAG_AVX2) {
        dsp->select_codes  = depth > 8 ? select_codes_16_avx2  : select_codes_8_avx2;
        dsp->blend_uniform = depth > 8 ? blend_uniform_16_avx2 : blend_uniform_8_avx2;
        dsp->blend_ramp    = depth > 8 ? blend_ramp_16_avx2    : blend_ramp_8_avx2;
    }
}
