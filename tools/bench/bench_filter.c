/*
 * In-process benchmark of polaroverture, run by "make bench": the median
 * per-frame time of the filter on identical inputs next to the memcpy of one
 * output frame (the floor), and the mask initialisation time.
 *
 *   bench_filter WIDTH HEIGHT PIX_FMT THREADS ITERATIONS OPTIONS
 *   bench_filter WIDTH HEIGHT PIX_FMT THREADS ITERATIONS OPTIONS CMD ARG ARG2
 *   bench_filter memcpy BYTES ITERATIONS
 *   bench_filter switch WIDTH HEIGHT PIX_FMT THREADS ITERATIONS OPTIONS
 *   bench_filter passthrough WIDTH HEIGHT PIX_FMT ITERATIONS NEXT
 *
 * Prints one line: "frame_ms init_ms", or "memcpy_ms". With a command, the
 * frames alternate between frames after no command and frames after the
 * runtime command CMD (its argument alternating between ARG and ARG2, so
 * that every command changes something), as a live stream with one command
 * a frame at most has them: "frame_ms init_ms command_ms delay_median_ms
 * delay_max_ms", command_ms the median time of the command itself, delay
 * what a frame after a command took beyond the median frame without one.
 *
 * switch: polarswitch with two inputs, a frame on each per output frame:
 * "pass_ms null_ms blend_ms po_blend_ms switch_ms delay_ms latency_max_ms":
 * the median frame outside a transition, the same through the null filter
 * (a bare pass-through), a frame in a transition at p = 0.5 and the same
 * through polaroverture, the switch command itself, what the frame after
 * it took beyond a frame outside a transition, and the longest time from
 * a frame pushed to its output frame outside a transition (the latency
 * the filter adds).
 *
 * opencl WIDTH HEIGHT PIX_FMT ITERATIONS: on OpenCL frames uploaded once
 * (resident, as a GPU pipeline has them), at p = 0.5: "ocl_ms cpu_ms
 * wipe_ms fade_ms", the median frame of polaroverture_opencl, of
 * polaroverture between hwdownload and hwupload, and of xfade_opencl's
 * wipeleft and fade.
 *
 * passthrough: the filter NEXT (an in-place filter: lutyuv, drawbox) on
 * frames that polaroverture passes on before its transition, against the
 * same after xfade before its transition and alone: "alone_ms po_ms
 * xfade_ms", the median frame of each. The frames come in writable (each
 * output frame is the next input), as a decoder's do.
 */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libavfilter/avfilter.h"
#include "libavfilter/buffersink.h"
#include "libavfilter/buffersrc.h"
#include "libavutil/cpu.h"
#include "libavutil/frame.h"
#include "libavutil/hwcontext.h"
#include "libavutil/mem.h"
#include "libavutil/pixdesc.h"
#include "libavutil/time.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, n, sizeof(*v), cmp_double);
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

static void die(const char *what, int err)
{
    fprintf(stderr, "bench_filter: %s: %s\n", what, av_err2str(err));
    exit(1);
}

static AVFrame *make_frame(int w, int h, enum AVPixelFormat fmt, unsigned seed)
{
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(fmt);
    AVFrame *f = av_frame_alloc();
    int ret;

    if (!f)
        die("frame", AVERROR(ENOMEM));
    f->width = w;
    f->height = h;
    f->format = fmt;
    if ((ret = av_frame_get_buffer(f, 0)) < 0)
        die("frame buffer", ret);
    for (int p = 0; p < 4 && f->data[p]; p++) {
        int ph = p == 1 || p == 2 ? AV_CEIL_RSHIFT(h, desc->log2_chroma_h) : h;
        for (int y = 0; y < ph; y++)
            for (int x = 0; x < f->linesize[p]; x++) {
                seed = seed * 1664525u + 1013904223u;
                f->data[p][y * f->linesize[p] + x] = seed >> 24;
            }
    }
    /* keep 9-16 bit samples within their depth */
    if (desc->comp[0].depth > 8 && desc->comp[0].depth < 16)
        for (int p = 0; p < 4 && f->data[p]; p++)
            for (int i = 0; i < f->linesize[p] * (p == 1 || p == 2 ?
                     AV_CEIL_RSHIFT(h, desc->log2_chroma_h) : h) / 2; i++)
                ((uint16_t *)f->data[p])[i] &= (1 << desc->comp[0].depth) - 1;
    return f;
}

