/*
 * Copyright (c) 2026 the polaroverture developers
 *
 * This file is part of FFmpeg.
 *
 * FFmpeg is free software; you can redistribute it and/or modify
 * it under the terms of the GNU General Public License as published by
 * the Free Software Foundation; either version 2 of the License, or
 * (at your option) any later version.
 *
 * FFmpeg is distributed in the hope that it will be useful,
 * but WITHOUT ANY WARRANTY; without even the implied warranty of
 * MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.  See the
 * GNU General Public License for more details.
 *
 * You should have received a copy of the GNU General Public License along
 * with FFmpeg; if not, write to the Free Software Foundation, Inc.,
 * 51 Franklin Street, Fifth Floor, Boston, MA 02110-1301 USA.
 */

#include <math.h>
#include <string.h>

#include "checkasm.h"
#include "libavfilter/polaroverture_mask.h"
#include "libavfilter/vf_polaroverture_init.h"
#include "libavutil/mem_internal.h"

#define MAX_WIDTH 1024                  /* samples */
#define MAX_SHIFT 31                    /* samples: every misalignment */
#define SAMPLES   (MAX_WIDTH + MAX_SHIFT + 1)
#define BUF_SIZE  (SAMPLES * 2)

static void randomize_samples(uint8_t *buf, int depth)
{
    for (int i = 0; i < SAMPLES; i++) {
        if (depth > 8)
            ((uint16_t *)buf)[i] = rnd() & ((1 << depth) - 1);
        else
            buf[i] = rnd();
    }
}

/* codes around a threshold, so that both sides and the edge itself occur */
static void randomize_codes(uint16_t *codes, int around)
{
    for (int i = 0; i < SAMPLES; i++) {
        int c = rnd() & 1 ? rnd() & 0xFFFF : around + (int)(rnd() % 9) - 4;
        codes[i] = av_clip_uint16(c);
    }
}

/* a row of random width at a random misalignment; then the whole buffers,
 * past the row too, must match, so a kernel writing beyond it fails */
#define CHECK_ROWS(param)                                                   \
    for (int i = 0; i < 16; i++) {                                          \
        int width = i ? 1 + rnd() % MAX_WIDTH : MAX_WIDTH;                  \
        int shift = rnd() % (MAX_SHIFT + 1), off = shift * bps;             \
                                                                            \
        memset(dst_ref, 0x5A, BUF_SIZE);                                    \
        memset(dst_new, 0x5A, BUF_SIZE);                                    \
        call_ref(dst_ref + off, a + off, b + off, codes + shift, param,     \
                 width);                                                    \
        call_new(dst_new + off, a + off, b + off, codes + shift, param,     \
                 width);                                                    \
        if (memcmp(dst_ref, dst_new, BUF_SIZE))                             \
            fail();                                                         \
    }

