/*
 * Live timing through the libavfilter API: frames are pushed into buffer
 * sources in the order a live stream brings them, and what comes out, and
 * when, is checked; and an input that fails, whose error must reach the
 * output. Prints "ok - ..." / "not ok - ..." lines.
 * Built in FFmpeg's tree as a tool: tools/live_api.
 */

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "libavfilter/avfilter.h"
#include "libavfilter/buffersink.h"
#include "libavfilter/buffersrc.h"
#include "libavfilter/filters.h"
#include "libavfilter/polaroverture_compat.h"
#include "libavutil/dict.h"
#include "libavutil/frame.h"
#include "libavutil/mem.h"
#include "libavutil/opt.h"
#include "libavutil/version.h"

static int failures;

static void check(int ok, const char *what)
{
    printf("%s - %s\n", ok ? "ok" : "not ok", what);
    failures += !ok;
}

/* check that got is want, printing both if not */
static void check_str(const char *got, const char *want, const char *what)
{
    check(!strcmp(got, want), what);
    if (strcmp(got, want))
        printf("#   got:  %s\n#   want: %s\n", got, want);
}

/* A pass-through filter whose input, when it ends, fails: its output ends
 * with AVERROR(EIO), as a source that fails would. */
static int failing_activate(AVFilterContext *ctx)
{
    AVFilterLink *inlink = ctx->inputs[0], *outlink = ctx->outputs[0];
    AVFrame *frame;
    int64_t pts;
    int ret, status;

    FF_FILTER_FORWARD_STATUS_BACK(outlink, inlink);
    if ((ret = ff_inlink_consume_frame(inlink, &frame)) != 0)
        return ret < 0 ? ret : ff_filter_frame(outlink, frame);
    if (ff_inlink_acknowledge_status(inlink, &status, &pts)) {
        ff_outlink_set_status(outlink, AVERROR(EIO), pts);
        return 0;
    }
    FF_FILTER_FORWARD_WANTED(outlink, inlink);
    return FFERROR_NOT_READY;
}

static const AVFilterPad failing_pads[] = {
    { .name = "default", .type = AVMEDIA_TYPE_VIDEO },
};

static const PO_FILTER failing = {
    PO_PUBLIC(name) = "failing",
    .activate       = failing_activate,
    FILTER_INPUTS(failing_pads),
    FILTER_OUTPUTS(failing_pads),
};

static const AVFilterPad failing_audio_pads[] = {
    { .name = "default", .type = AVMEDIA_TYPE_AUDIO },
};

static const PO_FILTER failing_audio = {
    PO_PUBLIC(name) = "failing_audio",
    .activate       = failing_activate,
    FILTER_INPUTS(failing_audio_pads),
    FILTER_OUTPUTS(failing_audio_pads),
};

/* Allocation failures, injected: live_api.sh links with -Wl,--wrap for
 * these, so that libavfilter's calls into libavutil come here. The
 * alloc_fail_at-th call fails (0: none does). */
static int alloc_fail_at, alloc_calls;

static int alloc_fails(void)
{
    return alloc_fail_at && ++alloc_calls == alloc_fail_at;
}

void *__real_av_malloc(size_t size);
void *__real_av_mallocz(size_t size);
void *__real_av_realloc(void *ptr, size_t size);
void *__real_av_malloc_array(size_t nmemb, size_t size);
void *__real_av_realloc_array(void *ptr, size_t nmemb, size_t size);
void *__real_av_calloc(size_t nmemb, size_t size);
void *__wrap_av_malloc(size_t size);
void *__wrap_av_mallocz(size_t size);
void *__wrap_av_realloc(void *ptr, size_t size);
void *__wrap_av_malloc_array(size_t nmemb, size_t size);
void *__wrap_av_realloc_array(void *ptr, size_t nmemb, size_t size);
void *__wrap_av_calloc(size_t nmemb, size_t size);

void *__wrap_av_malloc(size_t size)
{
    return alloc_fails() ? NULL : __real_av_malloc(size);
}

void *__wrap_av_mallocz(size_t size)
{
    return alloc_fails() ? NULL : __real_av_mallocz(size);
}

void *__wrap_av_realloc(void *ptr, size_t size)
{
    return alloc_fails() ? NULL : __real_av_realloc(ptr, size);
}

void *__wrap_av_malloc_array(size_t nmemb, size_t size)
{
    return alloc_fails() ? NULL : __real_av_malloc_array(nmemb, size);
}

void *__wrap_av_realloc_array(void *ptr, size_t nmemb, size_t size)
{
    return alloc_fails() ? NULL : __real_av_realloc_array(ptr, nmemb, size);
}

void *__wrap_av_calloc(size_t nmemb, size_t size)
{
    return alloc_fails() ? NULL : __real_av_calloc(nmemb, size);
}

#if LIBAVFILTER_VERSION_MAJOR >= 11
#define PUBLIC_FILTER(f) (&(f).p)
#else
#define PUBLIC_FILTER(f) (&(f))
#endif

typedef struct Graph {
    AVFilterGraph *graph;
    AVFilterContext *src[4], *sink, *filter;
    int nb_src;
} Graph;

/* nb_src 32x32 gray sources at 25 fps into "filter=args", its first output
 * into a sink; source number fail (if not -1) through the failing filter */