/* one frame at pts on each of nb_in inputs through the filter, in ms */
static double push_pull(AVFilterContext **src, int nb_in, AVFilterContext *sink,
                        AVFrame **in, AVFrame *out, int64_t pts,
                        int64_t duration)
{
    int64_t t0 = av_gettime_relative();
    int ret;

    for (int k = 0; k < nb_in; k++) {
        in[k]->pts = pts;
        in[k]->duration = duration;
        if ((ret = av_buffersrc_add_frame_flags(src[k], in[k],
                                                AV_BUFFERSRC_FLAG_KEEP_REF)) < 0)
            die("push", ret);
    }
    if ((ret = av_buffersink_get_frame(sink, out)) < 0)
        die("pull", ret);
    av_frame_unref(out);
    return (av_gettime_relative() - t0) / 1000.0;
}

/* a graph of nb_in buffer sources into "name=opts" and a sink */
static AVFilterGraph *make_graph(const char *name, const char *opts, int nb_in,
                                 int w, int h, enum AVPixelFormat fmt,
                                 int threads, AVFilterContext **src,
                                 AVFilterContext **sink)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *f;
    char args[256];
    int ret;

    if (!graph)
        die("graph", AVERROR(ENOMEM));
    graph->nb_threads = threads;
    snprintf(args, sizeof(args), "video_size=%dx%d:pix_fmt=%d:time_base=1/1000:pixel_aspect=1/1",
             w, h, fmt);
    for (int i = 0; i < nb_in; i++)
        if ((ret = avfilter_graph_create_filter(&src[i], avfilter_get_by_name("buffer"),
                                                NULL, args, NULL, graph)) < 0)
            die("buffer", ret);
    if ((ret = avfilter_graph_create_filter(sink, avfilter_get_by_name("buffersink"),
                                            "out", NULL, NULL, graph)) < 0 ||
        (ret = avfilter_graph_create_filter(&f, avfilter_get_by_name(name), "f",
                                            opts, NULL, graph)) < 0)
        die(name, ret);
    for (int i = 0; i < nb_in; i++)
        if ((ret = avfilter_link(src[i], 0, f, i)) < 0)
            die("links", ret);
    if ((ret = avfilter_link(f, 0, *sink, 0)) < 0 ||
        (ret = avfilter_graph_config(graph, NULL)) < 0)
        die("configuration", ret);
    return graph;
}

/* push_pull() for the switch benchmark: the first frame lasts to half-way
 * (polaroverture does not count a jump in the main input's timestamps as
 * time of the transition) */
static double push_pull_n(AVFilterContext **src, int nb_in, AVFilterContext *sink,
                          AVFrame **in, AVFrame *out, int64_t pts)
{
    return push_pull(src, nb_in, sink, in, out, pts, pts ? 1 : 50000);
}

