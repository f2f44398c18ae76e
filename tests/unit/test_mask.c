/*
 * Unit tests of the polaroverture mask math. The unit is included, as
 * FFmpeg's own tests do, so that its static functions can be tested.
 */

#include <check.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "libavutil/eval.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavfilter/polaroverture_mask.c"

/* the kernels the masks are built with (set up by main) */
static POMaskDSPContext dsp;

/* switching threshold T of the sample at (x, y) of a plane, as the masks
 * have it */
static double threshold_at(const POCurve *curve, const POPolarParams *pp,
                           int x, int y)
{
    POCodeRow row[2];
    int split;

    code_rows(row, &split, pp, x + 1, y);
    if (pp->spin)
        return ff_polaroverture_row_reveal(pp->spin->reveal, &row[x >= split],
                                           x);
    return ff_polaroverture_row_threshold(curve->rdir, &row[x >= split], x);
}

static uint16_t linear_code(double t)
{
    return ff_polaroverture_code_linear(t);
}

static POCurve *sample(const char *curve, double w, double h)
{
    AVExpr *e = NULL;
    POCurve *absf = av_malloc(sizeof(*absf));

    ck_assert_ptr_nonnull(absf);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, curve, NULL, NULL, 0), 0);
    ff_polaroverture_curve_sample(absf, e, w, h, 1);
    av_expr_free(e);
    return absf;
}

/* T = r / (R |f(theta)|) at pixel (x, y) for a centre and the analytic f */
static double expected_t(double fabs_theta, double x0, double y0, double radius,
                         int x, int y)
{
    return hypot(x - x0, y - y0) / (radius * fabs_theta);
}

typedef struct PresetCase {
    const char *name;
    double (*f)(double theta);
} PresetCase;

static double f_cos(double t)        { return cos(t); }
static double f_sin2(double t)       { return sin(2 * t); }
static double f_cos2(double t)       { return cos(2 * t); }
static double f_cossin(double t)     { return cos(t) + sin(t); }
static double f_cosec3(double t)     { return 0.25 / sin(3 * t); }
static double f_circle(double t)     { return 1; }
static double f_cardioid(double t)   { return 1 + cos(t); }
static double f_rose3(double t)      { return cos(3 * t); }
static double f_lemniscate(double t) { return sqrt(fmax(cos(2 * t), 0)); }

static const PresetCase presets[] = {
    { "cos", f_cos }, { "sin2", f_sin2 }, { "cos2", f_cos2 },
    { "cossin", f_cossin }, { "cosec3", f_cosec3 }, { "circle", f_circle },
    { "cardioid", f_cardioid }, { "rose3", f_rose3 }, { "rose4", f_cos2 },
    { "lemniscate", f_lemniscate },
};

/* pixels around the centre at assorted angles, none on a zero or pole */
static const int points[][2] = {
    { 13, 4 }, { 3, 11 }, { -7, 5 }, { -9, -2 }, { 2, -15 }, { 17, -6 },
};

START_TEST(test_preset_thresholds)
{
    const PresetCase *pc = &presets[_i];
    POPolarParams pp = { .x0 = 40, .y0 = 30, .radius = 80 };
    POCurve *absf = sample(pc->name, 80, 60);

    for (int k = 0; k < (int)(sizeof(points) / sizeof(points[0])); k++) {
        int x = 40 + points[k][0], y = 30 + points[k][1];
        double theta = atan2(points[k][1], points[k][0]);
        double f = fabs(pc->f(theta));
        double got = threshold_at(absf, &pp, x, y);

        if (!(f > 0)) {
            ck_assert_msg(isinf(got), "%s at (%d,%d): T=%g, expected inf", pc->name, x, y, got);
            continue;
        }
        ck_assert_msg(fabs(got - expected_t(f, pp.x0, pp.y0, pp.radius, x, y)) <=
                      1e-6 * expected_t(f, pp.x0, pp.y0, pp.radius, x, y),
                      "%s at (%d,%d): T=%.9g, expected %.9g", pc->name, x, y, got,
                      expected_t(f, pp.x0, pp.y0, pp.radius, x, y));
    }
    av_free(absf);
}
END_TEST