static int make_graph(Graph *g, const char *filter, const char *args,
                      int nb_src, int fail)
{
    char buf[128];

    memset(g, 0, sizeof(*g));
    g->nb_src = nb_src;
    if (!(g->graph = avfilter_graph_alloc()))
        return -1;
    g->graph->nb_threads = 1;
    for (int i = 0; i < nb_src; i++) {
        snprintf(buf, sizeof(buf), "in%d", i);
        if (avfilter_graph_create_filter(&g->src[i], avfilter_get_by_name("buffer"),
                                         buf, "video_size=32x32:pix_fmt=gray:"
                                         "time_base=1/25:pixel_aspect=1/1:frame_rate=25",
                                         NULL, g->graph) < 0)
            return -1;
    }
    if (avfilter_graph_create_filter(&g->sink, avfilter_get_by_name("buffersink"),
                                     "out", NULL, NULL, g->graph) < 0 ||
        avfilter_graph_create_filter(&g->filter, avfilter_get_by_name(filter),
                                     "f", args, NULL, g->graph) < 0)
        return -1;
    for (int i = 0; i < nb_src; i++) {
        AVFilterContext *src = g->src[i];
        if (i == fail) {
            if (avfilter_graph_create_filter(&src, PUBLIC_FILTER(failing), "failing",
                                             NULL, NULL, g->graph) < 0 ||
                avfilter_link(g->src[i], 0, src, 0) < 0)
                return -1;
        }
        if (avfilter_link(src, 0, g->filter, i) < 0)
            return -1;
    }
    if (avfilter_link(g->filter, 0, g->sink, 0) < 0 ||
        avfilter_graph_config(g->graph, NULL) < 0)
        return -1;
    return 0;
}

/* add frame pts of value v to source i, with av_buffersrc_add_frame_flags()'s
 * flags */
static int add(Graph *g, int i, int64_t pts, int v, int flags)
{
    AVFrame *f = av_frame_alloc();
    int ret;

    if (!f)
        return -1;
    f->format = AV_PIX_FMT_GRAY8;
    f->width = f->height = 32;
    f->pts = pts;
#if LIBAVUTIL_VERSION_INT >= AV_VERSION_INT(58, 2, 100)
    f->duration = 1;
#else
    f->pkt_duration = 1;
#endif
    if ((ret = av_frame_get_buffer(f, 0)) >= 0) {
        for (int y = 0; y < 32; y++)
            memset(f->data[0] + y * f->linesize[0], v, 32);
        ret = av_buffersrc_add_frame_flags(g->src[i], f, flags);
    }
    av_frame_free(&f);
    return ret;
}

/* push frame pts of value v into source i: the graph runs for it */
static int push(Graph *g, int i, int64_t pts, int v)
{
    return add(g, i, pts, v, AV_BUFFERSRC_FLAG_PUSH);
}

/* the output frames there are now, the graph run for what is ready:
 * their pts into pts[], the count; their first sample into value[] and
 * whether they are writable (no other reference to their data) into
 * writable[], if not NULL */
static int drain_frames(Graph *g, int64_t *pts, int max, int *value, int *writable)
{
    AVFrame *f = av_frame_alloc();
    int n = 0;

    while (f && av_buffersink_get_frame(g->sink, f) >= 0) {
        if (n < max) {
            pts[n] = f->pts;
            if (value)
                value[n] = f->data[0][0];
            if (writable)
                writable[n] = av_frame_is_writable(f);
        }
        n++;
        av_frame_unref(f);
    }
    av_frame_free(&f);
    return n;
}

static int drain(Graph *g, int64_t *pts, int max, int *value)
{
    return drain_frames(g, pts, max, value, NULL);
}

static void free_graph(Graph *g)
{
    avfilter_graph_free(&g->graph);
}

/* polaroverture before its transition: align=start passes each main frame
 * on writable (an in-place filter after it needs no copy) once the next
 * one shows it is not the last; the last is held, for a main input that
 * ends early. align=pts, live, passes each at once and holds it. */
static void polaroverture_writable(void)
{
    Graph g;
    int64_t pts[64];
    int writable[64], n, ok = 1;

    if (make_graph(&g, "polaroverture", "offset=10:duration=0.4", 2, -1) < 0) {
        check(0, "polaroverture writable: graph");
        return;
    }
    for (int i = 0; i < 5; i++) {
        push(&g, 1, i, 200);
        push(&g, 0, i, 10);
        n = drain_frames(&g, pts, 64, NULL, writable);
        ok &= i ? n == 1 && pts[0] == i - 1 && writable[0] : n == 0;
    }
    check(ok, "align=start: main frames 0..3 go out writable as the next one comes");
    av_buffersrc_close(g.src[0], 5, 0);
    n = drain_frames(&g, pts, 64, NULL, writable);
    check(n >= 2 && pts[0] == 4 && !writable[0] && pts[1] == 5,
          "align=start: the last main frame, held, goes out at the main input's end, then the transition from it");
    free_graph(&g);

    if (make_graph(&g, "polaroverture", "offset=10:duration=0.4:align=pts", 2, -1) < 0) {
        check(0, "polaroverture writable: graph");
        return;
    }
    ok = 1;
    for (int i = 0; i < 5; i++) {
        push(&g, 1, i, 200);
        push(&g, 0, i, 10);
        n = drain_frames(&g, pts, 64, NULL, writable);
        ok &= n == 1 && pts[0] == i && !writable[0];
    }
    check(ok, "align=pts: each main frame goes out at once, held");
    free_graph(&g);
}

/* polaroverture, align=pts: a main frame does not wait for a late second
 * frame longer than until the next main frame */
static void polaroverture_late_second(void)
{
    Graph g;
    int64_t pts[16];
    int n;

    if (make_graph(&g, "polaroverture", "duration=0.4:align=pts:transition=fade", 2, -1) < 0) {
        check(0, "polaroverture: graph");
        return;
    }
    push(&g, 1, 0, 200);
    push(&g, 0, 0, 10);
    n = drain(&g, pts, 16, NULL);
    check(n == 1 && pts[0] == 0, "align=pts: main frame 0 pairs with second frame 0 at once");
    /* the second input is late: main frames 1 and 2 come first */
    push(&g, 0, 1, 10);
    n = drain(&g, pts, 16, NULL);
    check(n == 0, "align=pts: main frame 1 waits while no later main frame has come");
    push(&g, 0, 2, 10);
    n = drain(&g, pts, 16, NULL);
    check(n == 1 && pts[0] == 1, "align=pts: main frame 1 goes once main frame 2 has come, with the newest second frame");
    push(&g, 1, 1, 200);
    push(&g, 1, 2, 200);
    n = drain(&g, pts, 16, NULL);
    check(n == 1 && pts[0] == 2, "align=pts: main frame 2 goes as its second frame comes");
    free_graph(&g);
}

