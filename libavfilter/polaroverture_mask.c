/*
 * polaroverture: polar threshold masks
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

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libavutil/attributes.h"
#include "libavutil/avstring.h"
#include "libavutil/common.h"
#include "libavutil/error.h"
#include "libavutil/eval.h"
#include "libavutil/log.h"
#include "libavutil/mathematics.h"
#include "libavutil/mem.h"
#include "libavutil/thread.h"

#include "config.h"
#include "polaroverture_mask.h"

typedef struct POCurvePreset {
    const char *name;
    const char *expr;
} POCurvePreset;

static const POCurvePreset curve_presets[] = {
    { "cos",        "cos(theta)"                   },
    { "sin2",       "sin(2*theta)"                 },
    { "cos2",       "cos(2*theta)"                 },
    { "cossin",     "cos(theta)+sin(theta)"        },
    { "cosec3",     "0.25/sin(3*theta)"            },
    { "circle",     "1"                            },
    { "cardioid",   "1+cos(theta)"                 },
    { "rose3",      "cos(3*theta)"                 },
    { "rose4",      "cos(2*theta)"                 },
    { "lemniscate", "sqrt(max(cos(2*theta),0))"    },
    { NULL }
};

static const char *const curve_var_names[] = { "theta", "W", "H", NULL };
static const char *const center_var_names[] = { "W", "H", NULL };

/*
 * The cost of an expression as libavutil/eval.c parses it. Its parser
 * takes any text from a function's name to the next '(' for that function
 * ("while.(1,1)" is while(1,1)), so no look at the text alone can tell
 * which functions an expression calls: parse_expr() to parse_primary() are
 * mirrored here step by step, on the same text without white space, the
 * same in FFmpeg 5.1 to 9.0. Their quirks are kept, as they decide where
 * the parse goes on: a second or third argument that fails to parse is
 * dropped and the parse goes on where it stopped, and a nesting that fails
 * does not give its level back.
 */

/* eval.c's limits: the nesting of parse_expr(), the depth of the tree */
#define EVAL_STACK      100
#define EVAL_MAX_DEPTH  100

/* more operations than any expression is allowed: counts stop there */
#define OPS_CAP         (1U << 30)

typedef struct ExprScan {
    const char *s;              ///< eval.c's Parser.s
    const char *const *consts;  ///< the caller's constants
    int stack_index;            ///< eval.c's Parser.stack_index
} ExprScan;

/** What an evaluation of a (sub)tree costs. */
typedef struct ExprCost {
    /** the nodes an evaluation visits, at most OPS_CAP */
    unsigned ops;
    int depth;                  ///< eval.c's AVExpr.depth
    /** the first function whose cost has no small bound, or NULL */
    const char *refused;
} ExprCost;

/* eval.c's strmatch(): s starts with the name, and the name ends there */
static int name_at(const char *s, const char *name)
{
    int i;

    for (i = 0; name[i]; i++)
        if (name[i] != s[i])
            return 0;
    /* eval.c's IS_IDENTIFIER_CHAR() */
    return !(s[i] - '0' <= 9U || s[i] - 'a' <= 25U || s[i] - 'A' <= 25U ||
             s[i] == '_');
}

/** One node over the cost of its operands. */
static void add_operand(ExprCost *node, const ExprCost *operand)
{
    node->ops = FFMIN((uint64_t)node->ops + operand->ops, OPS_CAP);
    node->depth = FFMAX(node->depth, operand->depth + 1);
    if (!node->refused)
        node->refused = operand->refused;
}

/* eval.c's make_eval_expr(): a binary operator over e0 and e1 */
static int scan_operator(ExprCost *e0, const ExprCost *e1)
{
    ExprCost node = { .ops = 1 };

    add_operand(&node, e0);
    add_operand(&node, e1);
    *e0 = node;
    return node.depth > EVAL_MAX_DEPTH ? AVERROR(EINVAL) : 0;
}

static int scan_expr(ExprScan *sc, ExprCost *cost);

/*
 * eval.c's functions. refused: its cost has no small bound: while() may
 * never end, taylor() and root() evaluate their first argument up to 1000
 * and 2024 times, nested as often as written, gcd() loops up to 128 times
 * in av_gcd(), and print() logs a line each evaluation. twice: its first
 * argument is evaluated twice (clip(), nested, doubles the cost each
 * level). probed: not in every FFmpeg version, see probe_functions().
 */