/* polarswitch against a bare pass-through and polaroverture */
static int bench_switch(int w, int h, enum AVPixelFormat fmt, int threads,
                        int iters, const char *opts)
{
    AVFilterContext *src[2], *sink;
    AVFilterGraph *graph;
    AVFrame *in[2] = { make_frame(w, h, fmt, 1), make_frame(w, h, fmt, 2) };
    AVFrame *out = av_frame_alloc();
    double *t = av_malloc_array(iters, sizeof(*t));
    double *c = av_malloc_array(iters, sizeof(*c));
    double pass, null, blend, po_blend, latency = 0, delay;
    char buf[512];
    int64_t pts = 0, t0;
    int ret;

    if (!out || !t || !c)
        die("frames", AVERROR(ENOMEM));
    /* the jump to half-way is warned about */
    av_log_set_level(AV_LOG_ERROR);
    /* outside a transition, each frame's time is the latency it sees */
    snprintf(buf, sizeof(buf), "%s:duration=100", opts);
    graph = make_graph("polarswitch", buf, 2, w, h, fmt, threads, src, &sink);
    for (int i = 0; i < iters; i++) {
        t[i] = push_pull_n(src, 2, sink, in, out, pts++);
        latency = FFMAX(latency, t[i]);
    }
    pass = median(t, iters);
    /* in a transition of 100 s, half-way */
    if ((ret = avfilter_graph_send_command(graph, "f", "switch", "1", NULL, 0, 0)) < 0)
        die("switch", ret);
    push_pull_n(src, 2, sink, in, out, pts);
    pts += 50000;
    for (int i = 0; i < iters; i++)
        t[i] = push_pull_n(src, 2, sink, in, out, pts++);
    blend = median(t, iters);
    avfilter_graph_free(&graph);

    /* switches: a command, the frame after it, a cut back, frames */
    graph = make_graph("polarswitch", buf, 2, w, h, fmt, threads, src, &sink);
    pts = 0;
    for (int i = 0; i < iters; i++) {
        const char *to = i & 1 ? "0" : "1";

        push_pull_n(src, 2, sink, in, out, pts++);
        t0 = av_gettime_relative();
        if ((ret = avfilter_graph_send_command(graph, "f", "switch", to, NULL, 0, 0)) < 0)
            die("switch", ret);
        c[i] = (av_gettime_relative() - t0) / 1000.0;
        t[i] = c[i] + push_pull_n(src, 2, sink, in, out, pts++) - pass;
        push_pull_n(src, 2, sink, in, out, pts++);
        /* the cut to the incoming input ends the transition */
        if ((ret = avfilter_graph_send_command(graph, "f", "cut", to, NULL, 0, 0)) < 0)
            die("cut", ret);
        push_pull_n(src, 2, sink, in, out, pts++);
    }
    delay = median(t, iters);
    avfilter_graph_free(&graph);

    graph = make_graph("null", NULL, 1, w, h, fmt, threads, src, &sink);
    for (int i = 0; i < iters; i++)
        t[i] = push_pull_n(src, 1, sink, in, out, i);
    null = median(t, iters);
    avfilter_graph_free(&graph);

    graph = make_graph("polaroverture", buf, 2, w, h, fmt, threads, src, &sink);
    push_pull_n(src, 2, sink, in, out, 0);
    for (int i = 0; i < iters; i++)
        t[i] = push_pull_n(src, 2, sink, in, out, 50000 + i);
    po_blend = median(t, iters);
    avfilter_graph_free(&graph);

    printf("%.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", pass, null, blend, po_blend,
           median(c, iters), delay, latency);
    av_frame_free(&in[0]);
    av_frame_free(&in[1]);
    av_frame_free(&out);
    av_free(t);
    av_free(c);
    return 0;
}

/* DESC from the sources src[] (its inputs NAMES) to END ("[out]"), and the
 * graph's configuration */
static void parse_chain(AVFilterGraph *graph, const char *desc,
                        AVFilterContext **src, const char *const *names,
                        int nb_in, AVFilterContext *end)
{
    AVFilterInOut *inputs = NULL, *outputs = NULL;
    int ret;

    for (int i = nb_in - 1; i >= -1; i--) {
        AVFilterInOut *io = avfilter_inout_alloc();
        if (!io || !(io->name = av_strdup(i < 0 ? "out" : names[i])))
            die("inout", AVERROR(ENOMEM));
        io->filter_ctx = i < 0 ? end : src[i];
        if (i < 0) {
            io->next = inputs;
            inputs = io;
        } else {
            io->next = outputs;
            outputs = io;
        }
    }
    if ((ret = avfilter_graph_parse_ptr(graph, desc, &inputs, &outputs, NULL)) < 0 ||
        (ret = avfilter_graph_config(graph, NULL)) < 0)
        die(desc, ret);
    avfilter_inout_free(&inputs);
    avfilter_inout_free(&outputs);
}