START_TEST(test_exact_axis_values)
{
    /* on the +x axis cos is 1 and cardioid 2; straight down (theta = pi/2)
     * cos is 0: that ray never switches before p = 1 */
    POPolarParams pp = { .x0 = 10, .y0 = 10, .radius = 100 };
    POCurve *absf = sample("cos", 20, 20);
    /* thresholds are single precision: within a few float ulps */
    ck_assert_double_eq_tol(threshold_at(absf, &pp, 15, 10), 0.05, 1e-8);
    ck_assert_uint_eq(linear_code(threshold_at(absf, &pp, 10, 17)),
                      PO_CODE_NEVER);
    av_free(absf);

    absf = sample("cardioid", 20, 20);
    ck_assert_double_eq_tol(threshold_at(absf, &pp, 18, 10), 0.04, 1e-8);
    av_free(absf);
}
END_TEST

START_TEST(test_chroma_positions_420)
{
    /* 4:2:0 chroma sample (i, j) sits at luma (2i, 2j + 0.5) */
    POPolarParams pp = { .x0 = 7.25, .y0 = 3.5, .radius = 50, .log2_sx = 1, .log2_sy = 1 };
    POCurve *absf = sample("circle", 16, 16);

    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 8; i++)
            ck_assert_double_eq_tol(threshold_at(absf, &pp, i, j),
                                    hypot(2 * i - 7.25, 2 * j + 0.5 - 3.5) / 50, 1e-7);
    av_free(absf);
}
END_TEST

START_TEST(test_chroma_positions_422)
{
    /* 4:2:2 chroma sample (i, j) sits at luma (2i, j) */
    POPolarParams pp = { .x0 = 5, .y0 = 2.5, .radius = 40, .log2_sx = 1 };
    POCurve *absf = sample("circle", 16, 16);

    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 8; i++)
            ck_assert_double_eq_tol(threshold_at(absf, &pp, i, j),
                                    hypot(2 * i - 5, j - 2.5) / 40, 1e-7);
    av_free(absf);
}
END_TEST

START_TEST(test_centre_off_frame)
{
    /* centre left of and above the frame: every T is positive and grows
     * away from the centre along the row */
    POPolarParams pp = { .x0 = -30, .y0 = -12.5, .radius = 40 };
    POCurve *absf = sample("circle", 64, 48);
    POMask m;

    ck_assert_int_eq(ff_polaroverture_mask_alloc(&m, 64, 48), 0);
    ff_polaroverture_mask_build(&m, absf, &pp, &dsp, PO_CODES_LINEAR);
    for (int y = 0; y < 48; y++) {
        const uint16_t *row = m.codes + y * 64;
        ck_assert_uint_gt(row[0], 0);
        for (int x = 1; x < 64; x++)
            ck_assert_uint_ge(row[x], row[x - 1]);
    }
    /* the far corner is at r = hypot(93, 59.5) > 2 * 40: beyond any soft edge */
    ck_assert_uint_eq(m.codes[47 * 64 + 63], PO_CODE_NEVER);
    ff_polaroverture_mask_free(&m);
    av_free(absf);
}
END_TEST

START_TEST(test_nonfinite_curves)
{
    POPolarParams pp = { .x0 = 4, .y0 = 4, .radius = 8 };
    POCurve *absf;

    /* 0/0 is NaN everywhere: nothing switches (T is NaN) */
    absf = sample("0/0", 8, 8);
    ck_assert(isnan(threshold_at(absf, &pp, 1, 2)));
    ck_assert_uint_eq(linear_code(threshold_at(absf, &pp, 1, 2)),
                      PO_CODE_NEVER);
    av_free(absf);

    /* 1/0 is infinite everywhere: everything switches at once */
    absf = sample("1/0", 8, 8);
    ck_assert_double_eq(threshold_at(absf, &pp, 1, 2), 0);
    av_free(absf);

    /* sqrt of a negative number is NaN; zero is zero */
    absf = sample("sqrt(-1-theta*theta)", 8, 8);
    ck_assert_uint_eq(linear_code(threshold_at(absf, &pp, 7, 1)),
                      PO_CODE_NEVER);
    av_free(absf);
    absf = sample("0", 8, 8);
    ck_assert(isinf(threshold_at(absf, &pp, 7, 1)));
    av_free(absf);
}
END_TEST

