/*
 * Unit tests of the polaroverture pixel kernels: the C references of
 * vf_polaroverture_init.h against a naive per-sample mix computed in double
 * precision, at every depth from 8 to 16 bits. The SIMD versions against
 * the C references are checkasm's (tests/checkasm/vf_polaroverture.c).
 */

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libavutil/common.h"
#include "libavutil/cpu.h"
#include "libavfilter/polaroverture_mask.h"
#include "libavfilter/vf_polaroverture_init.h"

#define MAX_WIDTH 333

static uint32_t rng_state = 1;

static uint32_t rnd(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

/* round-half-up of the exact mix a + (b - a) * w / PO_WEIGHT_ONE */
static unsigned naive_mix(unsigned a, unsigned b, unsigned w)
{
    return (unsigned)floor(a + ((double)b - a) * w / PO_WEIGHT_ONE + 0.5);
}

static void fill(uint16_t *p, int n, int depth)
{
    for (int i = 0; i < n; i++)
        p[i] = rnd() & ((1 << depth) - 1);
}

static PORamp make_ramp(int k, unsigned d, int invert)
{
    PORamp r;

    ff_polaroverture_ramp_init(&r, k, d, invert);
    return r;
}

START_TEST(test_ramp_weight)
{
    /* the fixed-point ramp follows smoothstep((k - code) / d) within 5 in
     * 32768 (the position and the cube are each rounded to 15 bits), and is
     * exactly 0 and PO_WEIGHT_ONE on its plateaus, which is what the
     * filter's tile classes rely on */
    for (int iter = 0; iter < 200; iter++) {
        unsigned d = 1 + rnd() % 32760;
        int k = rnd() % 70000;
        int invert = rnd() & 1;
        PORamp r = make_ramp(k, d, invert);

        for (unsigned c = 0; c < 65536; c += 1 + rnd() % 97) {
            double u = av_clipd((k - (double)c) / d, 0, 1);
            double want = u * u * (3 - 2 * u) * PO_WEIGHT_ONE;
            unsigned got = ff_polaroverture_ramp_weight(&r, c);
            if (invert)
                want = PO_WEIGHT_ONE - want;
            ck_assert_msg(fabs(got - want) <= 5, "k %d d %u code %u: %u, want %.1f", k, d, c, got, want);
            if ((int)c >= k)
                ck_assert_uint_eq(got, invert ? PO_WEIGHT_ONE : 0);
            if ((int)c <= k - (int)d)
                ck_assert_uint_eq(got, invert ? 0 : PO_WEIGHT_ONE);
        }
    }
}
END_TEST

START_TEST(test_blend_ramp)
{
    const int depth = 8 + _i;
    PolarOvertureDSPContext dsp;
    uint16_t codes[MAX_WIDTH], a16[MAX_WIDTH + 2], b16[MAX_WIDTH + 2], d16[MAX_WIDTH + 2];
    uint8_t a8[MAX_WIDTH + 2], b8[MAX_WIDTH + 2], d8[MAX_WIDTH + 2];

    av_force_cpu_flags(0);
    ff_polaroverture_dsp_init(&dsp, depth);
    av_force_cpu_flags(-1);

    for (int iter = 0; iter < 200; iter++) {
        int width = 1 + rnd() % MAX_WIDTH;
        int off = rnd() & 1; /* unaligned rows too */
        PORamp r = make_ramp(rnd() % 40000, 1 + rnd() % 20000, rnd() & 1);

        for (int x = 0; x < width; x++)
            codes[x] = rnd() % 7 == 0 ? 65535 : rnd() % 40000;
        fill(a16, MAX_WIDTH + 2, depth);
        fill(b16, MAX_WIDTH + 2, depth);
        memset(d16, 0xaa, sizeof(d16));
        memset(d8, 0xaa, sizeof(d8));
        for (int x = 0; x < MAX_WIDTH + 2; x++) {
            a8[x] = a16[x];
            b8[x] = b16[x];
        }

        if (depth == 8)
            dsp.blend_ramp(d8 + off, a8 + off, b8 + off, codes, &r, width);
        else
            dsp.blend_ramp((uint8_t *)(d16 + off), (uint8_t *)(a16 + off),
                           (uint8_t *)(b16 + off), codes, &r, width);

        for (int x = 0; x < width; x++) {
            unsigned want = naive_mix(depth == 8 ? a8[x + off] : a16[x + off],
                                      depth == 8 ? b8[x + off] : b16[x + off],
                                      ff_polaroverture_ramp_weight(&r, codes[x]));
            unsigned got = depth == 8 ? d8[x + off] : d16[x + off];
            ck_assert_msg(got == want, "depth %d width %d x %d: got %u want %u",
                          depth, width, x, got, want);
        }
        /* nothing written past the row */
        if (depth == 8)
            ck_assert_uint_eq(d8[width + off], 0xaa);
        else
            ck_assert_uint_eq(d16[width + off], 0xaaaa);
    }
}
END_TEST

START_TEST(test_blend_uniform)
{
    const int depth = 8 + _i;
    PolarOvertureDSPContext dsp;
    uint16_t a16[MAX_WIDTH], b16[MAX_WIDTH], d16[MAX_WIDTH + 1];
    uint8_t a8[MAX_WIDTH], b8[MAX_WIDTH], d8[MAX_WIDTH + 1];

    av_force_cpu_flags(0);
    ff_polaroverture_dsp_init(&dsp, depth);
    av_force_cpu_flags(-1);
    for (int iter = 0; iter < 200; iter++) {
        int width = 1 + rnd() % MAX_WIDTH;
        unsigned w = 1 + rnd() % (PO_WEIGHT_ONE - 1);

        fill(a16, MAX_WIDTH, depth);
        fill(b16, MAX_WIDTH, depth);
        for (int x = 0; x < MAX_WIDTH; x++) {
            a8[x] = a16[x];
            b8[x] = b16[x];
        }
        memset(d16, 0x55, sizeof(d16));
        memset(d8, 0x55, sizeof(d8));
        if (depth == 8)
            dsp.blend_uniform(d8, a8, b8, w, width);
        else
            dsp.blend_uniform((uint8_t *)d16, (uint8_t *)a16, (uint8_t *)b16, w, width);
        for (int x = 0; x < width; x++) {
            unsigned want = naive_mix(depth == 8 ? a8[x] : a16[x],
                                      depth == 8 ? b8[x] : b16[x], w);
            ck_assert_uint_eq(depth == 8 ? d8[x] : d16[x], want);
        }
        ck_assert_uint_eq(depth == 8 ? d8[width] : d16[width], depth == 8 ? 0x55 : 0x5555);
    }
}
END_TEST

START_TEST(test_extremes_16bit)
{
    /* full-scale 16-bit samples must not overflow the 32-bit mix */
    PolarOvertureDSPContext dsp;
    PORamp r = make_ramp(2, 2, 0);  /* weights 1, 1/2, 0 for codes 0, 1, 2 */
    uint16_t a[4] = { 0, 65535, 0, 65535 }, b[4] = { 65535, 0, 65535, 65535 };
    uint16_t codes[4] = { 0, 1, 2, 65535 }, d[4];

    ff_polaroverture_dsp_init(&dsp, 16);
    dsp.blend_ramp((uint8_t *)d, (uint8_t *)a, (uint8_t *)b, codes, &r, 4);
    ck_assert_uint_eq(d[0], 65535);
    ck_assert_uint_eq(d[1], naive_mix(65535, 0, ff_polaroverture_ramp_weight(&r, 1)));
    ck_assert_uint_eq(d[2], 0);
    ck_assert_uint_eq(d[3], 65535);
    dsp.blend_uniform((uint8_t *)d, (uint8_t *)a, (uint8_t *)b, PO_WEIGHT_ONE - 1, 4);
    ck_assert_uint_eq(d[0], naive_mix(0, 65535, PO_WEIGHT_ONE - 1));
    ck_assert_uint_eq(d[1], naive_mix(65535, 0, PO_WEIGHT_ONE - 1));
}
END_TEST

START_TEST(test_select_codes)
{
    const int depth = 8 + _i;
    PolarOvertureDSPContext dsp;
    uint16_t codes[MAX_WIDTH], a16[MAX_WIDTH], b16[MAX_WIDTH], d16[MAX_WIDTH + 1];
    uint8_t a8[MAX_WIDTH], b8[MAX_WIDTH], d8[MAX_WIDTH + 1];

    av_force_cpu_flags(0);
    ff_polaroverture_dsp_init(&dsp, depth);
    av_force_cpu_flags(-1);
    for (int iter = 0; iter < 200; iter++) {
        int width = 1 + rnd() % MAX_WIDTH;
        unsigned cut = 1 + rnd() % 65535;

        for (int x = 0; x < width; x++)
            codes[x] = rnd() % 5 == 0 ? cut - 1 + rnd() % 2 : rnd() & 0xffff;
        fill(a16, MAX_WIDTH, depth);
        fill(b16, MAX_WIDTH, depth);
        for (int x = 0; x < MAX_WIDTH; x++) {
            a8[x] = a16[x];
            b8[x] = b16[x];
        }
        memset(d8, 0x33, sizeof(d8));
        memset(d16, 0x33, sizeof(d16));
        if (depth == 8)
            dsp.select_codes(d8, a8, b8, codes, cut, width);
        else
            dsp.select_codes((uint8_t *)d16, (uint8_t *)a16, (uint8_t *)b16, codes, cut, width);
        for (int x = 0; x < width; x++) {
            unsigned want = codes[x] < cut ? (depth == 8 ? b8[x] : b16[x])
                                           : (depth == 8 ? a8[x] : a16[x]);
            ck_assert_uint_eq(depth == 8 ? d8[x] : d16[x], want);
        }
        ck_assert_uint_eq(depth == 8 ? d8[width] : d16[width], depth == 8 ? 0x33 : 0x3333);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("polaroverture_kernels");
    TCase *tc = tcase_create("kernels");
    SRunner *sr;
    int failed;

    /* every depth from 8 to 16 bits */
    tcase_add_test(tc, test_ramp_weight);
    tcase_add_loop_test(tc, test_blend_ramp, 0, 9);
    tcase_add_loop_test(tc, test_blend_uniform, 0, 9);
    tcase_add_test(tc, test_extremes_16bit);
    tcase_add_loop_test(tc, test_select_codes, 0, 9);
    suite_add_tcase(s, tc);

    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