static const struct {
    const char *name;
    int refused, twice, probed;
} eval_functions[] = {
    { "sinh" }, { "cosh" }, { "tanh" }, { "sin" }, { "cos" }, { "tan" },
    { "atan" }, { "asin" }, { "acos" }, { "exp" }, { "log" }, { "abs" },
    { "time" }, { "squish" }, { "gauss" }, { "mod" }, { "max" }, { "min" },
    { "eq" }, { "gte" }, { "gt" }, { "lte" }, { "lt" }, { "ld" },
    { "isnan" }, { "isinf" }, { "st" }, { "while", 1 }, { "taylor", 1 },
    { "root", 1 }, { "floor" }, { "ceil" }, { "trunc" }, { "round" },
    { "sqrt" }, { "not" }, { "pow" }, { "print", 1 }, { "random" },
    { "randomi", 0, 0, 1 }, { "hypot" }, { "gcd", 1 }, { "if" }, { "ifnot" },
    { "bitand" }, { "bitor" }, { "between" }, { "clip", 0, 1 },
    { "atan2" }, { "lerp" }, { "sgn" },
};

static AVOnce probe_once = AV_ONCE_INIT;
static int have_randomi;

/* whether this libavutil's parser knows randomi() (FFmpeg 5.1's does not) */
static void probe_functions(void)
{
    AVExpr *e = NULL;

    /* quietly: a refusal is the answer, not an error */
    have_randomi = av_expr_parse(&e, "randomi(0,0,1)", NULL, NULL, NULL, NULL,
                                 NULL, AV_LOG_DEBUG - AV_LOG_ERROR, NULL) >= 0;
    av_expr_free(e);
}

/* eval.c's parse_primary() */
static int scan_primary(ExprScan *sc, ExprCost *cost)
{
    static const char *const builtin[] = { "E", "PI", "PHI", "QP2LAMBDA",
                                            NULL };
    const char *const *names[] = { sc->consts, builtin };
    const char *next = sc->s;
    ExprCost arg[3] = { { 0 } };
    int have[3] = { 1, 0, 0 }, ret, f;
    char *end;

    *cost = (ExprCost){ .ops = 1 };
    /* a number, as the parser reads it (and in the same locale) */
    av_strtod(sc->s, &end);
    if (end != sc->s) {
        sc->s = end;
        return 0;
    }
    for (int k = 0; k < FF_ARRAY_ELEMS(names); k++)
        for (int i = 0; names[k][i]; i++)
            if (name_at(sc->s, names[k][i])) {
                sc->s += strlen(names[k][i]);
                return 0;
            }

    /* a function: its name, then anything up to '(' */
    sc->s = strchr(sc->s, '(');
    if (!sc->s) {
        sc->s = next;
        return AVERROR(EINVAL);
    }
    sc->s++;
    if (*next == '(') {     /* a parenthesis, no node */
        if ((ret = scan_expr(sc, cost)) < 0)
            return ret;
        if (*sc->s != ')')
            return AVERROR(EINVAL);
        sc->s++;
        return 0;
    }
    if ((ret = scan_expr(sc, &arg[0])) < 0)
        return ret;
    for (int i = 1; i < 3; i++)
        if (*sc->s == ',') {
            sc->s++;
            have[i] = scan_expr(sc, &arg[i]) >= 0;
        }
    if (*sc->s != ')')
        return AVERROR(EINVAL);
    sc->s++;

    for (f = 0; f < FF_ARRAY_ELEMS(eval_functions); f++)
        if (name_at(next, eval_functions[f].name) &&
            (!eval_functions[f].probed || have_randomi))
            break;
    if (f == FF_ARRAY_ELEMS(eval_functions))
        return AVERROR(EINVAL);
    if (eval_functions[f].refused)
        cost->refused = eval_functions[f].name;
    for (int i = 0; i < 3; i++)
        if (have[i])
            add_operand(cost, &arg[i]);
    if (eval_functions[f].twice)
        cost->ops = FFMIN((uint64_t)cost->ops + arg[0].ops, OPS_CAP);
    return cost->depth > EVAL_MAX_DEPTH ? AVERROR(EINVAL) : 0;
}

/* eval.c's parse_dB() and parse_pow(): a sign is no node */
static int scan_signed(ExprScan *sc, ExprCost *cost)
{
    if (*sc->s == '-') {
        char *next;
        av_unused double ignored = strtod(sc->s, &next);
        if (next != sc->s && next[0] == 'd' && next[1] == 'B')
            return scan_primary(sc, cost);
    }
    sc->s += *sc->s == '+' || *sc->s == '-';
    return scan_primary(sc, cost);
}

/* eval.c's parse_factor(), parse_term() and parse_subexpr(): level 0 is
 * a^b, 1 a*b and a/b, 2 a+b and a-b (whose sign the operand takes) */
static int scan_level(ExprScan *sc, ExprCost *cost, int level)
{
    static const char ops[3][3] = { "^", "*/", "+-" };
    ExprCost e1;
    int ret;

    if ((ret = level ? scan_level(sc, cost, level - 1)
                     : scan_signed(sc, cost)) < 0)
        return ret;
    while (*sc->s && strchr(ops[level], *sc->s)) {
        sc->s += level < 2;
        if ((ret = level ? scan_level(sc, &e1, level - 1)
                         : scan_signed(sc, &e1)) < 0 ||
            (ret = scan_operator(cost, &e1)) < 0)
            return ret;
    }
    return 0;
}