/* polarswitch: the shown input's frames go out as they come, whatever
 * the others do; the others are dropped, the newest kept */
static void polarswitch_live(void)
{
    Graph g;
    int64_t pts[64];
    int value[64], n, ok;
    char res[256] = "";

    /* (timeout=0: input 0, silent while the others send 200 frames, is
     * not lost; polarswitch_loss() tests that) */
    if (make_graph(&g, "polarswitch", "inputs=3:duration=0.2:transition=fade:timeout=0", 3, -1) < 0) {
        check(0, "polarswitch: graph");
        return;
    }
    ok = 1;
    for (int k = 0; k < 20; k++) {
        push(&g, 0, k, 10);
        n = drain(&g, pts, 64, value);
        ok &= n == 1 && pts[0] == k && value[0] == 10;
    }
    check(ok, "polarswitch: 20 frames of the shown input, each out as it came, inputs 1 and 2 silent");
    for (int k = 0; k < 200; k++) {
        push(&g, 1, k, 100);
        push(&g, 2, k, 250);
    }
    n = drain(&g, pts, 64, value);
    check(n == 0, "polarswitch: 200 frames of inputs not shown give no output");
    /* a switch: from the next frame of input 0, paired with input 1's
     * newest (its frame 199 is far ahead: rebased onto input 0's clock) */
    check(avfilter_graph_send_command(g.graph, "f", "switch", "1", res, sizeof(res), 0) >= 0,
          "polarswitch: switch 1 taken");
    check(avfilter_graph_send_command(g.graph, "f", "switch", "2", res, sizeof(res), 0) < 0 &&
          strstr(res, "a transition from input 0 to 1 starts at the next frame"),
          "polarswitch: a second switch before it started is refused, saying why");
    check(avfilter_graph_send_command(g.graph, "f", "cut", "0", res, sizeof(res), 0) < 0 &&
          strstr(res, "input 0 is already shown"),
          "polarswitch: a cut to the shown input is refused, saying why");
    check(avfilter_graph_send_command(g.graph, "f", "switch", "7", res, sizeof(res), 0) < 0 &&
          strstr(res, "expected an input from 0 to 2"),
          "polarswitch: switch 7 of 3 inputs is refused, naming the inputs");
    push(&g, 0, 20, 10);
    n = drain(&g, pts, 64, value);
    check(n == 1 && pts[0] == 20 && value[0] == 10,
          "polarswitch: the transition's first frame (p = 0) at once, with input 1's newest frame");
    push(&g, 0, 21, 10);
    n = drain(&g, pts, 64, value);
    check(n == 0, "polarswitch: the next outgoing frame waits for input 1 while no later one has come");
    push(&g, 0, 22, 10);
    n = drain(&g, pts, 64, value);
    check(n == 1 && pts[0] == 21 && value[0] > 10 && value[0] < 100,
          "polarswitch: it goes once the next outgoing frame has come, a mix with input 1's newest frame");
    check(avfilter_graph_send_command(g.graph, "f", "switch", "2", res, sizeof(res), 0) < 0 &&
          strstr(res, "a transition from input 0 to 1 runs until 1.000 s"),
          "polarswitch: a switch during a transition is refused, naming when it ends");
    /* a cut ends it: input 2's newest frame at once, then its frames */
    check(avfilter_graph_send_command(g.graph, "f", "cut", "2", res, sizeof(res), 0) >= 0,
          "polarswitch: a cut during the transition is taken");
    n = drain(&g, pts, 64, value);
    check(n == 1 && pts[0] == 22 && value[0] == 250,
          "polarswitch: after the cut, input 2's newest frame, its timestamp following on");
    ok = 1;
    for (int k = 0; k < 10; k++) {
        push(&g, 2, 200 + k, 250);
        n = drain(&g, pts, 64, value);
        ok &= n == 1 && pts[0] == 23 + k && value[0] == 250;
    }
    check(ok, "polarswitch: input 2 shown, its frames out as they come, continuing the timestamps");
    /* input 1 ends; a switch to it is refused */
    av_buffersrc_close(g.src[1], 300, AV_BUFFERSRC_FLAG_PUSH);
    push(&g, 2, 210, 250);
    drain(&g, pts, 64, value);
    check(avfilter_graph_send_command(g.graph, "f", "switch", "1", res, sizeof(res), 0) < 0 &&
          strstr(res, "input 1 has ended"),
          "polarswitch: a switch to an input that ended is refused, saying so");
    free_graph(&g);
}

/* Run fn in a child process: a crash fails its checks, not the program. */
static void isolated(void (*fn)(void), const char *what)
{
    char line[160];
    pid_t pid;
    int status;

    fflush(stdout);
    if ((pid = fork()) < 0) {
        check(0, what);
        return;
    }
    if (!pid) {
        fn();
        fflush(stdout);
        _exit(failures ? 1 : 0);
    }
    if (waitpid(pid, &status, 0) != pid || WIFSIGNALED(status)) {
        snprintf(line, sizeof(line), "%s: ends by itself (got signal %d)", what,
                 WIFSIGNALED(status) ? WTERMSIG(status) : -1);
        check(0, line);
    } else if (WEXITSTATUS(status)) {
        failures++;
    }
}