START_TEST(test_codes)
{
    ck_assert_uint_eq(linear_code(0), 0);
    ck_assert_uint_eq(linear_code(1), PO_CODE_ONE);
    ck_assert_uint_eq(linear_code(1.0000001), PO_CODE_ONE + 1);
    ck_assert_uint_eq(linear_code(PO_T_MAX), 2 * PO_CODE_ONE);
    ck_assert_uint_eq(linear_code(PO_T_MAX * 1.0000001), PO_CODE_NEVER);
    ck_assert_uint_eq(linear_code(NAN), PO_CODE_NEVER);
    ck_assert_uint_eq(linear_code(INFINITY), PO_CODE_NEVER);
    /* the paper's p = k/8 are whole codes, so T = k/8 switches exactly at k/8 */
    for (int k = 1; k < 8; k++)
        ck_assert_uint_eq(linear_code(k / 8.0), k * (PO_CODE_ONE / 8));
    ck_assert_uint_eq(linear_code(1e-9), 1);
}
END_TEST

START_TEST(test_tiles)
{
    POPolarParams pp = { .x0 = 50.5, .y0 = 20, .radius = 100 };
    POCurve *absf = sample("rose3", 150, 37);
    POMask m;

    ck_assert_int_eq(ff_polaroverture_mask_alloc(&m, 150, 37), 0);
    ck_assert_int_eq(m.tiles_x, 3);
    ck_assert_int_eq(m.tiles_y, 3);
    ff_polaroverture_mask_build(&m, absf, &pp, &dsp, PO_CODES_LINEAR);
    for (int ty = 0; ty < m.tiles_y; ty++)
        for (int tx = 0; tx < m.tiles_x; tx++) {
            unsigned lo = 65535, hi = 0;
            for (int y = ty * PO_TILE_H; y < 37 && y < (ty + 1) * PO_TILE_H; y++)
                for (int x = tx * PO_TILE_W; x < 150 && x < (tx + 1) * PO_TILE_W; x++) {
                    unsigned c = m.codes[y * 150 + x];
                    lo = c < lo ? c : lo;
                    hi = c > hi ? c : hi;
                }
            ck_assert_uint_eq(m.tile_min[ty * m.tiles_x + tx], lo);
            ck_assert_uint_eq(m.tile_max[ty * m.tiles_x + tx], hi);
        }
    ff_polaroverture_mask_free(&m);
    av_free(absf);
}
END_TEST

START_TEST(test_parse_errors)
{
    AVExpr *e = NULL;

    ck_assert_int_lt(ff_polaroverture_curve_parse(&e, "cos(", NULL, NULL, 0), 0);
    ck_assert_int_lt(ff_polaroverture_curve_parse(&e, "foo*theta", NULL, NULL, 0), 0);
    ck_assert_int_lt(ff_polaroverture_curve_parse(&e, "notapreset", NULL, NULL, 0), 0);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, "W/H*cos(theta)+PI", NULL, NULL, 0), 0);
    av_expr_free(e);
    ck_assert_str_eq(preset_expr("cosec3"), "0.25/sin(3*theta)");
    ck_assert_ptr_null(preset_expr("cosec"));
}
END_TEST

/* the functions whose cost has no small bound, however spelled: eval.c
 * takes the text from a name to the next '(' for that function */
static const char *const unbounded[][2] = {
    { "while(1,1)", "while" },
    { "while.(1,1)", "while" },
    { "while~(1,1)", "while" },
    { "while+(1,1)", "while" },
    { "while (1,1)", "while" },
    { "while\t\n(1,1)", "while" },
    { "while.junk$%(1,1)", "while" },
    { "root.(root.(root.(theta-1e9,9),9),9)", "root" },
    { "1+taylor (theta,1)", "taylor" },
    { "2*root(ld(0)-1, 3)", "root" },
    { "taylor..(theta,1)", "taylor" },
    { "sin(theta)+0*while-(0,1)", "while" },
    { "cos(theta)*(1+while.(lt(ld(0),1),st(0,1)))", "while" },
    { "if(lt(theta,0),1,root=(theta,1))", "root" },
    { "print(theta)", "print" },
    { "print:(theta,56)", "print" },
    { "gcd(theta*1e18,3)", "gcd" },
    { "gcd.(3,2)", "gcd" },
    { "max(theta,taylor*(1,2))", "taylor" },
};