/* eval.c's parse_expr(): a;b */
static int scan_expr(ExprScan *sc, ExprCost *cost)
{
    ExprCost e1;
    int ret;

    if (sc->stack_index <= 0)
        return AVERROR(EINVAL);
    sc->stack_index--;
    if ((ret = scan_level(sc, cost, 2)) < 0)
        return ret;
    while (*sc->s == ';') {
        sc->s++;
        if ((ret = scan_level(sc, &e1, 2)) < 0 ||
            (ret = scan_operator(cost, &e1)) < 0)
            return ret;
    }
    sc->stack_index++;
    return 0;
}

/**
 * The cost of an evaluation of expr, which av_expr_parse() took with the
 * constants consts (and no functions of the caller's).
 * @return 0, or AVERROR(EINVAL) where the scan does not parse what
 *         av_expr_parse() did (never, unless a version of it differs)
 */
static int expr_cost(ExprCost *cost, const char *expr,
                     const char *const *consts)
{
    ExprScan sc = { .consts = consts, .stack_index = EVAL_STACK };
    char *text = av_malloc(strlen(expr) + 1), *w = text;
    int ret;

    if (!text)
        return AVERROR(ENOMEM);
    ff_thread_once(&probe_once, probe_functions);
    for (const char *s = expr; *s; s++)
        if (!av_isspace(*s))
            *w++ = *s;
    *w = 0;
    sc.s = text;
    ret = scan_expr(&sc, cost);
    if (ret >= 0 && *sc.s)
        ret = AVERROR(EINVAL);
    av_free(text);
    return ret;
}

static av_printf_format(4, 5)
int refuse(void *log_ctx, char *why, int why_len, const char *fmt, ...);

/** Log a refusal, and keep it in why (NULL or why_len bytes). */
static int refuse(void *log_ctx, char *why, int why_len, const char *fmt, ...)
{
    char msg[512];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(msg, sizeof(msg), fmt, ap);
    va_end(ap);
    av_log(log_ctx, AV_LOG_ERROR, "%s\n", msg);
    if (why && why_len > 0)
        av_strlcpy(why, msg, why_len);
    return AVERROR(EINVAL);
}

/**
 * Parse an expression of an option and refuse it unless its evaluation
 * has a small bound, decided from its text alone: the same answer on every
 * machine and under any load.
 * @param shown  the option's value, for messages (a preset's name)
 * @param what   where it is, for messages: "a curve"
 * @param whose  what must take a bounded time: "131074 samples"
 * @param expected what the option takes, for a parse error
 */
static int parse_bounded(AVExpr **e, void *log_ctx, const char *option,
                         const char *shown, const char *expr,
                         const char *const *consts, const char *what,
                         const char *whose, const char *expected, char *why,
                         int why_len)
{
    ExprCost cost = { 0 };
    char count[32];
    int ret;

    ret = av_expr_parse(e, expr, consts, NULL, NULL, NULL, NULL, 0, log_ctx);
    if (ret == AVERROR(ENOMEM))
        return ret;
    if (ret < 0)
        return refuse(log_ctx, why, why_len, "Invalid %s '%.*s%s': expected "
                      "%s", option, PO_SHOWN(shown), expected);
    ret = expr_cost(&cost, expr, consts);
    if (ret >= 0 && !cost.refused && cost.ops <= PO_EXPR_MAX_OPS)
        return 0;
    av_expr_free(*e);
    *e = NULL;
    if (ret == AVERROR(ENOMEM))
        return ret;
    if (cost.refused)
        return refuse(log_ctx, why, why_len, "Invalid %s '%.*s%s': %s() is "
                      "not allowed in %s, whose %s must take a bounded time",
                      option, PO_SHOWN(shown), cost.refused, what, whose);
    if (ret < 0)
        cost.ops = OPS_CAP;
    snprintf(count, sizeof(count), cost.ops < OPS_CAP ? "%u" : "%u or more",
             cost.ops);
    return refuse(log_ctx, why, why_len, "Invalid %s '%.*s%s': at most %d "
                  "operations are allowed, and it has %s (a number, a name, "
                  "an operator or a function is one, clip() counts its first "
                  "argument twice): its %s must take a bounded time", option,
                  PO_SHOWN(shown), PO_EXPR_MAX_OPS, count, whose);
}

static int parse_center(AVExpr **e, void *log_ctx, const char *option,
                        const char *expr, char *why, int why_len)
{
    return parse_bounded(e, log_ctx, option, expr, expr, center_var_names,
                         option, "evaluation", "an expression in W and H",
                         why, why_len);
}