/* the median frame of "[in0][in1]before,next" (or "[in0]next"), each frame
 * pushed without a reference kept: writable, as a decoder's */
static double passthrough_chain(const char *before, const char *next, int w,
                                int h, enum AVPixelFormat fmt, int iters)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *src[2], *sink;
    AVFrame *in = make_frame(w, h, fmt, 1), *second = make_frame(w, h, fmt, 2);
    AVFrame *out = av_frame_alloc(), *swap;
    double *t = av_malloc_array(iters, sizeof(*t)), ms;
    char args[256], desc[512];
    int nb_in = before ? 2 : 1, ret;

    if (!graph || !out || !t)
        die("passthrough", AVERROR(ENOMEM));
    graph->nb_threads = 1;
    /* xfade takes constant-rate inputs only: a frame every millisecond */
    snprintf(args, sizeof(args), "video_size=%dx%d:pix_fmt=%d:time_base=1/1000:"
             "frame_rate=1000/1:pixel_aspect=1/1", w, h, fmt);
    if ((ret = avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"),
                                            "out", NULL, NULL, graph)) < 0)
        die("buffersink", ret);
    for (int i = 0; i < nb_in; i++) {
        char name[8];
        snprintf(name, sizeof(name), "in%d", i);
        if ((ret = avfilter_graph_create_filter(&src[i], avfilter_get_by_name("buffer"),
                                                name, args, NULL, graph)) < 0)
            die("buffer", ret);
    }
    if (before)
        snprintf(desc, sizeof(desc), "[in0][in1]%s,%s[out]", before, next);
    else
        snprintf(desc, sizeof(desc), "[in0]%s[out]", next);
    parse_chain(graph, desc, src, (const char *const[]){ "in0", "in1" }, nb_in, sink);

    /* a frame ahead: polaroverture passes one on once the next has come */
    for (int i = 0; i <= iters; i++) {
        int64_t t0 = av_gettime_relative();
        in->pts = second->pts = i;
        in->duration = second->duration = 1;
        if ((nb_in > 1 && (ret = av_buffersrc_add_frame_flags(src[1], second,
                                                               AV_BUFFERSRC_FLAG_KEEP_REF)) < 0) ||
            (ret = av_buffersrc_add_frame(src[0], in)) < 0)
            die("passthrough frame", ret);
        if (!i) {
            av_frame_free(&in);
            in = make_frame(w, h, fmt, 3);
            continue;
        }
        if ((ret = av_buffersink_get_frame(sink, out)) < 0)
            die("passthrough frame", ret);
        t[i - 1] = (av_gettime_relative() - t0) / 1000.0;
        /* the output, which only this loop holds, is the next input */
        swap = in;
        in = out;
        out = swap;
    }
    ms = median(t, iters);
    avfilter_graph_free(&graph);
    av_frame_free(&in);
    av_frame_free(&second);
    av_frame_free(&out);
    av_free(t);
    return ms;
}

/* the median frame of DESC ("[a][b]...[out]") on two OpenCL frames; with
 * upload, [out] goes through hwupload to the sink */
