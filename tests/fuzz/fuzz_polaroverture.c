/*
 * libFuzzer target: the bytes choose a pixel format, frame sizes (1x1 and odd
 * ones included), frame counts, time bases, options (curve, x0 and y0
 * expressions of a grammar, expression()) and runtime commands (those
 * expressions too); a two-source graph with
 * polaroverture then runs to its end. Inputs that start with 0xFF are a
 * polarswitch graph instead (fuzz_polarswitch()). Anything but a clean success or a clean
 * error is a finding: the sanitizers report memory errors and UB, libFuzzer
 * crashes, hangs and leaks.
 */

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libavfilter/avfilter.h"
#include "libavfilter/buffersink.h"
#include "libavfilter/buffersrc.h"
#include "libavutil/channel_layout.h"
#include "libavutil/frame.h"
#include "libavutil/log.h"
#include "libavutil/opt.h"
#include "libavutil/pixdesc.h"
#include "libavutil/samplefmt.h"

typedef struct Input {
    const uint8_t *data;
    size_t size, pos;
} Input;

static unsigned byte(Input *in)
{
    return in->pos < in->size ? in->data[in->pos++] : 0;
}

static const enum AVPixelFormat formats[] = {
    AV_PIX_FMT_YUV420P, AV_PIX_FMT_YUV422P, AV_PIX_FMT_YUV444P, AV_PIX_FMT_YUV440P,
    AV_PIX_FMT_YUV411P, AV_PIX_FMT_YUV410P, AV_PIX_FMT_YUVJ420P, AV_PIX_FMT_YUVA420P,
    AV_PIX_FMT_YUVA444P, AV_PIX_FMT_GBRP, AV_PIX_FMT_GBRAP, AV_PIX_FMT_GRAY8,
    AV_PIX_FMT_GRAY16, AV_PIX_FMT_YUV420P10, AV_PIX_FMT_YUV422P12, AV_PIX_FMT_YUV444P16,
    AV_PIX_FMT_YUVA420P10, AV_PIX_FMT_YUVA444P16, AV_PIX_FMT_GBRP12, AV_PIX_FMT_GBRAP16,
    AV_PIX_FMT_GRAY10, AV_PIX_FMT_YUV420P9, AV_PIX_FMT_YUV440P12, AV_PIX_FMT_GBRP9,
};

static const char *const curves[]   = { "cos", "sin2", "cos2", "cossin", "cosec3", "circle",
                                        "cardioid", "rose3", "rose4", "lemniscate" };
static const char *const timings[]  = { "linear", "area", "bogus" };
static const char *const easings[]  = { "linear", "in", "out", "inout" };
static const char *const angles[]   = { "full", "half" };
static const char *const aligns[]   = { "start", "pts" };
static const char *const kinds[]    = { "polar", "fade" };
static const char *const centres[]  = { "(W-1)/2", "0", "W", "-W", "H*3", "0/0", "1/0", "W/3" };
static const AVRational tbs[]       = { { 1, 25 }, { 1, 1000 }, { 1, 90000 }, { 1001, 30000 } };

static void put(char *out, int size, int *len, const char *s)
{
    int n = strlen(s);

    if (*len + n < size) {
        memcpy(out + *len, s, n + 1);
        *len += n;
    }
}