int ff_polaroverture_center_check(void *log_ctx, const char *option,
                                  const char *expr, char *why, int why_len)
{
    AVExpr *e = NULL;
    int ret = parse_center(&e, log_ctx, option, expr, why, why_len);

    av_expr_free(e);
    return ret;
}

int ff_polaroverture_eval_center(void *log_ctx, const char *option,
                                 const char *expr, double w, double h,
                                 double *value, char *why, int why_len)
{
    const double vars[] = { w, h };
    AVExpr *e = NULL;
    int ret;

    /* not av_expr_parse_and_eval(): it returns the same error and NaN for an
     * expression that does not parse and one that evaluates to NaN, which
     * the messages tell apart */
    if ((ret = parse_center(&e, log_ctx, option, expr, why, why_len)) < 0)
        return ret;
    *value = av_expr_eval(e, vars, NULL);
    av_expr_free(e);
    if (!isfinite(*value))
        return refuse(log_ctx, why, why_len, "Invalid %s '%.*s%s': it "
                      "evaluates to %s, a finite number of pixels is "
                      "required", option, PO_SHOWN(expr),
                      isnan(*value) ? "NaN" : *value > 0 ? "+inf" : "-inf");
    return 0;
}

/* the expression of a preset, or NULL if name is not one */
static const char *preset_expr(const char *name)
{
    for (const POCurvePreset *p = curve_presets; p->name; p++)
        if (!strcmp(p->name, name))
            return p->expr;
    return NULL;
}

int ff_polaroverture_curve_parse(AVExpr **expr, const char *curve,
                                 void *log_ctx, char *why, int why_len)
{
    const char *preset = preset_expr(curve);
    char whose[32];

    snprintf(whose, sizeof(whose), "%d samples", PO_CURVE_EVALS);
    return parse_bounded(expr, log_ctx, "curve", curve, preset ? preset : curve,
                         curve_var_names, "a curve", whose, "a preset (cos, "
                         "sin2, cos2, cossin, cosec3, circle, cardioid, rose3, "
                         "rose4, lemniscate) or an expression in theta, W and "
                         "H", why, why_len);
}

int ff_polaroverture_shape_parse(AVExpr **curve, void *log_ctx,
                                 const char *curve_str, const char *x0,
                                 const char *y0)
{
    int ret;

    /* x0 and y0 are evaluated once the frame size is known, but refused
     * now already */
    if ((ret = ff_polaroverture_center_check(log_ctx, "x0", x0, NULL, 0)) < 0 ||
        (ret = ff_polaroverture_center_check(log_ctx, "y0", y0, NULL, 0)) < 0)
        return ret;
    return ff_polaroverture_curve_parse(curve, curve_str, log_ctx, NULL, 0);
}

/* theta in (-pi, pi] of a diamond angle */
static double diamond_theta(double d)
{
    int q = (int)floor(d);
    double f = d - q, theta = (q & 3) * M_PI_2 + atan2(f, 1 - f);
    return theta > M_PI ? theta - 2 * M_PI : theta;
}

void ff_polaroverture_curve_sample(POCurve *curve, AVExpr *expr, double w,
                                   double h, int turning)
{
    const int quarter = PO_CURVE_STEPS / 4;
    double vars[3] = { 0, w, h };

    /* diamond_theta() of 4 i / STEPS, whose atan2 is the same in each
     * quadrant */
    for (int j = 0; j < quarter; j++) {
        double f = (double)j / quarter, a = atan2(f, 1 - f);
        for (int q = 0; q < 4; q++) {
            double theta = q * M_PI_2 + a;
            vars[0] = theta > M_PI ? theta - 2 * M_PI : theta;
            curve->rdir[q * quarter + j] =
                1 / fabs(av_expr_eval(expr, vars, NULL));
        }
    }
    vars[0] = 0;
    curve->rdir[PO_CURVE_STEPS] = 1 / fabs(av_expr_eval(expr, vars, NULL));
    curve->rdir[PO_CURVE_STEPS + 1] = curve->rdir[PO_CURVE_STEPS];

    if (!turning)
        return;
    for (int i = 0; i <= PO_CURVE_STEPS; i++) {
        vars[0] = -M_PI + i * (2 * M_PI / PO_CURVE_STEPS);
        curve->theta[i] = fabs(av_expr_eval(expr, vars, NULL));
    }
}

/* a table of size entries over one turn at position u in [0, size] */
static inline double table_lookup(const float *table, int size, double u)
{
    int i = (int)u;
    double frac, v0, v1;

    i = av_clip(i, 0, size - 1);
    frac = u - i;
    v0 = table[i];
    v1 = table[i + 1];
    /* Interpolating across a pole or an undefined sample would invent
     * values; take the nearest sample there instead. */
    if (!isfinite(v0) || !isfinite(v1))
        return frac < 0.5 ? v0 : v1;
    return v0 + (v1 - v0) * frac;
}