static double opencl_chain(const char *desc, int upload, AVBufferRef *device,
                           AVBufferRef *frames, AVFrame **hw, int iters)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *src[2], *sink, *end;
    AVFrame *out = av_frame_alloc();
    double *t = av_malloc_array(iters, sizeof(*t)), ms;
    const AVHWFramesContext *fc = (const AVHWFramesContext *)frames->data;
    int ret;

    if (!graph || !out || !t)
        die("opencl", AVERROR(ENOMEM));
    for (int i = 0; i < 2; i++) {
        AVBufferSrcParameters *par = av_buffersrc_parameters_alloc();
        if (!par ||
            !(src[i] = avfilter_graph_alloc_filter(graph, avfilter_get_by_name("buffer"),
                                                   i ? "b" : "a")))
            die("opencl source", AVERROR(ENOMEM));
        par->format = AV_PIX_FMT_OPENCL;
        par->width = fc->width;
        par->height = fc->height;
        par->time_base = (AVRational){ 1, 1000 };
        par->frame_rate = (AVRational){ 1000, 1 };
        par->sample_aspect_ratio = (AVRational){ 1, 1 };
        par->hw_frames_ctx = frames;
        ret = av_buffersrc_parameters_set(src[i], par);
        av_free(par);
        if (ret < 0 || (ret = avfilter_init_str(src[i], NULL)) < 0)
            die("opencl source", ret);
    }
    if ((ret = avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"),
                                            "out", NULL, NULL, graph)) < 0)
        die("buffersink", ret);
    end = sink;
    if (upload) {
        /* hwupload takes its device before its initialisation */
        if (!(end = avfilter_graph_alloc_filter(graph, avfilter_get_by_name("hwupload"), "up")) ||
            !(end->hw_device_ctx = av_buffer_ref(device)))
            die("hwupload", AVERROR(ENOMEM));
        if ((ret = avfilter_init_str(end, NULL)) < 0 ||
            (ret = avfilter_link(end, 0, sink, 0)) < 0)
            die("hwupload", ret);
    }
    parse_chain(graph, desc, src, (const char *const[]){ "a", "b" }, 2, end);
    /* the first frame lasts to half-way into a transition of 60 s */
    push_pull(src, 2, sink, hw, out, 0, 30000);
    for (int i = 0; i < iters; i++)
        t[i] = push_pull(src, 2, sink, hw, out, 30000 + i, 1);
    ms = median(t, iters);
    avfilter_graph_free(&graph);
    av_frame_free(&out);
    av_free(t);
    return ms;
}

static int bench_opencl(int w, int h, enum AVPixelFormat fmt, int iters)
{
    AVBufferRef *device = NULL, *frames;
    AVHWFramesContext *fc;
    AVFrame *hw[2];
    char cpu[512];
    int ret;

    /* a build with QSV warns that a device without Intel's media sharing
     * cannot map QSV frames */
    av_log_set_level(AV_LOG_ERROR);
    if ((ret = av_hwdevice_ctx_create(&device, AV_HWDEVICE_TYPE_OPENCL, NULL, NULL, 0)) < 0)
        die("OpenCL device", ret);
    if (!(frames = av_hwframe_ctx_alloc(device)))
        die("OpenCL frames", AVERROR(ENOMEM));
    fc = (AVHWFramesContext *)frames->data;
    fc->format = AV_PIX_FMT_OPENCL;
    fc->sw_format = fmt;
    fc->width = w;
    fc->height = h;
    if ((ret = av_hwframe_ctx_init(frames)) < 0)
        die("OpenCL frames", ret);
    for (int i = 0; i < 2; i++) {
        AVFrame *sw = make_frame(w, h, fmt, i + 1);
        if (!(hw[i] = av_frame_alloc()))
            die("frame", AVERROR(ENOMEM));
        if ((ret = av_hwframe_get_buffer(frames, hw[i], 0)) < 0 ||
            (ret = av_hwframe_transfer_data(hw[i], sw, 0)) < 0)
            die("upload", ret);
        av_frame_free(&sw);
    }
    snprintf(cpu, sizeof(cpu), "[a]hwdownload,format=%s[a1];[b]hwdownload,format=%s[b1];"
             "[a1][b1]polaroverture=duration=60[out]",
             av_get_pix_fmt_name(fmt), av_get_pix_fmt_name(fmt));
    printf("%.4f %.4f %.4f %.4f\n",
           opencl_chain("[a][b]polaroverture_opencl=duration=60[out]", 0, device, frames, hw, iters),
           opencl_chain(cpu, 1, device, frames, hw, iters),
           opencl_chain("[a][b]xfade_opencl=transition=wipeleft:duration=60[out]", 0, device, frames, hw, iters),
           opencl_chain("[a][b]xfade_opencl=transition=fade:duration=60[out]", 0, device, frames, hw, iters));
    for (int i = 0; i < 2; i++)
        av_frame_free(&hw[i]);
    av_buffer_unref(&frames);
    av_buffer_unref(&device);
    return 0;
}

