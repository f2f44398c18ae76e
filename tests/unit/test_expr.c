/*
 * The guard of polaroverture's expressions against FFmpeg's own parser:
 * for expressions drawn from a grammar of the spellings eval.c takes
 * (a name, any text, then '('; dropped arguments; the nesting limits),
 * whatever av_expr_parse() accepts, the guard's scan parses too, and finds
 * the functions and the operations the parsed tree has. libavutil/eval.c
 * of the tree under test is included, so that its tree can be read: the
 * check holds for each FFmpeg version the tests build.
 */

#include <check.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "libavutil/eval.c"
#include "libavfilter/polaroverture_mask.c"

/* a deterministic stream of choices */
typedef struct Gen {
    uint64_t state;
    char buf[2048];
    int len;
} Gen;

static unsigned pick(Gen *g, unsigned n)
{
    g->state = g->state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (g->state >> 33) % n;
}

static void put(Gen *g, const char *s)
{
    int n = strlen(s);

    if (g->len + n < (int)sizeof(g->buf) - 1) {
        memcpy(g->buf + g->len, s, n);
        g->len += n;
        g->buf[g->len] = 0;
    }
}

static void gen(Gen *g, int depth);

/* a run of n times the same shape, about eval.c's limits of 100 */
static void limit_run(Gen *g)
{
    int n = 95 + pick(g, 12);

    switch (pick(g, 5)) {
    case 0:
        for (int i = 0; i < n; i++)
            put(g, "(");
        gen(g, 1);
        for (int i = 0; i < n; i++)
            put(g, ")");
        break;
    case 1:
        for (int i = 0; i < n; i++)
            put(g, pick(g, 2) ? "sin(" : "root.(");
        put(g, "theta");
        for (int i = 0; i < n; i++)
            put(g, ")");
        break;
    case 2:
        put(g, "theta");
        for (int i = 0; i < n; i++)
            put(g, pick(g, 3) ? "+1" : "^2");
        break;
    case 3:
        /* a function whose argument is as deep as a tree may be */
        put(g, pick(g, 2) ? "abs(" : "while.(1,");
        put(g, "theta");
        for (int i = 0; i < n - 3; i++)
            put(g, "+1");
        put(g, ")");
        break;
    default:
        for (int i = 0; i < n / 3; i++)
            put(g, "clip(");
        put(g, "theta");
        for (int i = 0; i < n / 3; i++)
            put(g, ",0,1)");
    }
}

static void gen(Gen *g, int depth)
{
    static const char *const atoms[] = {
        "theta", "W", "H", "PI", "E", "PHI", "1", "0.5", "2e3", "0x1f", "-3dB",
        "1k", "nan(while)", "x", "thetaa", "", "while", "QP2LAMBDA", " ",
    };
    /* names and the number of arguments they take */
    static const struct { const char *name; int args; } names[] = {
        { "while", 2 }, { "taylor", 2 }, { "taylor", 3 }, { "root", 2 },
        { "print", 1 }, { "print", 2 }, { "gcd", 2 }, { "clip", 3 },
        { "while", 2 }, { "root", 2 }, { "sin", 1 }, { "cos", 1 },
        { "max", 2 }, { "if", 2 }, { "ifnot", 3 }, { "st", 2 }, { "ld", 1 },
        { "abs", 1 }, { "pow", 2 }, { "lerp", 3 }, { "randomi", 3 },
        { "between", 3 }, { "sqrt", 1 }, { "foo", 1 }, { "", 1 },
        { "sinh", 1 }, { "atan2", 2 }, { "not", 1 },
    };
    static const char *const junk[] = {
        "", "", "", "", ".", "~", "+", " ", "-", "*", "..", "=", "root.",
        "(", ",", ")", "while",
    };
    static const char *const ops[] = { "+", "-", "*", "/", "^", ";", " + ", "," };

    switch (depth > 0 ? pick(g, 12) : 0) {
    case 0: case 1: case 2:
        put(g, atoms[pick(g, FF_ARRAY_ELEMS(atoms))]);
        break;
    case 3: case 4: case 5: case 6: {
        int f = pick(g, FF_ARRAY_ELEMS(names));
        int args = pick(g, 4) ? names[f].args : 1 + pick(g, 4);

        put(g, names[f].name);
        put(g, junk[pick(g, FF_ARRAY_ELEMS(junk))]);
        put(g, "(");
        for (int i = 0; i < args; i++) {
            if (i)
                put(g, ",");
            if (pick(g, 12))
                gen(g, depth - 1);
        }
        put(g, pick(g, 32) ? ")" : "");
        break;
    }
    case 7: case 8: case 9:
        gen(g, depth - 1);
        put(g, ops[pick(g, FF_ARRAY_ELEMS(ops))]);
        gen(g, depth - 1);
        break;
    case 10:
        put(g, pick(g, 2) ? "-" : "(");
        gen(g, depth - 1);
        put(g, pick(g, 8) ? ")" : "");
        break;
    default:
        if (pick(g, 4))
            gen(g, depth - 1);
        else
            limit_run(g);
    }
}