static void spin_reach_c(float *reach, const float *theta,
                         const POSpinSteps *s)
{
    const int lanes = s->lanes;
    double best[PO_SPIN_LANES] = { 0 };

    for (int k = 0; k < lanes; k++)
        reach[k] = 0;
    for (int n = 1; n <= s->steps; n++) {
        double p = (double)n / s->steps;
        int done = 0;
        for (int k = 0; k < lanes; k++) {
            double u = s->u0[k] - n * s->turn, f;
            /* one turn back into the table, without the libm floor */
            int turns = (int)(u * (1.0 / s->size));
            turns -= u < turns * (double)s->size;
            f = table_lookup(theta, s->size, u - turns * (double)s->size);
            if (p * f > best[k])    /* false for NaN */
                best[k] = p * f;
            reach[lanes * n + k] = best[k];
            done += reach[lanes * n + k] >= s->enough;
        }
        if (done == lanes)
            break;
    }
}

int ff_polaroverture_spin_alloc(POSpinMap *sm, double rho_max)
{
    sm->rho_max = rho_max;
    if (!sm->reveal)
        sm->reveal = av_malloc_array((size_t)(PO_SPIN_THETAS + 2) *
                                     PO_SPIN_STRIDE, sizeof(*sm->reveal));
    return sm->reveal ? 0 : AVERROR(ENOMEM);
}

/*
 * The inverse of the lanes reaches: the reveal time of column j of
 * direction k, the first p at which reach[lanes n + k] >= j rho_step,
 * interpolated along that step, round(p PO_REVEAL_ONE), in
 * times[k PO_SPIN_STRIDE + j] for j < ends[k]; no step reaches the columns
 * from ends[k] to rhos. (Its branches follow the data; SIMD versions in
 * lockstep were slower, checkasm --bench: 0.45x with AVX2.)
 */
static void spin_invert(uint16_t *times, int *ends, const float *reach,
                        const POSpinSteps *s)
{
    /* a step of p in units of PO_REVEAL_ONE */
    const double per_step = (double)PO_REVEAL_ONE / s->steps;
    /* r / R of each column; NaN after the last, which no step reaches */
    double col[PO_SPIN_RHOS + 2];

    for (int j = 0; j <= PO_SPIN_RHOS; j++)
        col[j] = j * s->rho_step;
    col[PO_SPIN_RHOS + 1] = NAN;
    for (int k = 0; k < s->lanes; k++) {
        uint16_t *out = times + k * PO_SPIN_STRIDE;
        int j = 1;

        /* each step gives the reveal times of the columns whose rho it
         * reaches first, interpolated along the step */
        out[0] = 0;
        for (int n = 1; n <= s->steps && j <= PO_SPIN_RHOS; n++) {
            float r0 = reach[s->lanes * (n - 1) + k];
            float r1 = reach[s->lanes * n + k];
            double inv_rise;
            if (!(col[j] <= r1))
                continue;
            inv_rise = per_step / (r1 - r0);   /* the rise in float */
            do {
                double t = (n - 1) * per_step + (col[j] - r0) * inv_rise;
                out[j] = FFMIN((int)(t + 0.5), PO_REVEAL_ONE);
                j++;
            } while (col[j] <= r1);
        }
        ends[k] = j;
    }
}

void ff_polaroverture_spin_rows(POSpinMap *sm, const POCurve *curve,
                                const POMaskDSPContext *dsp, double spin,
                                int i0, int i1)
{
    /* theta table positions: one turn is PO_CURVE_STEPS */
    const double per_radian = PO_CURVE_STEPS / (2 * M_PI);
    POSpinSteps steps = {
        .turn  = spin * per_radian / PO_SPIN_STEPS,
        .steps = PO_SPIN_STEPS,
        .size  = PO_CURVE_STEPS,
    };
    float reach[PO_SPIN_LANES * (PO_SPIN_STEPS + 1)];
    int ends[PO_SPIN_LANES];
    const int lanes = dsp->spin_lanes ? dsp->spin_lanes : PO_SPIN_LANES;

    steps.rho_step = sm->rho_max / PO_SPIN_RHOS;
    steps.rhos     = PO_SPIN_RHOS;
    steps.lanes    = lanes;
    /* a direction that reaches the last column needs no further step */
    steps.enough   = PO_SPIN_RHOS * steps.rho_step;
    /* how far the turning curve has reached by each step, lanes directions
     * at a time, inverted into their rows of the map */
    for (int i = i0; i < i1; i += lanes) {
        uint16_t *rows = sm->reveal + (size_t)i * PO_SPIN_STRIDE;

        for (int k = 0; k < lanes; k++)
            steps.u0[k] = (diamond_theta(4.0 * (i + k) / PO_SPIN_THETAS) +
                           M_PI) * per_radian;
        dsp->spin_reach(reach, curve->theta, &steps);
        spin_invert(rows, ends, reach, &steps);
        for (int k = 0; k < lanes; k++) {
            uint16_t *row = rows + k * PO_SPIN_STRIDE;

            for (int j = ends[k]; j <= PO_SPIN_RHOS; j++)
                row[j] = PO_REVEAL_NEVER;
            row[PO_SPIN_RHOS + 1] = row[PO_SPIN_RHOS];
            sm->row_finite[i + k] = ends[k] > PO_SPIN_RHOS ? PO_SPIN_STRIDE
                                                           : ends[k];
        }
    }
}