/* A cut queued by time (as ffmpeg's "C" key and sendcmd queue them) runs
 * inside ff_inlink_consume_frame(): here while the outgoing frame of a
 * switch is being paired with the incoming input's */
static void polarswitch_queued_cut_pairing(void)
{
    Graph g;
    int64_t pts[16];
    int value[16], n, ok = 1;
    char res[256] = "";

    if (make_graph(&g, "polarswitch", "duration=0.4:transition=fade", 2, -1) < 0) {
        check(0, "polarswitch queued cut: graph");
        return;
    }
    push(&g, 1, 0, 200);
    push(&g, 0, 0, 10);
    ok &= drain(&g, pts, 16, value) == 1;
    ok &= avfilter_graph_send_command(g.graph, "f", "switch", "1", res, sizeof(res), 0) >= 0;
    push(&g, 0, 1, 10);
    push(&g, 0, 2, 10);
    n = drain(&g, pts, 16, value);
    ok &= n >= 1 && pts[n - 1] == 1;
    /* outgoing frame 2 waits for input 1's frame 2, whose arrival runs the cut */
    ok &= avfilter_graph_queue_command(g.graph, "f", "cut", "1", 0, 0.07) >= 0;
    push(&g, 1, 2, 200);
    n = drain(&g, pts, 16, value);
    ok &= n == 1 && pts[0] == 2 && value[0] > 10 && value[0] < 200;
    push(&g, 1, 3, 200);
    push(&g, 0, 3, 10);
    push(&g, 1, 4, 200);
    n = drain(&g, pts, 16, value);
    ok &= n == 2 && pts[0] == 3 && value[0] == 200 && pts[1] == 4 && value[1] == 200;
    check(ok, "polarswitch: a cut queued to run while a switch pairs its frame: that frame "
          "is the transition's, then input 1 is shown");
    free_graph(&g);
}

/* A cut queued to run while input 2 has a queued frame and none taken yet */
static void polarswitch_queued_cut_first_frame(void)
{
    Graph g;
    int64_t pts[16];
    int value[16], n, ok = 1;

    if (make_graph(&g, "polarswitch", "inputs=3:duration=0.4", 3, -1) < 0) {
        check(0, "polarswitch queued cut: graph");
        return;
    }
    push(&g, 0, 0, 10);
    ok &= drain(&g, pts, 16, value) == 1;
    ok &= avfilter_graph_queue_command(g.graph, "f", "cut", "2", 0, 0.03) >= 0;
    /* queued without running the graph: input 0's frame is taken first */
    ok &= add(&g, 2, 1, 250, 0) >= 0 && add(&g, 0, 1, 10, 0) >= 0;
    n = drain(&g, pts, 16, value);
    ok &= n == 1 && pts[0] == 1 && value[0] == 10;
    push(&g, 2, 2, 250);
    push(&g, 0, 2, 10);
    n = drain(&g, pts, 16, value);
    ok &= n == 1 && pts[0] == 2 && value[0] == 250;
    check(ok, "polarswitch: a cut queued to run while the input it goes to has only a queued "
          "frame: the frame in hand goes out, then that input is shown");
    free_graph(&g);
}

/* A frame that cannot be shown, on an input that is not: that input's frame
 * is dropped, a switch to it refused with the reason, and the show goes on
 * (it ended the mix with EINVAL) */
static void polarswitch_bad_frame_off_air(void)
{
    Graph g;
    int64_t pts[16];
    int value[16], ok = 1;
    char res[256] = "";
    AVFrame *f = av_frame_alloc();

    if (!f || make_graph(&g, "polarswitch", "inputs=3:duration=0.2", 3, -1) < 0) {
        check(0, "polarswitch bad frame: graph");
        av_frame_free(&f);
        return;
    }
    push(&g, 1, 0, 100);
    push(&g, 2, 0, 250);
    push(&g, 0, 0, 10);
    ok &= drain(&g, pts, 16, value) == 1;
    /* input 1: a frame without timestamp; input 2: one of another size */
    push(&g, 1, AV_NOPTS_VALUE, 100);
    f->format = AV_PIX_FMT_GRAY8;
    f->width = 64;
    f->height = 32;
    f->pts = 1;
    ok &= av_frame_get_buffer(f, 0) >= 0 &&
          av_buffersrc_add_frame_flags(g.src[2], f, AV_BUFFERSRC_FLAG_PUSH) >= 0;
    for (int k = 1; k < 4; k++) {
        push(&g, 0, k, 10);
        ok &= drain(&g, pts, 16, value) == 1 && pts[0] == k && value[0] == 10;
    }
    check(ok, "polarswitch: a frame without timestamp on input 1 and one of another size on "
          "input 2, neither shown: input 0 goes on");
    check(avfilter_graph_send_command(g.graph, "f", "switch", "1", res, sizeof(res), 0) < 0 &&
          !strcmp(res, "input 1 has a frame without timestamp"),
          "polarswitch: a switch to input 1 is refused, with the reason");
    check(avfilter_graph_send_command(g.graph, "f", "cut", "2", res, sizeof(res), 0) < 0 &&
          !strcmp(res, "input 2 changed size from 32x32 to 64x32 mid-stream; insert a scale "
                  "filter to keep it constant"),
          "polarswitch: a cut to input 2 is refused, with the reason");
    /* input 1 sends a frame that can be shown: it can be switched to */
    push(&g, 1, 4, 100);
    push(&g, 0, 4, 10);
    drain(&g, pts, 16, value);
    check(avfilter_graph_send_command(g.graph, "f", "cut", "1", res, sizeof(res), 0) >= 0,
          "polarswitch: once input 1 sends a frame that can be shown, a cut to it is taken");
    push(&g, 1, 5, 100);
    check(drain(&g, pts, 16, value) >= 1 && value[0] == 100,
          "polarswitch: input 1 is shown after the cut");
    av_frame_free(&f);
    free_graph(&g);
}