START_TEST(test_unbounded_functions)
{
    const char *curve = unbounded[_i][0], *name = unbounded[_i][1];
    AVExpr *e = (AVExpr *)&e;   /* not NULL: a refusal leaves none */
    char why[512], want[512];

    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, curve, NULL, why, sizeof(why)),
                     AVERROR(EINVAL));
    ck_assert_ptr_null(e);
    snprintf(want, sizeof(want), "Invalid curve '%s': %s() is not allowed in a curve, "
             "whose %d samples must take a bounded time", curve, name, PO_CURVE_EVALS);
    ck_assert_str_eq(why, want);
    /* the same in a start point, whose constants are W and H */
    if (strstr(curve, "theta"))
        return;
    ck_assert_int_eq(ff_polaroverture_center_check(NULL, "y0", curve, why, sizeof(why)),
                     AVERROR(EINVAL));
    snprintf(want, sizeof(want), "Invalid y0 '%s': %s() is not allowed in y0, "
             "whose evaluation must take a bounded time", curve, name);
    ck_assert_str_eq(why, want);
}
END_TEST

/* "abs(" n times, then a sum of m ones: n + 2 m - 1 operations */
static char *chain(int n, int m)
{
    char *s = av_malloc(4 * n + 2 * m + n + 1), *p = s;

    ck_assert_ptr_nonnull(s);
    for (int i = 0; i < n; i++)
        p += sprintf(p, "abs(");
    for (int i = 0; i < m; i++)
        p += sprintf(p, i ? "+1" : "1");
    for (int i = 0; i < n; i++)
        *p++ = ')';
    *p = 0;
    return s;
}

/* k clip()s around theta: clip() evaluates its first argument twice */
static char *clips(int k)
{
    char *s = av_malloc(5 * k + 5 + 5 * k + 1), *p = s;

    ck_assert_ptr_nonnull(s);
    for (int i = 0; i < k; i++)
        p += sprintf(p, "clip(");
    p += sprintf(p, "theta");
    for (int i = 0; i < k; i++)
        p += sprintf(p, ",0,1)");
    return s;
}

START_TEST(test_operation_limit)
{
    const int n = PO_EXPR_MAX_OPS;
    char *s, why[512], want[512];
    int k = 0;
    AVExpr *e = NULL;
    double v;

    /* n operations: accepted; n + 1: refused, saying how many */
    s = chain(1, n / 2);
    ck_assert_int_eq(n % 2, 0);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, s, NULL, NULL, 0), 0);
    av_expr_free(e);
    e = NULL;
    ck_assert_int_eq(ff_polaroverture_eval_center(NULL, "x0", s, 1, 1, &v, NULL, 0), 0);
    ck_assert_double_eq(v, n / 2);
    av_free(s);
    s = chain(2, n / 2);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, s, NULL, why, sizeof(why)), AVERROR(EINVAL));
    snprintf(want, sizeof(want), "Invalid curve '%s': at most %d operations are allowed, "
             "and it has %d (a number, a name, an operator or a function is one, clip() "
             "counts its first argument twice): its %d samples must take a bounded time",
             s, n, n + 1, PO_CURVE_EVALS);
    ck_assert_str_eq(why, want);
    ck_assert_int_eq(ff_polaroverture_eval_center(NULL, "x0", s, 1, 1, &v, why, sizeof(why)),
                     AVERROR(EINVAL));
    snprintf(want, sizeof(want), "Invalid x0 '%s': at most %d operations are allowed, "
             "and it has %d (a number, a name, an operator or a function is one, clip() "
             "counts its first argument twice): its evaluation must take a bounded time",
             s, n, n + 1);
    ck_assert_str_eq(why, want);
    av_free(s);

    /* k clip()s have 2^(k+2) - 3 operations (5, 13, 29, ...): the most
     * that are allowed, then one more; 60 are 2^62 */
    while ((4 << (k + 1)) - 3 <= n)
        k++;
    s = clips(k);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, s, NULL, NULL, 0), 0);
    av_expr_free(e);
    e = NULL;
    av_free(s);
    s = clips(k + 1);
    snprintf(want, sizeof(want), "and it has %d (", (4 << (k + 1)) - 3);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, s, NULL, why, sizeof(why)), AVERROR(EINVAL));
    ck_assert_ptr_nonnull(strstr(why, want));
    av_free(s);
    s = clips(60);
    ck_assert_int_eq(ff_polaroverture_curve_parse(&e, s, NULL, why, sizeof(why)), AVERROR(EINVAL));
    ck_assert_ptr_nonnull(strstr(why, "and it has 1073741824 or more ("));
    /* a long expression is shown by its start */
    snprintf(want, sizeof(want), "Invalid curve '%.96s...': at most %d operations", s, n);
    ck_assert_ptr_eq(strstr(why, want), why);
    av_free(s);
    ck_assert_ptr_null(e);
}
END_TEST