static void check_polaroverture(int depth)
{
    LOCAL_ALIGNED_32(uint8_t,  a,       [BUF_SIZE]);
    LOCAL_ALIGNED_32(uint8_t,  b,       [BUF_SIZE]);
    LOCAL_ALIGNED_32(uint8_t,  dst_ref, [BUF_SIZE]);
    LOCAL_ALIGNED_32(uint8_t,  dst_new, [BUF_SIZE]);
    LOCAL_ALIGNED_32(uint16_t, codes,   [SAMPLES]);
    const int bps = depth > 8 ? 2 : 1;
    PolarOvertureDSPContext dsp;

    ff_polaroverture_dsp_init(&dsp, depth);
    randomize_samples(a, depth);
    randomize_samples(b, depth);

    if (check_func(dsp.select_codes, "polaroverture_select_codes_%d", depth)) {
        declare_func(void, uint8_t *dst, const uint8_t *a, const uint8_t *b,
                     const uint16_t *codes, unsigned cut, ptrdiff_t width);
        /* mixed tiles only: 1 <= cut <= 65535 */
        unsigned cut = 1 + rnd() % 65535;

        randomize_codes(codes, cut);
        CHECK_ROWS(cut)
        bench_new(dst_new, a, b, codes, cut, MAX_WIDTH);
    }

    if (check_func(dsp.blend_uniform, "polaroverture_blend_uniform_%d",
                   depth)) {
        declare_func(void, uint8_t *dst, const uint8_t *a, const uint8_t *b,
                     unsigned weight, ptrdiff_t width);
        static const unsigned edge_weights[] = {
            1, PO_WEIGHT_ONE / 2, PO_WEIGHT_ONE - 1
        };

        for (int w = 0; w < FF_ARRAY_ELEMS(edge_weights) + 4; w++) {
            unsigned weight = w < FF_ARRAY_ELEMS(edge_weights) ?
                              edge_weights[w] :
                              1 + rnd() % (PO_WEIGHT_ONE - 1);
            for (int i = 0; i < 4; i++) {
                int width = i ? 1 + rnd() % MAX_WIDTH : MAX_WIDTH;
                int off = (rnd() % (MAX_SHIFT + 1)) * bps;

                memset(dst_ref, 0x5A, BUF_SIZE);
                memset(dst_new, 0x5A, BUF_SIZE);
                call_ref(dst_ref + off, a + off, b + off, weight, width);
                call_new(dst_new + off, a + off, b + off, weight, width);
                if (memcmp(dst_ref, dst_new, BUF_SIZE))
                    fail();
            }
        }
        bench_new(dst_new, a, b, PO_WEIGHT_ONE / 3, MAX_WIDTH);
    }

    if (check_func(dsp.blend_ramp, "polaroverture_blend_ramp_%d", depth)) {
        declare_func(void, uint8_t *dst, const uint8_t *a, const uint8_t *b,
                     const uint16_t *codes, const PORamp *ramp,
                     ptrdiff_t width);
        PORamp ramp;

        for (int r = 0; r < 8; r++) {
            /* narrow and wide ramps, reaching 0 below, inside and above
             * the codes */
            unsigned d = r & 1 ? 1 + rnd() % 64 : 1 + rnd() % 65535;

            ff_polaroverture_ramp_init(&ramp, rnd() % (2 * 65536), d, r & 2);
            randomize_codes(codes, ramp.k - ramp.d / 2);
            CHECK_ROWS(&ramp)
        }
        bench_new(dst_new, a, b, codes, &ramp, MAX_WIDTH);
    }
}

/* 1 / |f| by direction: smooth values, with poles, zeros and NaN among
 * them */
static void randomize_curve(float *dir)
{
    for (int i = 0; i < PO_CURVE_STEPS + 2; i++) {
        unsigned kind = rnd() % 64;
        dir[i] = !kind     ? 0.0f :
                 kind == 1 ? INFINITY :
                 kind == 2 ? NAN :
                 (rnd() & 0xFFFFFF) / (float)(1 << 23);
    }
}

/* a spin map of SPIN_QUARTER directions a quadrant and SPIN_RHOS columns:
 * reveal times, some never */
#define SPIN_QUARTER 64
#define SPIN_RHOS    64
#define SPIN_STRIDE  (SPIN_RHOS + 2)
#define SPIN_SIZE    ((4 * SPIN_QUARTER + 2) * SPIN_STRIDE)

static void randomize_reveal(uint16_t *reveal, int finite)
{
    for (int i = 0; i < SPIN_SIZE; i++)
        reveal[i] = finite || rnd() % 16 ? rnd() % (PO_REVEAL_ONE + 1)
                                         : PO_REVEAL_NEVER;
}

/* a row segment as the mask builder makes them, and odd ones: the center
 * on a sample, rows through it, every quadrant and subsampling */
/* a finite float of any magnitude and sign */
static float any_float(void)
{
    for (;;) {
        union { uint32_t u; float f; } v = { .u = rnd() };
        if (isfinite(v.f))
            return v.f;
    }
}

static void randomize_code_row(POCodeRow *row, int i, int spin)
{
    float dy = i & 3 ? (int)(rnd() % 4001) / 2.0f - 1000 : 0;
    int quarter = spin ? SPIN_QUARTER : PO_CURVE_STEPS / 4;

    row->step    = 1 << (rnd() % 3);
    row->dx0     = i & 3 ? -((int)(rnd() % 4400) / 4.0f - 100)
                         : -(float)(rnd() % MAX_WIDTH);
    /* a center beyond float range: infinite dx and r */
    if (i % 16 == 5)
        row->dx0 = i & 16 ? INFINITY : -INFINITY;
    /* a center of any magnitude, and one far enough that scaling the
     * direction before the division would overflow */
    if (i % 8 == 6) {
        float far = ldexpf(1 + (rnd() & 0xFFFF) / 65536.0f, 100 + rnd() % 28);
        row->dx0 = i & 8 ? any_float() : rnd() & 1 ? far : -far;
        dy       = i & 8 ? (rnd() & 1 ? far : -far) : any_float();
    }
    row->dy2     = dy * dy;
    row->ady     = fabsf(dy);
    row->num_x   = rnd() & 1;
    /* the far coordinate's term counts */
    if (i % 8 == 6)
        row->num_x = !(i & 8);
    row->num_y   = 1 - row->num_x;
    row->inv_radius = 1 / (1 + (rnd() % 400000) / 100.0f);
    row->quarter = quarter;
    row->base    = (rnd() % 4) * quarter;
    /* the map reaching from a quarter of the row to beyond it */
    row->rho_scale  = SPIN_RHOS / (float)(256 + rnd() % 4096);
    row->rho_last   = SPIN_RHOS;
    row->rho_stride = SPIN_STRIDE;
    row->finite     = 0;
}

