/*
 * The paper's translational overture, written from its steps alone (1-based
 * MATLAB grids, plain atan), sharing no code with the filter. Compares the
 * filter's frames with it and reports the differing pixels and how far they
 * lie from the curve.
 *
 *   paper_reference A.gbrp B.gbrp OUT.gbrp ROWS COLS FR X0 Y0 MAX_DIFF MAX_MARGIN [CURVE]
 *
 * A, B: one gbrp frame each; OUT: FR gbrp frames from the filter; X0, Y0: the
 * paper's start point (row, column); CURVE: cos (the default), cossin (the
 * paper's cos(theta) + sin(theta)) or cardioid (1 + cos(theta)).
 */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *load(const char *path, size_t size)
{
    unsigned char *buf = malloc(size);
    FILE *f = fopen(path, "rb");

    if (!buf || !f || fread(buf, 1, size, f) != size) {
        fprintf(stderr, "cannot read %zu bytes from %s\n", size, path);
        exit(2);
    }
    fclose(f);
    return buf;
}

int main(int argc, char **argv)
{
    if (argc != 11 && argc != 12) {
        fprintf(stderr, "usage: %s A B OUT ROWS COLS FR X0 Y0 MAX_DIFF MAX_MARGIN [CURVE]\n", argv[0]);
        return 2;
    }
    const char *curve = argc == 12 ? argv[11] : "cos";
    int M = atoi(argv[4]), N = atoi(argv[5]), fr = atoi(argv[6]);
    double x0 = atof(argv[7]), y0 = atof(argv[8]);
    long max_diff = atol(argv[9]);
    double max_margin = atof(argv[10]);
    size_t plane = (size_t)M * N, frame = 3 * plane;
    unsigned char *A = load(argv[1], frame), *B = load(argv[2], frame);
    unsigned char *out = load(argv[3], frame * fr);
    double a = (M > N ? M : N) / (double)(fr - 1);   /* step 5 */
    long total = 0;
    double worst = 0;

    for (int k = 0; k < fr; k++) {
        const unsigned char *got = out + k * frame;
        long diff = 0;

        for (int m = 1; m <= M; m++) {
            for (int n = 1; n <= N; n++) {
                double X = m, Y = n;                                  /* step 2 */
                double r = sqrt((X - x0) * (X - x0) + (Y - y0) * (Y - y0));
                double theta = atan((X - x0) / (Y - y0));             /* step 4 */
                double f = !strcmp(curve, "cossin")   ? cos(theta) + sin(theta) :
                           !strcmp(curve, "cardioid") ? 1 + cos(theta) : cos(theta);
                double bound = fabs(k * a * f);
                size_t i = (size_t)(m - 1) * N + (n - 1);
                /* step 6: frame 1 is A, frame fr is B */
                int use_b = k == 0 ? 0 : k == fr - 1 ? 1 : r <= bound;
                const unsigned char *want = use_b ? B : A;
                int same = 1;

                for (int p = 0; p < 3; p++)
                    same &= got[p * plane + i] == want[p * plane + i];
                if (!same) {
                    diff++;
                    if (fabs(r - bound) > worst)
                        worst = fabs(r - bound);
                }
            }
        }
        printf("frame %d: %ld differing pixels\n", k + 1, diff);
        total += diff;
    }
    printf("total %ld differing pixels (allowed %ld), farthest %.6f px from the curve (allowed %.6f)\n",
           total, max_diff, worst, max_margin);
    return total <= max_diff && worst <= max_margin ? 0 : 1;
}