/* Shape commands (and polarswitch's takes) queued at every frame of a run
 * with a transition, each running inside a step: every frame comes out,
 * once, in order */
static void queued_commands_each_frame(const char *filter, const char *args)
{
    static const char *const shape[][2] = {
        { "curve", "rose3" }, { "softness", "0.3" }, { "x0", "5" }, { "spin", "1" },
        { "curve", "circle" }, { "invert", "1" }, { "reach", "0.5" }, { "easing", "in" },
    };
    static const char *const takes[][2] = {
        { "switch", "1" }, { "cut", "0" }, { "switch", "1" }, { "cut", "0" },
    };
    const int polarswitch = !strcmp(filter, "polarswitch");
    AVFrame *frame = av_frame_alloc();
    char what[160];
    int64_t last = -1;
    int n = 0, ok = !!frame;
    Graph g;

    if (!frame || make_graph(&g, filter, args, 2, -1) < 0) {
        check(0, "queued commands: graph");
        av_frame_free(&frame);
        return;
    }
    for (int k = 1; k < 12; k++) {
        ok &= avfilter_graph_queue_command(g.graph, "f", shape[k % 8][0], shape[k % 8][1],
                                           0, k * 0.04) >= 0;
        if (polarswitch && k % 3 == 1)
            ok &= avfilter_graph_queue_command(g.graph, "f", takes[k / 3][0], takes[k / 3][1],
                                               0, k * 0.04 + 0.01) >= 0;
    }
    /* the second input's frame first (its arrival runs the commands while
     * the main one waits for it), then the main one */
    for (int k = 0; k < 12; k++) {
        push(&g, 1, k, 200);
        push(&g, 0, k, 10);
    }
    av_buffersrc_close(g.src[0], 12, AV_BUFFERSRC_FLAG_PUSH);
    av_buffersrc_close(g.src[1], 12, AV_BUFFERSRC_FLAG_PUSH);
    while (ok && av_buffersink_get_frame(g.sink, frame) >= 0) {
        ok &= frame->pts > last;
        last = frame->pts;
        n++;
        av_frame_unref(frame);
    }
    snprintf(what, sizeof(what), "%s=%s: commands queued at each frame: 12 frames in "
             "order (got %d)", filter, args, n);
    check(ok && n == 12, what);
    av_frame_free(&frame);
    free_graph(&g);
}

static void queued_polarswitch(void)
{
    queued_commands_each_frame("polarswitch", "duration=0.12");
}

static void queued_polaroverture(void)
{
    queued_commands_each_frame("polaroverture", "offset=0.1:duration=0.2:align=pts");
}

/* The status reply with each "age" number replaced by A (it is wall-clock
 * time) */
static void status_masked(Graph *g, char *out, int size)
{
    char res[1024] = "", *o = out;

    if (avfilter_graph_send_command(g->graph, "f", "status", NULL, res, sizeof(res), 0) < 0) {
        snprintf(out, size, "(refused: %s)", res);
        return;
    }
    for (const char *r = res; *r && o - out < size - 2; ) {
        if (!strncmp(r, "\"age\":", 6) && r[6] != 'n') {
            o += snprintf(o, size - (o - out), "\"age\":A");
            for (r += 6; (*r >= '0' && *r <= '9') || *r == '.'; r++)
                ;
        } else {
            *o++ = *r++;
        }
    }
    *o = 0;
}

/* the tally of a frame: program, preview, transition, progress */
static void tally_of(const AVFrame *f, char *out, int size)
{
    const char *key[] = { "program", "preview", "transition", "progress" };
    int len = 0;

    out[0] = 0;
    for (int i = 0; i < 4; i++) {
        char name[64];
        const AVDictionaryEntry *e;
        snprintf(name, sizeof(name), "lavfi.polarswitch.%s", key[i]);
        e = av_dict_get(f->metadata, name, NULL, 0);
        len += snprintf(out + len, size - len, "%s%s", i ? " " : "", e ? e->value : "-");
    }
}

/* The operator's side: preview, takes without an input, the status reply,
 * and the tally each frame carries */