void ff_polaroverture_spin_wrap(POSpinMap *sm)
{
    /* diamond angle 4 is 0 again */
    memcpy(sm->reveal + (size_t)PO_SPIN_THETAS * PO_SPIN_STRIDE, sm->reveal,
           2 * PO_SPIN_STRIDE * sizeof(*sm->reveal));
    /* (the rows after the turn repeat the first two) */
    sm->finite_cols = PO_SPIN_STRIDE;
    for (int i = 0; i < PO_SPIN_THETAS; i++)
        sm->finite_cols = FFMIN(sm->finite_cols, sm->row_finite[i]);
}

void ff_polaroverture_spin_free(POSpinMap *sm)
{
    av_freep(&sm->reveal);
}

/* Chroma samples sit where MPEG-2 and H.264 put them by default:
 * left-sited horizontally (see POCodeRow.dx0), centered vertically. */
static inline double sample_dy(const POPolarParams *pp, int y)
{
    return (y + 0.5) * (1 << pp->log2_sy) - 0.5 - pp->y0;
}

/* sample x's dx as the kernels compute it */
static inline float row_dx(const POCodeRow *row, int x)
{
    return (float)x * row->step + row->dx0;
}

/**
 * The kernels' geometry of row y: row[0] for the samples left of the center
 * (dx < 0), which are [0, *split), row[1] for the others.
 */
static void code_rows(POCodeRow row[2], int *split, const POPolarParams *pp,
                      int width, int y)
{
    const int quarter = (pp->spin ? PO_SPIN_THETAS : PO_CURVE_STEPS) / 4;
    float dy = sample_dy(pp, y);
    int lo = 0, hi = width;
    POCodeRow common = {
        .dx0     = -pp->x0,
        .step    = 1 << pp->log2_sx,
        .dy2     = dy * dy,
        .ady     = fabsf(dy),
        .inv_radius = 1 / pp->radius,
        .quarter = quarter,
    };

    if (pp->spin) {
        common.rho_scale  = PO_SPIN_RHOS / (pp->radius * pp->spin->rho_max);
        common.rho_last   = PO_SPIN_RHOS;
        common.rho_stride = PO_SPIN_STRIDE;
    }
    row[0] = row[1] = common;
    /* diamond angles: 0..1 right and down (y grows downwards), 1..2 left
     * and down, 2..3 left and up, 3..4 right and up; half folds the left
     * half-turn over the right one */
    if (dy >= 0) {
        row[0].base  = pp->half_angle ? 3 * quarter : quarter;
        row[0].num_x = 1;
        row[1].base  = 0;
        row[1].num_y = 1;
    } else {
        row[0].base  = pp->half_angle ? 0 : 2 * quarter;
        row[0].num_y = 1;
        row[1].base  = 3 * quarter;
        row[1].num_x = 1;
    }

    /* the first sample with dx >= 0, in the kernels' arithmetic */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (row_dx(&common, mid) >= 0)
            hi = mid;
        else
            lo = mid + 1;
    }
    *split = lo;
}

void ff_polaroverture_area_count(const POMask *luma, int y0, int y1,
                                 uint32_t *count)
{
    const uint16_t *codes = luma->codes + (size_t)y0 * luma->width;
    /* not in the loop's condition: count[] might alias luma->width, which
     * made every count reload it (2.5x slower) */
    const size_t n = (size_t)(y1 - y0) * luma->width;

    for (size_t i = 0; i < n; i++)
        count[codes[i]]++;
}

void ff_polaroverture_area_ranks(uint32_t *count, size_t n)
{
    uint64_t below = 0;

    for (int c = 0; c < PO_NB_CODES; c++) {
        below += count[c];
        count[c] = (below * PO_CODE_ONE + n - 1) / n;
    }
}