/* what users write is accepted, and so are texts eval.c reads without
 * calling the functions they name */
static const char *const bounded[] = {
    "cos", "sin2", "cos2", "cossin", "cosec3", "circle", "cardioid", "rose3",
    "rose4", "lemniscate",
    "cos(3*theta)", "sqrt(max(cos(2*theta),0))", "if(lt(theta,0),1,2)", "W/H*sin(theta)",
    "1 + 0.3*cos(5*theta) + 0.1*sin(13*theta)", "clip(cos(theta),0.2,1)",
    "-3dB+cos(theta)", "0x1f*cos(theta)/31", "abs(theta)^0.5", "st(0,theta);ld(0)*2",
    /* the name of the function is "sin"; ".while" is text up to '(' */
    "sin.while(theta)",
    /* a number (strtod's NaN payload), no function */
    "nan(while)+theta",
    /* a second argument that does not parse is dropped, and sin() has one */
    "sin(theta,,while(1,1))",
};

START_TEST(test_bounded_curves)
{
    AVExpr *e = NULL;

    ck_assert_msg(ff_polaroverture_curve_parse(&e, bounded[_i], NULL, NULL, 0) == 0,
                  "'%s' refused", bounded[_i]);
    ck_assert_ptr_nonnull(e);
    av_expr_free(e);
}
END_TEST

START_TEST(test_alloc_limits)
{
    POMask m;

    ck_assert_int_lt(ff_polaroverture_mask_alloc(&m, 0, 10), 0);
    ck_assert_int_lt(ff_polaroverture_mask_alloc(&m, 1 << 30, 1 << 30), 0);
    ck_assert_ptr_null(m.codes);
}
END_TEST

START_TEST(test_area_timing)
{
    /* area timing: the switched fraction of luma samples is p at every p,
     * and everything has switched at p = 1, even for a curve with zeros */
    static const char *const curves[] = { "rose3", "cos", "circle", "cosec3" };
    POPolarParams pp = { .x0 = 71.5, .y0 = 40, .radius = 160 };
    POCurve *absf = sample(curves[_i], 160, 90);
    POMask m;
    uint32_t *scratch;
    const int n = 160 * 90;

    ck_assert_int_eq(ff_polaroverture_mask_alloc(&m, 160, 90), 0);
    ff_polaroverture_mask_build(&m, absf, &pp, &dsp, PO_CODES_SPREAD);
    scratch = av_malloc_array(PO_NB_CODES, sizeof(*scratch));
    ck_assert_ptr_nonnull(scratch);
    ff_polaroverture_area_remap(&m, 1, scratch);
    av_free(scratch);
    for (int k = 1; k <= 20; k++) {
        unsigned cut = k * (PO_CODE_ONE / 20);
        int switched = 0;
        for (int i = 0; i < n; i++)
            switched += m.codes[i] <= cut;
        ck_assert_msg(fabs((double)switched / n - k / 20.0) <= 0.01,
                      "%s: at p = %g %d of %d switched", curves[_i], k / 20.0, switched, n);
    }
    for (int i = 0; i < n; i++)
        ck_assert_uint_le(m.codes[i], PO_CODE_ONE);
    ff_polaroverture_mask_free(&m);
    av_free(absf);
}
END_TEST

START_TEST(test_linear_final_jump)
{
    /* the contrast case: linear timing of cos leaves the rays near its
     * zeros (T > 1) for p = 1, where they all switch at once */
    POPolarParams pp = { .x0 = 79.5, .y0 = 44.5, .radius = 160 };
    POCurve *absf = sample("cos", 160, 90);
    POMask m;
    int never = 0;

    ck_assert_int_eq(ff_polaroverture_mask_alloc(&m, 160, 90), 0);
    ff_polaroverture_mask_build(&m, absf, &pp, &dsp, PO_CODES_LINEAR);
    for (int i = 0; i < 160 * 90; i++)
        never += m.codes[i] > PO_CODE_ONE;
    ck_assert_int_gt(never, 160 * 90 / 20);
    ff_polaroverture_mask_free(&m);
    av_free(absf);
}
END_TEST