/* a threshold kernel against its C reference on tables[0] and, where i & 8,
 * tables[1], in whole rows and segments starting and ending anywhere */
#define CHECK_CODES(kernel, name, type, spin, tables)                       \
    if (check_func(kernel, "polaroverture_codes_%s", name)) {               \
        declare_func(void, uint16_t *codes, const type *table,              \
                     const POCodeRow *row, ptrdiff_t start, ptrdiff_t end); \
                                                                            \
        for (int i = 0; i < 32; i++) {                                      \
            int start = i < 4 ? 0 : rnd() % MAX_WIDTH;                      \
            int end   = i < 4 ? MAX_WIDTH                                   \
                              : start + 1 + rnd() % (MAX_WIDTH - start);    \
            const type *table = tables[!!(i & 8)];                          \
                                                                            \
            randomize_code_row(&row, i, spin);                              \
            /* the map without never may say so (POCodeRow.finite) */       \
            row.finite = spin && (i & 8) && (i & 16);                       \
            memset(codes_ref, 0x5A, SAMPLES * sizeof(*codes_ref));          \
            memset(codes_new, 0x5A, SAMPLES * sizeof(*codes_new));          \
            call_ref(codes_ref, table, &row, start, end);                   \
            call_new(codes_new, table, &row, start, end);                   \
            if (memcmp(codes_ref, codes_new, SAMPLES * sizeof(*codes_ref))) \
                fail();                                                     \
        }                                                                   \
        row.finite = 0;                                                     \
        bench_new(codes_new, tables[0], &row, 0, MAX_WIDTH);                \
    }

static void check_thresholds(void)
{
    static float dir[PO_CURVE_STEPS + 2];
    /* a map with never and one without */
    static uint16_t reveal[SPIN_SIZE], finite_reveal[SPIN_SIZE];
    const float *const dirs[2] = { dir, dir };
    const uint16_t *const maps[2] = { reveal, finite_reveal };
    LOCAL_ALIGNED_32(uint16_t, codes_ref, [SAMPLES]);
    LOCAL_ALIGNED_32(uint16_t, codes_new, [SAMPLES]);
    POMaskDSPContext dsp;
    POCodeRow row;

    ff_polaroverture_mask_dsp_init(&dsp);
    randomize_curve(dir);
    randomize_reveal(reveal, 0);
    randomize_reveal(finite_reveal, 1);

    CHECK_CODES(dsp.codes_linear,      "linear",      float,    0, dirs)
    CHECK_CODES(dsp.codes_spread,      "spread",      float,    0, dirs)
    CHECK_CODES(dsp.codes_spin_linear, "spin_linear", uint16_t, 1, maps)
    CHECK_CODES(dsp.codes_spin_spread, "spin_spread", uint16_t, 1, maps)

    if (check_func(dsp.tile_range, "polaroverture_tile_range")) {
        declare_func(void, uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                     ptrdiff_t stride, ptrdiff_t rows, ptrdiff_t tiles);
        enum { TILES = MAX_WIDTH / PO_TILE_W };
        LOCAL_ALIGNED_32(uint16_t, lo_ref, [TILES + 1]);
        LOCAL_ALIGNED_32(uint16_t, hi_ref, [TILES + 1]);
        LOCAL_ALIGNED_32(uint16_t, lo_new, [TILES + 1]);
        LOCAL_ALIGNED_32(uint16_t, hi_new, [TILES + 1]);
        static uint16_t codes[PO_TILE_H * MAX_WIDTH + 16];

        for (int i = 0; i < 16; i++) {
            /* any number of rows and tiles, codes spanning all or a few
             * values, at any misalignment */
            int rows  = 1 + rnd() % PO_TILE_H;
            int tiles = i ? rnd() % (TILES + 1) : TILES;
            int shift = rnd() % 16;
            int stride = tiles * PO_TILE_W +
                         rnd() % (MAX_WIDTH - tiles * PO_TILE_W + 1);
            unsigned mask = i & 1 ? 0xFFFF : 0x00FF;

            for (int k = 0; k < FF_ARRAY_ELEMS(codes); k++)
                codes[k] = i & 2 ? 0xFF00 | (rnd() & mask) : rnd() & mask;
            memset(lo_ref, 0x5A, (TILES + 1) * 2);
            memset(hi_ref, 0x5A, (TILES + 1) * 2);
            memset(lo_new, 0x5A, (TILES + 1) * 2);
            memset(hi_new, 0x5A, (TILES + 1) * 2);
            call_ref(lo_ref, hi_ref, codes + shift, stride, rows, tiles);
            call_new(lo_new, hi_new, codes + shift, stride, rows, tiles);
            if (memcmp(lo_ref, lo_new, (TILES + 1) * 2) ||
                memcmp(hi_ref, hi_new, (TILES + 1) * 2))
                fail();
        }
        bench_new(lo_new, hi_new, codes, MAX_WIDTH, PO_TILE_H, TILES);
    }
}

