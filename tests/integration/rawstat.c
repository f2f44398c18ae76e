/*
 * Statistics of raw 8-bit frames for the integration tests.
 *
 *   rawstat count FILE FRAME_BYTES LO HI
 *       per frame: "lo N hi N mid N" (samples equal to LO, to HI, others)
 *   rawstat at FILE FRAME_BYTES OFFSET
 *       per frame: the sample at byte OFFSET
 *   rawstat fade A B OUT FRAME_BYTES FRAMES
 *       the largest distance of OUT frame j from A + (B - A) * j / (FRAMES - 1)
 *   rawstat mad A B
 *       the mean absolute difference of two raw 8-bit files of one size
 *   rawstat order MAP16 WIPE8 PIXELS FRAMES
 *       of a gray16le threshold map and FRAMES black-to-white frames with
 *       p = k / FRAMES: the pixels where "white" disagrees with
 *       "map <= p * 65535", beyond one code of rounding
 *   rawstat diff16 A B FRAME_BYTES
 *       per frame: the number of 16-bit samples in which A and B differ
 */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *load(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long n;

    if (!f || fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET)) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    buf = malloc(n ? n : 1);
    if (!buf || fread(buf, 1, n, f) != (size_t)n) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    fclose(f);
    *size = n;
    return buf;
}

int main(int argc, char **argv)
{
    size_t size, frame;
    unsigned char *data;

    if (argc >= 6 && !strcmp(argv[1], "count")) {
        int lo = atoi(argv[4]), hi = atoi(argv[5]);
        data = load(argv[2], &size);
        frame = strtoul(argv[3], NULL, 10);
        for (size_t k = 0; k + frame <= size; k += frame) {
            long n_lo = 0, n_hi = 0, n_mid = 0;
            for (size_t i = 0; i < frame; i++) {
                n_lo += data[k + i] == lo;
                n_hi += data[k + i] == hi;
                n_mid += data[k + i] != lo && data[k + i] != hi;
            }
            printf("lo %ld hi %ld mid %ld\n", n_lo, n_hi, n_mid);
        }
        return 0;
    }
    if (argc >= 5 && !strcmp(argv[1], "at")) {
        size_t off = strtoul(argv[4], NULL, 10);
        data = load(argv[2], &size);
        frame = strtoul(argv[3], NULL, 10);
        for (size_t k = 0; k + frame <= size; k += frame)
            printf("%d\n", data[k + off]);
        return 0;
    }
    if (argc >= 7 && !strcmp(argv[1], "fade")) {
        size_t sa, sb, so;
        unsigned char *a = load(argv[2], &sa), *b = load(argv[3], &sb), *o = load(argv[4], &so);
        int frames = atoi(argv[6]);
        double worst = 0;
        frame = strtoul(argv[5], NULL, 10);
        if (sa < frame || sb < frame || so < frame * frames) {
            fprintf(stderr, "short input\n");
            return 2;
        }
        for (int j = 0; j < frames; j++)
            for (size_t i = 0; i < frame; i++) {
                double want = a[i] + (b[i] - (double)a[i]) * j / (frames - 1);
                double d = fabs(o[j * frame + i] - want);
                if (d > worst)
                    worst = d;
            }
        printf("%.4f\n", worst);
        return 0;
    }
    if (argc >= 4 && !strcmp(argv[1], "mad")) {
        size_t sa, sb;
        unsigned char *a = load(argv[2], &sa), *b = load(argv[3], &sb);
        double sum = 0;
        if (sa != sb || !sa) {
            fprintf(stderr, "sizes differ\n");
            return 2;
        }
        for (size_t i = 0; i < sa; i++)
            sum += abs(a[i] - b[i]);
        printf("%.3f\n", sum / sa);
        return 0;
    }
    if (argc >= 6 && !strcmp(argv[1], "order")) {
        size_t sm, sw, n = strtoul(argv[4], NULL, 10);
        unsigned char *map = load(argv[2], &sm), *wipe = load(argv[3], &sw);
        int frames = atoi(argv[5]);
        long off = 0;
        if (sm < 2 * n || sw < n * frames) {
            fprintf(stderr, "short input\n");
            return 2;
        }
        for (int k = 0; k < frames; k++)
            for (size_t i = 0; i < n; i++) {
                double v = map[2 * i] | map[2 * i + 1] << 8, cut = 65535.0 * k / frames;
                int white = wipe[k * n + i] > 127;
                if (k > 0 && fabs(v - cut) > 2.5 && white != (v <= cut))
                    off++;
                if (k == 0 && white)    /* p = 0 is all A */
                    off++;
            }
        printf("%ld\n", off);
        return 0;
    }
    if (argc >= 5 && !strcmp(argv[1], "diff16")) {
        size_t sa, sb;
        unsigned char *a = load(argv[2], &sa), *b = load(argv[3], &sb);
        frame = strtoul(argv[4], NULL, 10);
        if (sa != sb || !frame || frame % 2 || sa % frame) {
            fprintf(stderr, "sizes differ or are not whole frames\n");
            return 2;
        }
        for (size_t f = 0; f < sa; f += frame) {
            long differ = 0;
            for (size_t i = f; i < f + frame; i += 2)
                differ += a[i] != b[i] || a[i + 1] != b[i + 1];
            printf("%ld\n", differ);
        }
        return 0;
    }
    fprintf(stderr, "usage: see the comment at the top of rawstat.c\n");
    return 2;
}