void ff_polaroverture_area_apply(POMask *m, const uint32_t *rank, int ty0,
                                 int ty1)
{
    uint16_t *codes = m->codes + (size_t)ty0 * PO_TILE_H * m->width;
    size_t n = (size_t)(FFMIN(ty1 * PO_TILE_H, m->height) - ty0 * PO_TILE_H) *
               m->width;

    for (size_t k = 0; k < n; k++)
        codes[k] = rank[codes[k]];
    /* the rank is monotonic, so tile extremes map to tile extremes */
    for (int k = ty0 * m->tiles_x; k < ty1 * m->tiles_x; k++) {
        m->tile_min[k] = rank[m->tile_min[k]];
        m->tile_max[k] = rank[m->tile_max[k]];
    }
}

void ff_polaroverture_area_remap(POMask *masks, int nb_masks,
                                 uint32_t *scratch)
{
    memset(scratch, 0, PO_NB_CODES * sizeof(*scratch));
    ff_polaroverture_area_count(masks, 0, masks->height, scratch);
    ff_polaroverture_area_ranks(scratch,
                                (size_t)masks->width * masks->height);
    for (int i = 0; i < nb_masks; i++)
        ff_polaroverture_area_apply(&masks[i], scratch, 0, masks[i].tiles_y);
}

int ff_polaroverture_mask_alloc(POMask *m, int width, int height)
{
    size_t tiles;

    memset(m, 0, sizeof(*m));
    if (width <= 0 || height <= 0 ||
        (size_t)width > SIZE_MAX / sizeof(*m->codes) / height)
        return AVERROR(ENOMEM);

    m->width   = width;
    m->height  = height;
    m->tiles_x = (width  + PO_TILE_W - 1) / PO_TILE_W;
    m->tiles_y = (height + PO_TILE_H - 1) / PO_TILE_H;
    m->codes    = av_malloc_array((size_t)width * height, sizeof(*m->codes));
    tiles = (size_t)m->tiles_x * m->tiles_y;
    m->tile_min = av_malloc_array(tiles, sizeof(*m->tile_min));
    m->tile_max = av_malloc_array(tiles, sizeof(*m->tile_max));
    if (!m->codes || !m->tile_min || !m->tile_max) {
        ff_polaroverture_mask_free(m);
        return AVERROR(ENOMEM);
    }
    return 0;
}

void ff_polaroverture_mask_free(POMask *m)
{
    av_freep(&m->codes);
    av_freep(&m->tile_min);
    av_freep(&m->tile_max);
}

/* code range of a block of codes */
static void block_range(uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                        ptrdiff_t stride, ptrdiff_t rows, int cols)
{
    unsigned bmin = UINT16_MAX, bmax = 0;

    for (ptrdiff_t y = 0; y < rows; y++)
        for (int x = 0; x < cols; x++) {
            bmin = FFMIN(bmin, codes[y * stride + x]);
            bmax = FFMAX(bmax, codes[y * stride + x]);
        }
    *lo = bmin;
    *hi = bmax;
}

static void tile_range_c(uint16_t *lo, uint16_t *hi, const uint16_t *codes,
                         ptrdiff_t stride, ptrdiff_t rows, ptrdiff_t tiles)
{
    for (ptrdiff_t t = 0; t < tiles; t++)
        block_range(&lo[t], &hi[t], codes + t * PO_TILE_W, stride, rows,
                    PO_TILE_W);
}

#define CODES_C(name, type, threshold, code)                                \
static void codes_##name##_c(uint16_t *codes, const type *table,            \
                             const POCodeRow *row, ptrdiff_t start,         \
                             ptrdiff_t end)                                 \
{                                                                           \
    for (ptrdiff_t x = start; x < end; x++)                                 \
        codes[x] = code(threshold(table, row, x));                          \
}

#define THRESHOLD   ff_polaroverture_row_threshold
#define REVEAL      ff_polaroverture_row_reveal
#define LINEAR      ff_polaroverture_code_linear
#define SPREAD      ff_polaroverture_code_spread
CODES_C(linear,      float,    THRESHOLD, LINEAR)
CODES_C(spread,      float,    THRESHOLD, SPREAD)
CODES_C(spin_linear, uint16_t, REVEAL,    LINEAR)
CODES_C(spin_spread, uint16_t, REVEAL,    SPREAD)

av_cold void ff_polaroverture_mask_dsp_init(POMaskDSPContext *dsp)
{
    dsp->codes_linear      = codes_linear_c;
    dsp->codes_spread      = codes_spread_c;
    dsp->codes_spin_linear = codes_spin_linear_c;
    dsp->codes_spin_spread = codes_spin_spread_c;
    dsp->tile_range        = tile_range_c;
    dsp->spin_reach        = spin_reach_c;
    dsp->spin_lanes        = 0;

#if ARCH_X86 && HAVE_X86ASM
    ff_polaroverture_mask_dsp_init_x86(dsp);
#endif
}

/*
 * Codes of rows [y0, y1), PO_CODE_BLOCK columns at a time: a block's samples
 * look up a narrow range of directions (and of map columns), which then
 * stays in the cache from one row to the next (7-8% faster builds).
 */