static void polarswitch_operator(void)
{
    Graph g;
    char got[1024], tally[8][96], res[256] = "";
    AVFrame *f = av_frame_alloc();
    int n = 0, ok;

    if (!f || make_graph(&g, "polarswitch", "inputs=3:duration=0.08:transition=fade", 3, -1) < 0) {
        check(0, "polarswitch operator: graph");
        av_frame_free(&f);
        return;
    }
    status_masked(&g, got, sizeof(got));
    check_str(got, "{\"program\":0,\"preview\":1,\"transition\":null,\"inputs\":["
              "{\"alive\":false,\"age\":null,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false},"
              "{\"alive\":false,\"age\":null,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false},"
              "{\"alive\":false,\"age\":null,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false}]}",
              "polarswitch status before any frame: programme 0, preview 1, nothing alive");
    push(&g, 1, 0, 100);
    push(&g, 2, 0, 250);
    push(&g, 0, 0, 10);
    ok = avfilter_graph_send_command(g.graph, "f", "preview", "2", res, sizeof(res), 0) >= 0 &&
         avfilter_graph_send_command(g.graph, "f", "preview", "3", res, sizeof(res), 0) < 0 &&
         !strcmp(res, "expected an input from 0 to 2");
    check(ok, "polarswitch: preview 2 taken, preview 3 of 3 inputs refused, naming the inputs");
    /* a switch without an input goes to the preview, which becomes 0 */
    check(avfilter_graph_send_command(g.graph, "f", "switch", NULL, res, sizeof(res), 0) >= 0,
          "polarswitch: switch without an input taken");
    status_masked(&g, got, sizeof(got));
    check_str(got, "{\"program\":0,\"preview\":0,\"transition\":{\"from\":0,\"to\":2,\"p\":0.000,"
              "\"start\":null,\"end\":null},\"inputs\":["
              "{\"alive\":true,\"age\":A,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false},"
              "{\"alive\":true,\"age\":A,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false},"
              "{\"alive\":true,\"age\":A,\"ended\":false,\"width\":32,\"height\":32,\"rate\":25.000,\"audio\":false}]}",
              "polarswitch status after switch: a transition from 0 to the preview 2 at the next frame, "
              "0 the preview now, every input alive");
    for (int k = 1; k < 5; k++) {
        push(&g, 2, k, 250);
        push(&g, 0, k, 10);
        if (k == 2) {
            status_masked(&g, got, sizeof(got));
            check(strstr(got, "\"transition\":{\"from\":0,\"to\":2,\"p\":0.500,\"start\":0.040,"
                          "\"end\":0.120}") != NULL,
                  "polarswitch status during the transition: its progress, start and end");
        }
    }
    while (n < 8 && av_buffersink_get_frame(g.sink, f) >= 0) {
        tally_of(f, tally[n++], sizeof(tally[0]));
        av_frame_unref(f);
    }
    snprintf(got, sizeof(got), "%d: %s | %s | %s | %s | %s", n, tally[0], n > 1 ? tally[1] : "",
             n > 2 ? tally[2] : "", n > 3 ? tally[3] : "", n > 4 ? tally[4] : "");
    check_str(got, "5: 0 1 none 0.000000 | 0 0 0>2 0.000000 | 0 0 0>2 0.500000 | 2 0 none 0.000000 | "
              "2 0 none 0.000000", "polarswitch: each frame's tally (program, preview, transition, progress)");
    /* a cut without an input: to the preview (0); 2 becomes the preview */
    check(avfilter_graph_send_command(g.graph, "f", "cut", "", res, sizeof(res), 0) >= 0,
          "polarswitch: cut without an input taken");
    push(&g, 0, 5, 10);
    n = 0;
    while (av_buffersink_get_frame(g.sink, f) >= 0) {
        tally_of(f, tally[0], sizeof(tally[0]));
        n++;
        av_frame_unref(f);
    }
    check_str(tally[0], "0 2 none 0.000000", "polarswitch: after the cut to the preview, 0 on air, 2 the preview");
    av_frame_free(&f);
    free_graph(&g);
}

/* "N: pts/who ..." of n frames, who the input their value names (10: 0,
 * 100: 1, 250: 2, else a mix) */
static void frames_of(char *out, int size, const int64_t *pts, const int *value, int n)
{
    int len = snprintf(out, size, "%d:", n);

    for (int i = 0; i < n && len < size; i++)
        len += snprintf(out + len, size - len, " %d/%s", (int)pts[i],
                        value[i] == 10 ? "0" : value[i] == 100 ? "1" : value[i] == 250 ? "2" : "mix");
}

/* Loss (SPEC 7.1): the shown input sends nothing while the others go on
 * for more than timeout: its last frame is held, paced by them; with a
 * fallback, a transition goes there; with autoreturn, back once the lost
 * input has sent frames for the timeout again. A take to a lost input is
 * refused with the reason. */
static void polarswitch_loss(void)
{
    Graph g;
    int64_t pts[64];
    int value[64], n, ok = 1;
    char res[256] = "", got[512];

    /* timeout 0.2 s: 5 frames; transitions of 2 frames */
    if (make_graph(&g, "polarswitch", "inputs=3:timeout=0.2:fallback=2:autoreturn=1:"
                   "duration=0.08:transition=fade", 3, -1) < 0) {
        check(0, "polarswitch loss: graph");
        return;
    }
    for (int k = 0; k < 4; k++) {
        push(&g, 1, k, 100);
        push(&g, 2, k, 250);
        push(&g, 0, k, 10);
    }
    ok &= drain(&g, pts, 64, value) == 4;
    /* input 0 stops after its frame 3; 1 and 2 go on, and so does real
     * time: lost once they have sent more than 5 frames (0.2 s), at 9 */
    n = 0;
    for (int k = 4; k < 16; k++) {
        if (k == 9)
            usleep(250000);
        push(&g, 1, k, 100);
        push(&g, 2, k, 250);
        n += drain(&g, pts + n, 64 - n, value + n);
    }
    frames_of(got, sizeof(got), pts, value, n);
    check_str(got, "8: 8/0 9/mix 10/2 11/2 12/2 13/2 14/2 15/2",
              "polarswitch: input 0 lost at input 1's frame 9: a transition from its last frame "
              "to the fallback (2), from 2's newest frame (8) on, then 2");
    check(avfilter_graph_send_command(g.graph, "f", "cut", "0", res, sizeof(res), 0) < 0 &&
          !strcmp(res, "input 0 is lost: no frame while input 1 sent 0.480 s of them"),
          "polarswitch: a cut to the lost input is refused, with the reason");
    if (strcmp(res, "input 0 is lost: no frame while input 1 sent 0.480 s of them"))
        printf("#   got: %s\n", res);
    /* input 0 comes back: after 5 of its frames (the timeout), back to it */
    n = 0;
    for (int k = 16; k < 28; k++) {
        push(&g, 0, k, 10);
        push(&g, 1, k, 100);
        push(&g, 2, k, 250);
        n += drain(&g, pts + n, 64 - n, value + n);
    }
    frames_of(got, sizeof(got), pts, value, n);
    check_str(got, "12: 16/2 17/2 18/2 19/2 20/2 21/2 22/mix 23/0 24/0 25/0 26/0 27/0",
              "polarswitch: autoreturn: input 0 back for the timeout, a transition back to it");
    free_graph(&g);

    /* without a fallback: the last frame held, then the input itself again */
    if (make_graph(&g, "polarswitch", "timeout=0.2", 2, -1) < 0) {
        check(0, "polarswitch loss: graph");
        return;
    }
    for (int k = 0; k < 4; k++) {
        push(&g, 1, k, 100);
        push(&g, 0, k, 10);
    }
    ok &= drain(&g, pts, 64, value) == 4;
    n = 0;
    for (int k = 4; k < 12; k++) {
        if (k == 9)
            usleep(250000);
        push(&g, 1, k, 100);
        n += drain(&g, pts + n, 64 - n, value + n);
    }
    push(&g, 0, 12, 10);
    push(&g, 1, 12, 100);
    push(&g, 0, 13, 10);
    n += drain(&g, pts + n, 64 - n, value + n);
    frames_of(got, sizeof(got), pts, value, n);
    check_str(got, "5: 9/0 10/0 11/0 12/0 13/0",
              "polarswitch: without a fallback, input 0's last frame held from 9, then its own frames");
    check(ok, "polarswitch loss: the frames before the loss");
    free_graph(&g);
}