/* a node of expression(), at most depth levels deep */
static void expression_node(Input *in, char *out, int size, int *len, int depth)
{
    static const char *const atoms[] = { "theta", "W", "H", "PI", "1", "2", "0.5", "1e9",
        "-3dB", "0x1f", "nan(while)", "while", "x", "" };
    /* while(), taylor(), root(), gcd() and print() the filters refuse, the
     * others they take (clip() evaluates its first argument twice) */
    static const char *const names[] = { "while", "taylor", "root", "gcd", "print", "clip",
        "sin", "cos", "tan", "max", "if", "st", "ld", "sqrt", "abs", "pow", "lerp", "foo", "" };
    /* what the parser skips between a name and '(' */
    static const char *const junk[] = { "", "", "", ".", "~", "+", " ", "..", "=", "sin.", ",", ")" };
    static const char *const ops[] = { "+", "-", "*", "/", "^", ";", "," };
    static const char *const nests[] = { "root.(", "taylor~(", "while+(", "root(", "clip(" };
    int n;

    switch (depth > 0 ? byte(in) % 8 : 0) {
    case 0:
        put(out, size, len, atoms[byte(in) % FF_ARRAY_ELEMS(atoms)]);
        break;
    case 1: case 2:
        put(out, size, len, names[byte(in) % FF_ARRAY_ELEMS(names)]);
        put(out, size, len, junk[byte(in) % FF_ARRAY_ELEMS(junk)]);
        put(out, size, len, "(");
        n = 1 + byte(in) % 3;
        for (int i = 0; i < n; i++) {
            if (i)
                put(out, size, len, ",");
            if (byte(in) % 8)
                expression_node(in, out, size, len, depth - 1);
        }
        put(out, size, len, byte(in) % 16 ? ")" : "");
        break;
    case 3:
        expression_node(in, out, size, len, depth - 1);
        put(out, size, len, ops[byte(in) % FF_ARRAY_ELEMS(ops)]);
        expression_node(in, out, size, len, depth - 1);
        break;
    case 4:
        put(out, size, len, byte(in) & 1 ? "-" : "(");
        expression_node(in, out, size, len, depth - 1);
        put(out, size, len, byte(in) % 8 ? ")" : "");
        break;
    case 5:
        /* a chain about the limit of operations */
        put(out, size, len, "theta");
        n = 28 + byte(in) % 8;
        for (int i = 0; i < n; i++)
            put(out, size, len, byte(in) & 1 ? "+1" : "*W");
        break;
    default:
        /* the same function nested */
        n = 1 + byte(in) % 6;
        for (int i = 0, k = byte(in) % FF_ARRAY_ELEMS(nests); i < n; i++)
            put(out, size, len, nests[k]);
        expression_node(in, out, size, len, depth - 1);
        for (int i = 0; i < n; i++)
            put(out, size, len, byte(in) & 1 ? ",9)" : ",0,1)");
    }
}

/*
 * An expression for curve, x0 or y0, from a grammar of the spellings
 * FFmpeg's parser takes: a function's name, any text, then '('
 * (while.(1,1) is while(1,1)); nested root(), taylor(), while() and
 * clip(); chains about the limit of operations; missing and dropped
 * arguments. Whatever it makes, the filters refuse or evaluate in a
 * bounded time: a hang is a finding (libFuzzer's -timeout).
 */
static void expression(Input *in, char *out, int size)
{
    int len = 0;

    out[0] = 0;
    expression_node(in, out, size, &len, 1 + byte(in) % 5);
}

/* a start point: a usual one, any double, from its bits (the filter
 * refuses NaN and infinities cleanly), or an expression() */
static void centre(Input *in, char *out, int size)
{
    union { uint64_t u; double d; } v = { 0 };

    if (byte(in) % 8 == 0) {
        expression(in, out, size);
        return;
    }
    if (byte(in) % 4) {
        snprintf(out, size, "%s", centres[byte(in) % FF_ARRAY_ELEMS(centres)]);
        return;
    }
    for (int i = 0; i < 8; i++)
        v.u = v.u << 8 | byte(in);
    snprintf(out, size, "%.17g", v.d);
}

static void fill(AVFrame *f, Input *in)
{
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(f->format);
    unsigned seed = byte(in) | byte(in) << 8;
    int mask = (1 << desc->comp[0].depth) - 1;

    for (int p = 0; p < 4 && f->data[p]; p++) {
        int h = p == 1 || p == 2 ? AV_CEIL_RSHIFT(f->height, desc->log2_chroma_h) : f->height;
        int w = p == 1 || p == 2 ? AV_CEIL_RSHIFT(f->width, desc->log2_chroma_w) : f->width;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                seed = seed * 1664525u + 1013904223u;
                if (desc->comp[0].depth > 8)
                    ((uint16_t *)(f->data[p] + y * f->linesize[p]))[x] = (seed >> 12) & mask;
                else
                    f->data[p][y * f->linesize[p] + x] = seed >> 24;
            }
    }
}

/* EOF on an input's video and, if it has one, its audio */
static int end_input(AVFilterContext *video, AVFilterContext *audio)
{
    int ret = av_buffersrc_add_frame(video, NULL);

    return ret < 0 || !audio ? ret : av_buffersrc_add_frame(audio, NULL);
}

/*
 * A runtime command to the filter named target, sent now or queued by time
 * (as sendcmd and ffmpeg's "C" key queue them) to run at the frame at or
 * after now + 0 to 3 frames of 25 fps: inside ff_inlink_consume_frame(), in
 * the middle of a step of the filter.
 */