int main(int argc, char **argv)
{
    AVFilterGraph *graph;
    AVFilterContext *src[2], *sink, *po;
    AVFrame *in[2], *out;
    char args[256];
    double *times, *cmd_times, *delays, init_ms, frame_ms;
    int w, h, threads, iters, ret;
    enum AVPixelFormat fmt;
    int64_t t0;

    /* BENCH_CPUFLAGS=0 measures the C kernels */
    if (getenv("BENCH_CPUFLAGS"))
        av_force_cpu_flags(strtol(getenv("BENCH_CPUFLAGS"), NULL, 0));

    if (argc == 4 && !strcmp(argv[1], "memcpy")) {
        size_t n = strtoul(argv[2], NULL, 10);
        uint8_t *a = av_malloc(n), *b = av_malloc(n);
        iters = atoi(argv[3]);
        times = av_malloc_array(iters, sizeof(*times));
        if (!a || !b || !times)
            die("memcpy buffers", AVERROR(ENOMEM));
        memset(a, 1, n);
        memset(b, 2, n);
        for (int i = 0; i < iters; i++) {
            t0 = av_gettime_relative();
            memcpy(i & 1 ? a : b, i & 1 ? b : a, n);
            times[i] = (av_gettime_relative() - t0) / 1000.0;
        }
        printf("%.4f\n", median(times, iters));
        return 0;
    }
    if (argc == 8 && !strcmp(argv[1], "switch")) {
        fmt = av_get_pix_fmt(argv[4]);
        if (fmt == AV_PIX_FMT_NONE || atoi(argv[6]) <= 0)
            die("arguments", AVERROR(EINVAL));
        return bench_switch(atoi(argv[2]), atoi(argv[3]), fmt, atoi(argv[5]),
                            atoi(argv[6]), argv[7]);
    }
    if (argc == 6 && !strcmp(argv[1], "opencl")) {
        fmt = av_get_pix_fmt(argv[4]);
        if (fmt == AV_PIX_FMT_NONE || atoi(argv[2]) <= 0 || atoi(argv[3]) <= 0 ||
            atoi(argv[5]) <= 0)
            die("arguments", AVERROR(EINVAL));
        return bench_opencl(atoi(argv[2]), atoi(argv[3]), fmt, atoi(argv[5]));
    }
    if (argc == 7 && !strcmp(argv[1], "passthrough")) {
        int pw = atoi(argv[2]), ph = atoi(argv[3]), n = atoi(argv[5]);
        fmt = av_get_pix_fmt(argv[4]);
        if (fmt == AV_PIX_FMT_NONE || pw <= 0 || ph <= 0 || n <= 0)
            die("arguments", AVERROR(EINVAL));
        /* the transitions start long after the measured frames; the second
         * inputs' frames wait for them (and are warned about) */
        av_log_set_level(AV_LOG_ERROR);
        printf("%.4f %.4f %.4f\n",
               passthrough_chain(NULL, argv[6], pw, ph, fmt, n),
               passthrough_chain("polaroverture=offset=1000:duration=1", argv[6], pw, ph, fmt, n),
               passthrough_chain("xfade=offset=1000:duration=1", argv[6], pw, ph, fmt, n));
        return 0;
    }
    if (argc != 7 && argc != 10) {
        fprintf(stderr, "usage: see the comment at the top of bench_filter.c\n");
        return 2;
    }
    w = atoi(argv[1]);
    h = atoi(argv[2]);
    fmt = av_get_pix_fmt(argv[3]);
    threads = atoi(argv[4]);
    iters = atoi(argv[5]);
    if (fmt == AV_PIX_FMT_NONE || w <= 0 || h <= 0 || iters <= 0)
        die("arguments", AVERROR(EINVAL));

    graph = avfilter_graph_alloc();
    if (!graph)
        die("graph", AVERROR(ENOMEM));
    graph->nb_threads = threads;
    snprintf(args, sizeof(args), "video_size=%dx%d:pix_fmt=%d:time_base=1/1000:pixel_aspect=1/1",
             w, h, fmt);
    for (int i = 0; i < 2; i++)
        if ((ret = avfilter_graph_create_filter(&src[i], avfilter_get_by_name("buffer"),
                                                i ? "second" : "main", args, NULL, graph)) < 0)
            die("buffer", ret);
    if ((ret = avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"),
                                            "out", NULL, NULL, graph)) < 0)
        die("buffersink", ret);
    po = avfilter_graph_alloc_filter(graph, avfilter_get_by_name("polaroverture"), "po");
    if (!po)
        die("polaroverture", AVERROR(ENOMEM));
    if ((ret = avfilter_init_str(po, argv[6])) < 0)
        die("polaroverture options", ret);
    if ((ret = avfilter_link(src[0], 0, po, 0)) < 0 ||
        (ret = avfilter_link(src[1], 0, po, 1)) < 0 ||
        (ret = avfilter_link(po, 0, sink, 0)) < 0)
        die("links", ret);
    t0 = av_gettime_relative();
    if ((ret = avfilter_graph_config(graph, NULL)) < 0)
        die("configuration", ret);
    init_ms = (av_gettime_relative() - t0) / 1000.0;

    in[0] = make_frame(w, h, fmt, 1);
    in[1] = make_frame(w, h, fmt, 2);
    out = av_frame_alloc();
    times = av_malloc_array(iters, sizeof(*times));
    cmd_times = av_malloc_array(iters, sizeof(*cmd_times));
    delays = av_malloc_array(iters, sizeof(*delays));
    if (!out || !times || !cmd_times || !delays)
        die("frames", AVERROR(ENOMEM));

    /* the first frames start the transition at pts 0 and last until the
     * measured ones, at p = 0.5 (duration 100 s, one millisecond apart) */
    push_pull(src, 2, sink, in, out, 0, 50000);
    for (int i = 0; i < iters; i++) {
        times[i] = push_pull(src, 2, sink, in, out, 50000 + 2 * i, 1);
        if (argc != 10)
            continue;
        t0 = av_gettime_relative();
        if ((ret = avfilter_graph_send_command(graph, "po", argv[7],
                                               argv[8 + (i & 1)], NULL, 0,
                                               0)) < 0)
            die("command", ret);
        cmd_times[i] = (av_gettime_relative() - t0) / 1000.0;
        delays[i] = cmd_times[i] + push_pull(src, 2, sink, in, out,
                                             50000 + 2 * i + 1, 1);
    }
    frame_ms = median(times, iters);
    printf("%.4f %.1f", frame_ms, init_ms);
    if (argc == 10) {
        for (int i = 0; i < iters; i++)
            delays[i] -= frame_ms;
        printf(" %.2f %.2f", median(cmd_times, iters), median(delays, iters));
        qsort(delays, iters, sizeof(*delays), cmp_double);
        printf(" %.2f", delays[iters - 1]);
    }
    printf("\n");

    av_frame_free(&in[0]);
    av_frame_free(&in[1]);
    av_frame_free(&out);
    av_free(times);
    av_free(cmd_times);
    av_free(delays);
    avfilter_graph_free(&graph);
    return 0;
}