/* The input numbered fail ends in an error: the output ends with it, after
 * every frame (as xfade forwards an input's status) */
static void input_error(const char *filter, const char *args, int fail)
{
    char what[160];
    AVFrame *frame;
    Graph g;
    int ret, n = 0;

    if (make_graph(&g, filter, args, 2, fail) < 0) {
        check(0, "input error: the graph is made");
        free_graph(&g);
        return;
    }
    for (int k = 0; k < 10; k++) {
        push(&g, 0, k, 10);
        push(&g, 1, k, 240);
    }
    av_buffersrc_close(g.src[0], 10, AV_BUFFERSRC_FLAG_PUSH);
    av_buffersrc_close(g.src[1], 10, AV_BUFFERSRC_FLAG_PUSH);
    if (!(frame = av_frame_alloc()))
        return;
    while ((ret = av_buffersink_get_frame(g.sink, frame)) >= 0) {
        n++;
        av_frame_unref(frame);
    }
    av_frame_free(&frame);
    snprintf(what, sizeof(what), "%s=%s: input %d fails with EIO: %d frames, then "
             "the output ends with it (got %s)", filter, args, fail, n, av_err2str(ret));
    check(ret == AVERROR(EIO) && n > 0, what);
    free_graph(&g);
}

/* The first frame or status of a sink, the frames before it counted. */
static int drain_to_status(AVFilterContext *sink, int *n)
{
    AVFrame *frame = av_frame_alloc();
    int ret;

    if (!frame)
        return AVERROR(ENOMEM);
    while ((ret = av_buffersink_get_frame(sink, frame)) >= 0) {
        ++*n;
        av_frame_unref(frame);
    }
    av_frame_free(&frame);
    return ret;
}

/* An unconfigured polarswitch audio=1 graph of two inputs (pads v0 a0 v1
 * a1, 32x32 gray at 25 fps, mono at 8 kHz) into two sinks; pad fail (if
 * not -1) through the failing filter of its type. NULL if it cannot be
 * made. */
static AVFilterGraph *audio_switch_graph(AVFilterContext **src, AVFilterContext **sink, int fail)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *f = NULL, *failed = NULL;
    char name[16];
    int ok = !!graph;

    for (int i = 0; ok && i < 4; i++) {
        snprintf(name, sizeof(name), "%s%d", i & 1 ? "a" : "v", i / 2);
        ok = avfilter_graph_create_filter(&src[i], avfilter_get_by_name(i & 1 ? "abuffer" : "buffer"),
                                          name, i & 1 ? "sample_fmt=fltp:sample_rate=8000:"
                                          "channel_layout=mono:time_base=1/8000" :
                                          "video_size=32x32:pix_fmt=gray:time_base=1/25:"
                                          "pixel_aspect=1/1:frame_rate=25", NULL, graph) >= 0;
    }
    ok = ok && avfilter_graph_create_filter(&f, avfilter_get_by_name("polarswitch"), "f",
                                            "audio=1:duration=0.2", NULL, graph) >= 0 &&
         avfilter_graph_create_filter(&sink[0], avfilter_get_by_name("buffersink"), "v",
                                      NULL, NULL, graph) >= 0 &&
         avfilter_graph_create_filter(&sink[1], avfilter_get_by_name("abuffersink"), "a",
                                      NULL, NULL, graph) >= 0;
    if (ok && fail >= 0)
        ok = avfilter_graph_create_filter(&failed, fail & 1 ? PUBLIC_FILTER(failing_audio) :
                                          PUBLIC_FILTER(failing), "failing", NULL, NULL, graph) >= 0;
    for (int i = 0; ok && i < 4; i++)
        ok = i == fail ? avfilter_link(src[i], 0, failed, 0) >= 0 &&
                         avfilter_link(failed, 0, f, i) >= 0
                       : avfilter_link(src[i], 0, f, i) >= 0;
    ok = ok && avfilter_link(f, 0, sink[0], 0) >= 0 && avfilter_link(f, 1, sink[1], 0) >= 0;
    if (!ok)
        avfilter_graph_free(&graph);
    return graph;
}

/* The configuration of a polarswitch audio=1 graph with each of its
 * allocations failing in turn: it fails with ENOMEM, and the graph freed
 * leaves no memory behind (malloc's bytes in use as before). */