#define PO_CODE_BLOCK 256

/*
 * Whether every map entry that a turning curve's kernel reads for samples
 * [a, b) of a row is finite. It reads columns up to one after that of the
 * largest r, at a or b - 1: along a row, r grows with |dx|, which the
 * kernels' rounded operations keep.
 */
static int spin_segment_finite(const POCodeRow *row, const POSpinMap *sm,
                               int a, int b)
{
    int last = 0;

    /* a kernel reads no further than column PO_SPIN_RHOS + 1 */
    if (sm->finite_cols == PO_SPIN_STRIDE)
        return 1;
    for (int k = 0; k < 2; k++) {
        float u, w = ff_polaroverture_row_polar(row, k ? b - 1 : a, &u) *
                     row->rho_scale;
        w = w < row->rho_last ? w : row->rho_last;
        last = FFMAX(last, (int)w + 1);
    }
    return last < sm->finite_cols;
}

static void mask_rows(POMask *m, const POCurve *curve, const POPolarParams *pp,
                      const POMaskDSPContext *dsp, enum POCodeMap map,
                      int y0, int y1)
{
    void (*kernel)(uint16_t *codes, const float *rdir, const POCodeRow *row,
                   ptrdiff_t start, ptrdiff_t end);
    void (*spin_kernel)(uint16_t *codes, const uint16_t *reveal,
                        const POCodeRow *row, ptrdiff_t start, ptrdiff_t end);
    POCodeRow row[PO_TILE_H][2];
    int split[PO_TILE_H];

    if (map == PO_CODES_SPREAD) {
        kernel      = dsp->codes_spread;
        spin_kernel = dsp->codes_spin_spread;
    } else {
        kernel      = dsp->codes_linear;
        spin_kernel = dsp->codes_spin_linear;
    }
    for (int y = y0; y < y1; y++)
        code_rows(row[y - y0], &split[y - y0], pp, m->width, y);
    for (int x0 = 0; x0 < m->width; x0 += PO_CODE_BLOCK) {
        int x1 = FFMIN(x0 + PO_CODE_BLOCK, m->width);
        for (int y = y0; y < y1; y++) {
            uint16_t *codes = m->codes + (size_t)y * m->width;
            POCodeRow *r = row[y - y0];
            int mid = av_clip(split[y - y0], x0, x1);

            /* the samples left of the center, then the others */
            for (int k = 0; k < 2; k++) {
                int a = k ? mid : x0, b = k ? x1 : mid;

                if (a >= b)
                    continue;
                if (pp->spin) {
                    r[k].finite = spin_segment_finite(&r[k], pp->spin, a, b);
                    spin_kernel(codes, pp->spin->reveal, &r[k], a, b);
                } else {
                    kernel(codes, curve->rdir, &r[k], a, b);
                }
            }
        }
    }
}

/* code ranges of tile row ty, from its codes */
static void mask_tile_row(POMask *m, const POMaskDSPContext *dsp, int ty)
{
    uint16_t *lo = m->tile_min + (size_t)ty * m->tiles_x;
    uint16_t *hi = m->tile_max + (size_t)ty * m->tiles_x;
    const uint16_t *codes = m->codes + (size_t)ty * PO_TILE_H * m->width;
    int rows = FFMIN(PO_TILE_H, m->height - ty * PO_TILE_H);
    int full = m->width / PO_TILE_W;

    dsp->tile_range(lo, hi, codes, m->width, rows, full);
    if (full < m->tiles_x)
        block_range(&lo[full], &hi[full], codes + full * PO_TILE_W, m->width,
                    rows, m->width - full * PO_TILE_W);
}

void ff_polaroverture_mask_tile_rows(POMask *m, const POCurve *curve,
                                     const POPolarParams *pp,
                                     const POMaskDSPContext *dsp,
                                     enum POCodeMap map, int ty0, int ty1,
                                     uint32_t *count)
{
    for (int ty = ty0; ty < ty1; ty++) {
        int y0 = ty * PO_TILE_H, y1 = FFMIN(y0 + PO_TILE_H, m->height);

        mask_rows(m, curve, pp, dsp, map, y0, y1);
        /* while the tile row is still in the cache (and area timing's
         * count then needs no second pass over the luma mask) */
        mask_tile_row(m, dsp, ty);
        if (count)
            ff_polaroverture_area_count(m, y0, y1, count);
    }
}

void ff_polaroverture_mask_build(POMask *m, const POCurve *curve,
                                 const POPolarParams *pp,
                                 const POMaskDSPContext *dsp,
                                 enum POCodeMap map)
{
    ff_polaroverture_mask_tile_rows(m, curve, pp, dsp, map, 0, m->tiles_y,
                                    NULL);
}