static const struct {
    int type;
    const char *name;
} unbounded_types[] = {
    { e_while, "while" }, { e_taylor, "taylor" }, { e_root, "root" },
    { e_print, "print" }, { e_gcd, "gcd" },
};

/* the cost of eval.c's tree, read from the tree itself */
static unsigned tree_ops(const AVExpr *e, const char **refused)
{
    uint64_t ops = 1;

    for (int i = 0; i < FF_ARRAY_ELEMS(unbounded_types); i++)
        if (e->type == unbounded_types[i].type && !*refused)
            *refused = unbounded_types[i].name;
    for (int i = 0; i < 3; i++)
        if (e->param[i]) {
            uint64_t param = tree_ops(e->param[i], refused);
            /* eval_expr() evaluates the first of clip() twice */
            ops += param << (!i && e->type == e_clip);
        }
    return FFMIN(ops, OPS_CAP);
}

/* whether eval.c's parse_expr() takes all of s, before av_expr_parse()
 * checks the arguments of each function */
static int eval_parses(const char *s, const char *const *consts)
{
    Parser p = { .class = &eval_class, .stack_index = 100,
                 .const_names = consts };
    char *w = av_malloc(strlen(s) + 1), *wp = w;
    AVExpr *e = NULL;
    int ret;

    ck_assert_ptr_nonnull(w);
    for (; *s; s++)
        if (!av_isspace(*s))
            *wp++ = *s;
    *wp = 0;
    p.s = w;
    ret = parse_expr(&e, &p);
    if (ret >= 0 && *p.s)
        ret = AVERROR(EINVAL);
    av_expr_free(e);
    av_free(w);
    return ret >= 0;
}

/* per run: expressions tried, parsed by eval.c, with an unbounded function */
static int tried, parsed, with_unbounded;

START_TEST(test_scan_agrees)
{
    static const char *const *const consts[] = { curve_var_names, center_var_names };
    Gen g = { .state = 0x9e3779b97f4a7c15ULL * (_i + 1) };

    for (int n = 0; n < 4000; n++) {
        const char *const *names = consts[n & 1];
        const char *refused = NULL;
        ExprCost cost = { 0 };
        AVExpr *e = NULL;
        int scanned;

        g.len = 0;
        g.buf[0] = 0;
        gen(&g, 1 + pick(&g, 6));
        tried++;
        scanned = expr_cost(&cost, g.buf, names) == 0;
        ck_assert_msg(scanned == eval_parses(g.buf, names), "'%s': %s", g.buf,
                      scanned ? "the scan parsed it, eval.c did not"
                              : "eval.c parsed it, the scan did not");
        if (av_expr_parse(&e, g.buf, names, NULL, NULL, NULL, NULL, 0, NULL) < 0)
            continue;
        parsed++;
        ck_assert_msg(cost.ops == tree_ops(e, &refused),
                      "'%s': the scan counts %u operations, the tree has %u",
                      g.buf, cost.ops, tree_ops(e, &refused));
        ck_assert_msg(!cost.refused == !refused &&
                      (!refused || !strcmp(cost.refused, refused)),
                      "'%s': the scan finds %s(), the tree has %s()", g.buf,
                      cost.refused ? cost.refused : "no unbounded function",
                      refused ? refused : "no unbounded function");
        with_unbounded += !!refused;
        av_expr_free(e);
    }
}
END_TEST

/* the runs above met every case: a check that cannot fail is none */
START_TEST(test_scan_coverage)
{
    ck_assert_int_eq(tried, 20 * 4000);
    ck_assert_msg(parsed >= 5000, "only %d expressions parsed", parsed);
    ck_assert_msg(with_unbounded >= 1000, "only %d with while() and the others",
                  with_unbounded);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("polaroverture_expr");
    TCase *tc = tcase_create("expr");
    SRunner *sr;
    int failed;

    av_log_set_level(AV_LOG_QUIET);
    tcase_add_loop_test(tc, test_scan_agrees, 0, 20);
    tcase_add_test(tc, test_scan_coverage);
    suite_add_tcase(s, tc);

    sr = srunner_create(s);
    /* the counts of the runs are kept for the coverage test */
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