/* the reveal map of a curve turning by spin, in one slice */
static int spin_map(POSpinMap *sm, const POCurve *curve, double spin,
                    double rho_max)
{
    int ret = ff_polaroverture_spin_alloc(sm, rho_max);

    if (ret < 0)
        return ret;
    ff_polaroverture_spin_rows(sm, curve, &dsp, spin, 0, PO_SPIN_THETAS);
    ff_polaroverture_spin_wrap(sm);
    return 0;
}

/* farthest corner of a w x h frame, one pixel out, from (x0, y0), in R */
static double farthest(double x0, double y0, int w, int h, double radius)
{
    return fmax(hypot(fmax(x0 + 1, w - x0), y0 + 1),
                hypot(fmax(x0 + 1, w - x0), h - y0)) / radius;
}

START_TEST(test_spin_reveal)
{
    /* the reveal time of a turning cos(theta) checked against the curve
     * itself: inside it at p*, outside at every earlier p */
    const double spin = 2.5;
    POPolarParams pp = { .x0 = 50, .y0 = 50, .radius = 100 };
    POCurve *absf = sample("cos", 100, 100);
    POSpinMap sm = { NULL };

    ck_assert_int_eq(spin_map(&sm, absf, spin,
                     farthest(50, 50, 100, 100, 100)), 0);
    pp.spin = &sm;
    for (int y = 1; y < 100; y += 7) {
        for (int x = 2; x < 100; x += 7) {
            double theta = atan2(y - 50, x - 50);
            double rho = hypot(x - 50, y - 50) / 100;
            double t = threshold_at(absf, &pp, x, y);
            double best = 0;
            for (int k = 0; k <= 4000; k++) {
                double p = k / 4000.0;
                double reach = p * fabs(cos(theta - spin * p));
                if (p < t - 0.005)
                    best = fmax(best, reach);
            }
            ck_assert_msg(best < rho, "theta %g rho %g: inside before %g", theta, rho, t);
            if (isfinite(t))
                ck_assert_msg(t * fabs(cos(theta - spin * t)) >= rho - 0.01,
                              "theta %g rho %g: not inside at %g", theta, rho, t);
        }
    }
    ff_polaroverture_spin_free(&sm);
    av_free(absf);
}
END_TEST

START_TEST(test_spin_circle_unchanged)
{
    /* a circle looks the same however it turns */
    POPolarParams pp = { .x0 = 20, .y0 = 10, .radius = 40 };
    POCurve *absf = sample("circle", 40, 20);
    POSpinMap sm = { NULL };

    ck_assert_int_eq(spin_map(&sm, absf, 3,
                     farthest(20, 10, 40, 20, 40)), 0);
    for (int y = 0; y < 20; y++)
        for (int x = 0; x < 40; x++) {
            double t = threshold_at(absf, &pp, x, y);
            pp.spin = &sm;
            ck_assert_double_eq_tol(threshold_at(absf, &pp, x, y), t, 1e-4);
            pp.spin = NULL;
        }
    ff_polaroverture_spin_free(&sm);
    av_free(absf);
}
END_TEST

/* a finite double of any magnitude and sign, from its bits */
static double any_double(uint64_t *seed)
{
    for (;;) {
        union { uint64_t u; double d; } v;
        *seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
        v.u = *seed;
        if (isfinite(v.d))
            return v.d;
    }
}