static void command(AVFilterGraph *graph, const char *target, const char *cmd,
                    const char *arg, Input *in, double now)
{
    if (byte(in) % 3)
        avfilter_graph_send_command(graph, target, cmd, arg, NULL, 0, 0);
    else
        avfilter_graph_queue_command(graph, target, cmd, arg, 0, now + (byte(in) % 4) / 25.0);
}

/*
 * polarswitch: 2 to 4 video inputs, with audio or not, frames pushed in an
 * order the bytes choose (an input ahead, stalled, ending early), and
 * switch, cut and shape commands among them.
 */
static int fuzz_polarswitch(Input *in)
{
    static const char *const cmds[][2] = { { "switch", "1" }, { "switch", "0" }, { "cut", "2" },
        { "cut", "1" }, { "switch", "3" }, { "switch", "x" }, { "curve", "rose3" }, { "x0", "1e35" },
        { "softness", "0.4" }, { "spin", "3" }, { "cut", "0" }, { "reach", "0.2" }, { "switch", "" },
        { "cut", "" }, { "preview", "2" }, { "preview", "0" }, { "status", "" } };
    /* every filter named: avfilter_graph_queue_command() compares the
     * target with each filter's name, NULL or not (FFmpeg's bug) */
    static const char *const names[] = { "v0", "a0", "v1", "a1", "v2", "a2", "v3", "a3" };
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *vsrc[4] = { NULL }, *asrc[4] = { NULL }, *vsink = NULL, *asink = NULL, *ps;
    int n = 2 + byte(in) % 3, audio = byte(in) & 1, w = 1 + byte(in) % 24, h = 1 + byte(in) % 24;
    int ended[4] = { 0 }, count[4] = { 0 }, acount[4] = { 0 };
    enum AVSampleFormat afmt = byte(in) & 1 ? AV_SAMPLE_FMT_S16 : AV_SAMPLE_FMT_FLTP;
    char args[256], expr[1024];
    AVFrame *frame = NULL;

    if (!graph)
        return 0;
    graph->nb_threads = 1 + byte(in) % 2;
    snprintf(args, sizeof(args), "inputs=%d:audio=%d:duration=%d:curve=%s:softness=%g:map=%d:"
             "fallback=%d:timeout=%d:autoreturn=%d",
             n, audio, 1 + (int)(byte(in) % 5) * 40000, curves[byte(in) % FF_ARRAY_ELEMS(curves)],
             (byte(in) % 4) / 4.0, byte(in) % n, (int)(byte(in) % (n + 1)) - 1,
             (int)(byte(in) % 3) * 40000, byte(in) & 1);
    if (!(ps = avfilter_graph_alloc_filter(graph, avfilter_get_by_name("polarswitch"), "ps")) ||
        avfilter_init_str(ps, args) < 0)
        goto end;
    for (int i = 0; i < n; i++) {
        snprintf(args, sizeof(args), "video_size=%dx%d:pix_fmt=%d:time_base=1/%d:pixel_aspect=1/1",
                 w, h, AV_PIX_FMT_YUV420P, i && byte(in) % 4 == 0 ? 50 : 25);
        if (avfilter_graph_create_filter(&vsrc[i], avfilter_get_by_name("buffer"), names[2 * i], args, NULL, graph) < 0 ||
            avfilter_link(vsrc[i], 0, ps, audio ? 2 * i : i) < 0)
            goto end;
        if (!audio)
            continue;
        snprintf(args, sizeof(args), "sample_rate=8000:sample_fmt=%s:channel_layout=mono:time_base=1/8000",
                 av_get_sample_fmt_name(afmt));
        if (avfilter_graph_create_filter(&asrc[i], avfilter_get_by_name("abuffer"), names[2 * i + 1], args, NULL, graph) < 0 ||
            avfilter_link(asrc[i], 0, ps, 2 * i + 1) < 0)
            goto end;
    }
    if (avfilter_graph_create_filter(&vsink, avfilter_get_by_name("buffersink"), "v", NULL, NULL, graph) < 0 ||
        avfilter_link(ps, 0, vsink, 0) < 0 ||
        (audio && (avfilter_graph_create_filter(&asink, avfilter_get_by_name("abuffersink"), "a", NULL, NULL, graph) < 0 ||
                   avfilter_link(ps, 1, asink, 0) < 0)) ||
        avfilter_graph_config(graph, NULL) < 0)
        goto end;
    if (!(frame = av_frame_alloc()))
        goto end;
    for (int step = 0; step < 60 && in->pos < in->size; step++) {
        int i = byte(in) % n, op = byte(in) % 16;

        if (op == 0 && !ended[i]) {
            if (end_input(vsrc[i], asrc[i]) < 0)
                goto end;
            ended[i] = 1;
        } else if (op < 3) {
            int c = byte(in) % FF_ARRAY_ELEMS(cmds);

            if (byte(in) % 4) {
                command(graph, "ps", cmds[c][0], cmds[c][1], in, count[i] / 25.0);
            } else {
                expression(in, expr, sizeof(expr));
                command(graph, "ps", (const char *[]){ "curve", "x0", "y0" }[c % 3], expr, in,
                        count[i] / 25.0);
            }
        } else if (!ended[i]) {
            /* now and then a frame out of order or of another size */
            frame->format = AV_PIX_FMT_YUV420P;
            frame->width  = byte(in) % 32 ? w : w + 1;
            frame->height = h;
            frame->pts    = count[i]++ * (byte(in) % 8 ? 1 : -3);
            if (av_frame_get_buffer(frame, 0) < 0)
                goto end;
            fill(frame, in);
            if (av_buffersrc_add_frame(vsrc[i], frame) < 0)
                goto end;
            av_frame_unref(frame);
            if (audio) {
                frame->format      = afmt;
                frame->sample_rate = 8000;
                frame->nb_samples  = 1 + byte(in) % 400;
                av_channel_layout_default(&frame->ch_layout, 1);
                frame->pts = acount[i];
                acount[i] += frame->nb_samples;
                if (av_frame_get_buffer(frame, 0) < 0)
                    goto end;
                memset(frame->data[0], byte(in), frame->nb_samples * av_get_bytes_per_sample(afmt));
                if (av_buffersrc_add_frame(asrc[i], frame) < 0)
                    goto end;
                av_frame_unref(frame);
            }
        }
        while (av_buffersink_get_frame(vsink, frame) >= 0)
            av_frame_unref(frame);
        while (asink && av_buffersink_get_frame(asink, frame) >= 0)
            av_frame_unref(frame);
    }
    for (int i = 0; i < n; i++)
        if (!ended[i] && end_input(vsrc[i], asrc[i]) < 0)
            goto end;
    while (av_buffersink_get_frame(vsink, frame) >= 0)
        av_frame_unref(frame);
    while (asink && av_buffersink_get_frame(asink, frame) >= 0)
        av_frame_unref(frame);
end:
    av_frame_free(&frame);
    avfilter_graph_free(&graph);
    return 0;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    /* a library without the filters would fuzz nothing and find nothing */
    if (!avfilter_get_by_name("polaroverture") || !avfilter_get_by_name("polarswitch")) {
        fprintf(stderr, "fuzz_polaroverture: the library has no polaroverture or no polarswitch\n");
        abort();
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    Input in = { data, size, 0 };
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *src[2] = { NULL }, *sink = NULL, *po = NULL;
    enum AVPixelFormat fmt = formats[byte(&in) % FF_ARRAY_ELEMS(formats)];
    int w = 1 + byte(&in) % 40, h = 1 + byte(&in) % 30;
    int frames[2] = { byte(&in) % 14, byte(&in) % 14 };
    AVRational tb[2] = { tbs[byte(&in) % 4], tbs[byte(&in) % 4] };
    int step[2] = { 1 + byte(&in) % 3, 1 + byte(&in) % 3 };
    int64_t jump[2] = { 0, 0 };     /* timestamp discontinuities so far */
    char expr[1024], opts[512], args[128], x0[1024], y0[1024];
    AVFrame *frame = NULL;
    int ret;

    av_log_set_level(AV_LOG_QUIET);
    if (!graph)
        return 0;
    /* inputs starting with 0xFF are polarswitch's */
    if (size && data[0] == 0xFF) {
        avfilter_graph_free(&graph);
        in.pos = 1;
        return fuzz_polarswitch(&in);
    }
    graph->nb_threads = 1 + byte(&in) % 3;

    expression(&in, expr, sizeof(expr));
    centre(&in, x0, sizeof(x0));
    centre(&in, y0, sizeof(y0));
    if (!(byte(&in) & 1))
        snprintf(expr, sizeof(expr), "%s", curves[byte(&in) % FF_ARRAY_ELEMS(curves)]);
    /* the expressions as they are, with no option string syntax around them */
    snprintf(opts, sizeof(opts),
             "duration=%d:offset=%d:reach=%g:timing=%s:softness=%g:"
             "easing=%s:invert=%d:angle=%s:spin=%g:transition=%s:align=%s",
             (int)(byte(&in) % 5) * 40000, (int)(byte(&in) % 4) * 40000 - (byte(&in) % 7 == 0) * 1040000,
             (1 + byte(&in) % 40) / 10.0, timings[byte(&in) % 3], (byte(&in) % 12) / 10.0,
             easings[byte(&in) % 4], byte(&in) & 1, angles[byte(&in) & 1],
             byte(&in) % 4 ? 0 : ((int)byte(&in) - 128) / 16.0, kinds[byte(&in) % 4 == 0],
             aligns[byte(&in) & 1]);

    for (int i = 0; i < 2; i++) {
        snprintf(args, sizeof(args), "video_size=%dx%d:pix_fmt=%d:time_base=%d/%d:pixel_aspect=1/1",
                 w, i && byte(&in) % 16 == 0 ? h + 1 : h, fmt, tb[i].num, tb[i].den);
        if (avfilter_graph_create_filter(&src[i], avfilter_get_by_name("buffer"),
                                         i ? "second" : "main", args, NULL, graph) < 0)
            goto end;
    }
    if (avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"), "out",
                                     NULL, NULL, graph) < 0)
        goto end;
    if (!(po = avfilter_graph_alloc_filter(graph, avfilter_get_by_name("polaroverture"), "po")) ||
        av_opt_set(po->priv, "curve", expr, 0) < 0 || av_opt_set(po->priv, "x0", x0, 0) < 0 ||
        av_opt_set(po->priv, "y0", y0, 0) < 0 || avfilter_init_str(po, opts) < 0 ||
        avfilter_link(src[0], 0, po, 0) < 0 || avfilter_link(src[1], 0, po, 1) < 0 ||
        avfilter_link(po, 0, sink, 0) < 0 ||
        avfilter_graph_config(graph, NULL) < 0)
        goto end;

    if (!(frame = av_frame_alloc()))
        goto end;
    for (int n = 0; n < 14; n++) {
        for (int i = 0; i < 2; i++) {
            if (n == frames[i]) {
                ret = av_buffersrc_add_frame(src[i], NULL);   /* EOF; a second one is refused */
                continue;
            }
            if (n > frames[i])
                continue;
            /* now and then a frame of another format, as buffersrc passes
             * them on (ffmpeg -reinit_filter 0), and timestamps that jump */
            frame->format = byte(&in) % 32 ? fmt : AV_PIX_FMT_YUV444P16;
            frame->width = w;
            frame->height = h;
            if (byte(&in) % 16 == 0)
                jump[i] += ((int)byte(&in) - 128) * step[i] * 4;
            frame->pts = (int64_t)n * step[i] * (tb[i].den / tb[i].num / 25 + 1) + jump[i];
            if (av_frame_get_buffer(frame, 0) < 0)
                goto end;
            fill(frame, &in);
            ret = av_buffersrc_add_frame(src[i], frame);
            av_frame_unref(frame);
            if (ret < 0)
                goto end;
        }
        if (byte(&in) % 8 == 0) {
            static const char *const cmds[][2] = { { "curve", "rose3" }, { "curve", "cos(" },
                { "softness", "0.3" }, { "softness", "7" }, { "x0", "0/0" }, { "spin", "2" },
                { "easing", "inout" }, { "start", "" }, { "reach", "0.1" }, { "invert", "1" },
                { "x0", "1e35" }, { "y0", "-3e38" }, { "x0", "1.7e308" } };
            int c = byte(&in) % FF_ARRAY_ELEMS(cmds);

            if (byte(&in) % 4) {
                command(graph, "po", cmds[c][0], cmds[c][1], &in, n / 25.0);
            } else {
                expression(&in, expr, sizeof(expr));
                command(graph, "po", (const char *[]){ "curve", "x0", "y0" }[c % 3], expr, &in,
                        n / 25.0);
            }
        }
        while ((ret = av_buffersink_get_frame(sink, frame)) >= 0)
            av_frame_unref(frame);
        if (ret != AVERROR(EAGAIN) && ret != AVERROR_EOF)
            goto end;
    }
    for (int i = 0; i < 2; i++)
        ret = av_buffersrc_add_frame(src[i], NULL);
    while (av_buffersink_get_frame(sink, frame) >= 0)
        av_frame_unref(frame);

end:
    av_frame_free(&frame);
    avfilter_graph_free(&graph);
    return 0;
}