static void polarswitch_config_failures(void)
{
    AVFilterContext *src[4], *sink[2];
    AVFilterGraph *graph = audio_switch_graph(src, sink, -1);
    char what[160];
    int ok = graph && avfilter_graph_config(graph, NULL) >= 0, n, ret = 0, leaks = 0;

    avfilter_graph_free(&graph);
    for (n = 1; ok && n < 2000; n++) {
        size_t before = mallinfo2().uordblks;

        if (!(graph = audio_switch_graph(src, sink, -1))) {
            ok = 0;
            break;
        }
        alloc_calls = 0;
        alloc_fail_at = n;
        ret = avfilter_graph_config(graph, NULL);
        alloc_fail_at = 0;
        avfilter_graph_free(&graph);
        if (ret >= 0)
            break;
        ok &= ret == AVERROR(ENOMEM);
        if (mallinfo2().uordblks != before && leaks++ < 5)
            printf("# allocation %d failing: %zu bytes left\n", n,
                   mallinfo2().uordblks - before);
    }
    snprintf(what, sizeof(what), "polarswitch audio=1: each of the %d allocations of its "
             "configuration failing in turn: ENOMEM, nothing left (%d leaked)", n - 1, leaks);
    check(ok && ret >= 0 && n > 1 && !leaks, what);
}

/* polarswitch with audio: video input 0 (fail_audio 0) or audio input 1
 * (fail_audio 1) fails at its end; the audio output ends with the error
 * too, as the video output does for a video input */
static void polarswitch_audio_error(int fail_audio)
{
    AVFilterContext *src[4] = { NULL }, *sink[2] = { NULL };
    const int fail = fail_audio ? 3 : 0;    /* pads v0 a0 v1 a1 */
    AVFilterGraph *graph = audio_switch_graph(src, sink, fail);
    char what[160];
    int ok = !!graph, nv = 0, na = 0, vret, aret;

    ok = ok && avfilter_graph_config(graph, NULL) >= 0;
    /* 10 frames of each input, then the end */
    for (int k = 0; ok && k < 10; k++) {
        for (int i = 0; ok && i < 4; i++) {
            AVFrame *frame = av_frame_alloc();
            if (!(ok = !!frame))
                break;
            if (i & 1) {
                frame->format = AV_SAMPLE_FMT_FLTP;
                frame->sample_rate = 8000;
                frame->nb_samples = 320;
                frame->pts = k * 320;
                ok = av_channel_layout_copy(&frame->ch_layout,
                                            &(AVChannelLayout)AV_CHANNEL_LAYOUT_MONO) >= 0;
            } else {
                frame->format = AV_PIX_FMT_GRAY8;
                frame->width = frame->height = 32;
                frame->pts = k;
            }
            ok = ok && av_frame_get_buffer(frame, 0) >= 0;
            if (ok) {
                memset(frame->data[0], 0, i & 1 ? 320 * sizeof(float) : frame->linesize[0] * 32);
                ok = av_buffersrc_add_frame_flags(src[i], frame, AV_BUFFERSRC_FLAG_PUSH) >= 0;
            }
            av_frame_free(&frame);
        }
    }
    /* the audio first: an error after the output's end reports nothing */
    for (int i = 3; ok && i >= 0; i--)
        ok = av_buffersrc_close(src[i], i & 1 ? 3200 : 10, AV_BUFFERSRC_FLAG_PUSH) >= 0;
    check(ok, "polarswitch audio=1: the graph with a failing input is made and fed");
    if (ok) {
        vret = drain_to_status(sink[0], &nv);
        aret = drain_to_status(sink[1], &na);
        snprintf(what, sizeof(what), "polarswitch audio=1: %s input %d fails with EIO: "
                 "the video ends with %s after %d frames, the audio with %s after %d",
                 fail_audio ? "audio" : "video", fail / 2, fail_audio ? "EOF" : "EIO", nv,
                 av_err2str(aret), na);
        check(vret == (fail_audio ? AVERROR_EOF : AVERROR(EIO)) && nv == 10 &&
              aret == AVERROR(EIO) && na > 0, what);
    }
    avfilter_graph_free(&graph);
}

int main(int argc, char **argv)
{
    /* LIVE_API_LOG=32: the filters' messages too, to debug */
    av_log_set_level(getenv("LIVE_API_LOG") ? atoi(getenv("LIVE_API_LOG")) : AV_LOG_QUIET);
    /* one test alone, by its name (to run it under a debugger) */
    if (argc > 1 && !strcmp(argv[1], "polarswitch_config_failures")) {
        polarswitch_config_failures();
        return failures ? 1 : 0;
    }
    if (argc > 1 && !strcmp(argv[1], "polarswitch_loss")) {
        polarswitch_loss();
        return failures ? 1 : 0;
    }
    polaroverture_late_second();
    polaroverture_writable();
    polarswitch_live();
    isolated(polarswitch_queued_cut_pairing, "polarswitch: a queued cut while a switch pairs");
    isolated(polarswitch_queued_cut_first_frame, "polarswitch: a queued cut to a first frame");
    isolated(polarswitch_bad_frame_off_air, "polarswitch: a bad frame off air");
    isolated(queued_polarswitch, "polarswitch: commands queued at each frame");
    isolated(queued_polaroverture, "polaroverture: commands queued at each frame");
    isolated(polarswitch_operator, "polarswitch: the operator's commands and tally");
    isolated(polarswitch_loss, "polarswitch: an input lost");
    /* the transition from 0.2 s to 0.36 s, then the second fails at its end */
    input_error("polaroverture", "offset=0.2:duration=0.16", 1);
    /* the main input fails during the transition (its last frame is held) */
    input_error("polaroverture", "offset=0.2:duration=1", 0);
    /* the main input ends before the transition, the second fails */
    input_error("polaroverture", "offset=1:duration=0.2", 1);
    input_error("polarswitch", "duration=0.2", 0);
    polarswitch_audio_error(0);
    polarswitch_audio_error(1);
    polarswitch_config_failures();
    return failures ? 1 : 0;
}