/*
 * Whether the functions of dsp are tested with lanes directions: a SIMD
 * version takes its own number, which names it; the C version, each name's
 * reference (checkasm's first version, the one newer versions compare
 * with), takes any.
 */
static int spin_lanes_tested(const POMaskDSPContext *dsp, int lanes)
{
    return dsp->spin_lanes == lanes || !dsp->spin_lanes;
}

/* the reach of a curve turning by random amounts, theta tables with zeros,
 * poles and NaN, directions anywhere in the turn, stopping early or not */
static void check_spin_reach(int lanes)
{
    static float theta[PO_CURVE_STEPS + 2];
    enum { REACH = PO_SPIN_LANES * (PO_SPIN_STEPS + 2) };
    LOCAL_ALIGNED_32(float, reach_ref, [REACH]);
    LOCAL_ALIGNED_32(float, reach_new, [REACH]);
    POMaskDSPContext dsp;
    POSpinSteps steps = { .steps = PO_SPIN_STEPS, .size = PO_CURVE_STEPS };

    ff_polaroverture_mask_dsp_init(&dsp);
    randomize_curve(theta);
    steps.lanes = lanes;
    if (!spin_lanes_tested(&dsp, lanes) ||
        !check_func(dsp.spin_reach, "polaroverture_spin_reach_x%d", lanes))
        return;
    declare_func(void, float *reach, const float *theta, const POSpinSteps *s);
    for (int i = 0; i < 16; i++) {
        /* no turn, a little, up to the option's 1000 radians either way */
        double spin = i ? ((int)(rnd() % 2000001) - 1000000) / 1000.0 : 0;

        steps.turn = spin * (PO_CURVE_STEPS / (2 * M_PI)) / PO_SPIN_STEPS;
        for (int k = 0; k < steps.lanes; k++)
            steps.u0[k] = (rnd() % (1u << 30)) / (double)(1u << 30) *
                          PO_CURVE_STEPS;
        /* all steps, or up to where all have reached a random reach */
        steps.enough = i & 1 ? INFINITY : (rnd() % 4096) / 2048.0;
        memset(reach_ref, 0x5A, REACH * sizeof(*reach_ref));
        memset(reach_new, 0x5A, REACH * sizeof(*reach_new));
        call_ref(reach_ref, theta, &steps);
        call_new(reach_new, theta, &steps);
        if (memcmp(reach_ref, reach_new, REACH * sizeof(*reach_ref)))
            fail();
    }
    bench_new(reach_new, theta, &steps);
}

void checkasm_check_vf_polaroverture(void)
{
    check_thresholds();
    for (int lanes = 4; lanes <= PO_SPIN_LANES; lanes *= 2) {
        check_spin_reach(lanes);
    }
    report("polaroverture_codes");

    check_polaroverture(8);
    report("polaroverture_8");

    check_polaroverture(14);
    report("polaroverture_14");

    check_polaroverture(16);
    report("polaroverture_16");
}
