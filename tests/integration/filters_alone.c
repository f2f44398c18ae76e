/*
 * polarmask and polarswitch in a libavfilter without polaroverture (make
 * check-alone): that it links is the first check; then each runs. Prints
 * "ok - ..." / "not ok - ..." lines and "N passed, N failed".
 */

#include <stdio.h>

#include "libavfilter/avfilter.h"
#include "libavfilter/buffersink.h"
#include "libavfilter/buffersrc.h"
#include "libavutil/frame.h"

static int passed, failed;

static void check(int ok, const char *what)
{
    printf("%s - %s\n", ok ? "ok" : "not ok", what);
    if (ok)
        passed++;
    else
        failed++;
}

/* the first frame of "polarmask=s=64x48": the map's centre switches first */
static void polarmask_alone(void)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *src = NULL, *sink = NULL;
    AVFrame *frame = av_frame_alloc();
    int ok = graph && frame &&
             avfilter_graph_create_filter(&src, avfilter_get_by_name("polarmask"), "mask",
                                          "s=64x48", NULL, graph) >= 0 &&
             avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"), "out",
                                          NULL, NULL, graph) >= 0 &&
             avfilter_link(src, 0, sink, 0) >= 0 &&
             avfilter_graph_config(graph, NULL) >= 0 &&
             av_buffersink_get_frame(sink, frame) >= 0;
    const uint16_t *row = ok ? (const uint16_t *)(frame->data[0] + 24 * frame->linesize[0]) : NULL;

    check(ok && frame->width == 64 && row[32] < row[0] && row[32] < row[63],
          "polarmask alone: a 64x48 map whose centre switches before its edges");
    av_frame_free(&frame);
    avfilter_graph_free(&graph);
}

/* polarswitch of two gray sources: input 0's frame passes */
static void polarswitch_alone(void)
{
    AVFilterGraph *graph = avfilter_graph_alloc();
    AVFilterContext *src[2] = { NULL }, *mixer = NULL, *sink = NULL;
    AVFrame *frame = av_frame_alloc(), *out = av_frame_alloc();
    int ok = graph && frame && out;

    for (int i = 0; ok && i < 2; i++)
        ok = avfilter_graph_create_filter(&src[i], avfilter_get_by_name("buffer"), i ? "b" : "a",
                                          "video_size=32x32:pix_fmt=gray:time_base=1/25:pixel_aspect=1/1",
                                          NULL, graph) >= 0;
    ok = ok && avfilter_graph_create_filter(&mixer, avfilter_get_by_name("polarswitch"), "mix",
                                            "duration=0.2", NULL, graph) >= 0 &&
         avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"), "out",
                                      NULL, NULL, graph) >= 0 &&
         avfilter_link(src[0], 0, mixer, 0) >= 0 && avfilter_link(src[1], 0, mixer, 1) >= 0 &&
         avfilter_link(mixer, 0, sink, 0) >= 0 && avfilter_graph_config(graph, NULL) >= 0;
    for (int i = 0; ok && i < 2; i++) {
        frame->format = AV_PIX_FMT_GRAY8;
        frame->width = frame->height = 32;
        frame->pts = 0;
        ok = av_frame_get_buffer(frame, 0) >= 0;
        for (int y = 0; ok && y < 32; y++)
            for (int x = 0; x < 32; x++)
                frame->data[0][y * frame->linesize[0] + x] = i ? 200 : 50;
        ok = ok && av_buffersrc_add_frame(src[i], frame) >= 0;
        av_frame_unref(frame);
    }
    ok = ok && av_buffersink_get_frame(sink, out) >= 0;
    check(ok && out->data[0][0] == 50 && out->pts == 0,
          "polarswitch alone: input 0's first frame passes");
    av_frame_free(&frame);
    av_frame_free(&out);
    avfilter_graph_free(&graph);
}

int main(void)
{
    check(!avfilter_get_by_name("polaroverture"), "the library has no polaroverture");
    polarmask_alone();
    polarswitch_alone();
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