START_TEST(test_centre_any_magnitude)
{
    /* Every finite start point builds (2^114 to FLT_MAX crashed: the
     * direction overflowed to +inf); one farther than a few R switches
     * nothing before p = 1, at any softness, with or without spin. */
    static const double edges[] = { 2.1e34, 3.4e38, 3.5e38, 1e300, DBL_MAX };
    uint64_t seed = 12345;
    POCurve *absf = sample("cardioid", 23, 17);
    POSpinMap sm = { NULL };
    POMask m;

    ck_assert_int_eq(ff_polaroverture_mask_alloc(&m, 23, 17), 0);
    for (int i = 0; i < 400; i++) {
        double x0 = i < 10 ? edges[i / 2] * (i & 1 ? -1 : 1) : any_double(&seed);
        double y0 = i < 10 ? 8 : any_double(&seed);
        POPolarParams pp = { .x0 = i % 3 ? x0 : 11, .y0 = i % 3 == 1 ? 8 : y0,
                             .radius = 23, .log2_sx = i & 1 };
        int far = fabs(pp.x0) > 1e4 || fabs(pp.y0) > 1e4;

        /* spin in the first 40 only: the maps are most of the test's
         * time, which qemu-user's emulated x87 multiplies */
        if ((i & 2) && i < 40) {
            ck_assert_int_eq(spin_map(&sm, absf, 2, farthest(pp.x0, pp.y0, 23, 17, 23)), 0);
            pp.spin = &sm;
        }
        ff_polaroverture_mask_build(&m, absf, &pp, &dsp,
                                    i & 4 ? PO_CODES_SPREAD : PO_CODES_LINEAR);
        for (int k = 0; far && !(i & 4) && k < 23 * 17; k++)
            ck_assert_msg(m.codes[k] == PO_CODE_NEVER, "x0 %g y0 %g: code %u",
                          pp.x0, pp.y0, m.codes[k]);
        /* T > 200: beyond 0.995 of the spread codes */
        for (int k = 0; far && (i & 4) && k < 23 * 17; k++)
            ck_assert_msg(m.codes[k] >= 65200, "x0 %g y0 %g: code %u",
                          pp.x0, pp.y0, m.codes[k]);
    }
    ff_polaroverture_spin_free(&sm);
    ff_polaroverture_mask_free(&m);
    av_free(absf);
}
END_TEST

START_TEST(test_half_angle)
{
    /* half: theta folded into [-pi/2, pi/2], so cos + sin repeats through
     * the centre; full tells the two sides apart */
    POPolarParams full = { .x0 = 10, .y0 = 10, .radius = 20 };
    POPolarParams half = { .x0 = 10, .y0 = 10, .radius = 20, .half_angle = 1 };
    POCurve *absf = sample("cossin", 20, 20);
    double r = hypot(3, 1);

    /* (13, 11): theta = atan(1/3); (7, 9): atan2 gives theta - pi */
    ck_assert_double_eq_tol(threshold_at(absf, &half, 7, 9),
                            threshold_at(absf, &half, 13, 11), 1e-9);
    ck_assert_double_eq_tol(threshold_at(absf, &half, 7, 9),
                            r / (20 * (cos(atan(1 / 3.0)) + sin(atan(1 / 3.0)))), 1e-6);
    ck_assert_double_eq_tol(threshold_at(absf, &full, 7, 9),
                            r / (20 * fabs(cos(atan2(-1, -3)) + sin(atan2(-1, -3)))), 1e-6);
    av_free(absf);
}
END_TEST

int main(void)
{
    Suite *s;
    TCase *tc = tcase_create("mask");
    SRunner *sr;
    int failed;

    ff_polaroverture_mask_dsp_init(&dsp);
    s = suite_create("polaroverture_mask");

    tcase_add_loop_test(tc, test_preset_thresholds, 0, sizeof(presets) / sizeof(presets[0]));
    tcase_add_test(tc, test_exact_axis_values);
    tcase_add_test(tc, test_chroma_positions_420);
    tcase_add_test(tc, test_chroma_positions_422);
    tcase_add_test(tc, test_centre_off_frame);
    tcase_add_test(tc, test_nonfinite_curves);
    tcase_add_test(tc, test_codes);
    tcase_add_test(tc, test_tiles);
    tcase_add_test(tc, test_parse_errors);
    tcase_add_loop_test(tc, test_unbounded_functions, 0, sizeof(unbounded) / sizeof(unbounded[0]));
    tcase_add_test(tc, test_operation_limit);
    tcase_add_loop_test(tc, test_bounded_curves, 0, sizeof(bounded) / sizeof(bounded[0]));
    tcase_add_test(tc, test_alloc_limits);
    tcase_add_loop_test(tc, test_area_timing, 0, 4);
    tcase_add_test(tc, test_linear_final_jump);
    tcase_add_test(tc, test_spin_reveal);
    tcase_add_test(tc, test_spin_circle_unchanged);
    tcase_add_test(tc, test_half_angle);
    tcase_add_test(tc, test_centre_any_magnitude);
    suite_add_tcase(s, tc);

    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
