# Paper conformance: the paper's 9 frames (800x600, fr = 9, f = cos, start
# point (34.5, 67.5)) against an independent implementation of its steps.
. "$TOP/tests/integration/lib.sh"

cc -O2 -o "$WORK/paper_reference" "$TOP/tests/integration/paper_reference.c" -lm || exit 1

A="testsrc2=s=800x600:r=25:d=0.04,format=gbrp"
B="smptehdbars=s=800x600:r=25:d=0.04,format=gbrp"
ff -filter_complex "$A" -frames:v 1 -f rawvideo "$WORK/a.gbrp" || exit 1
ff -filter_complex "$B" -frames:v 1 -f rawvideo "$WORK/b.gbrp" || exit 1

render() {
    ff -filter_complex "$A,loop=loop=9:size=1[a];$B,loop=loop=9:size=1[b];[a][b]polaroverture=$1" \
       -frames:v 9 -f rawvideo "$2"
}

# p = k/8 is exact in the filter's codes, so only pixels whose T lies within
# float rounding of k/8 may differ: none is expected, a handful allowed.
render "curve=cos:x0=66.5:y0=33.5:duration=0.32" "$WORK/out.gbrp" || exit 1
check_eq "paper output is 9 frames" "$(stat -c %s "$WORK/out.gbrp")" $((800 * 600 * 3 * 9))
check "paper frames equal the reference (at most 16 pixels within 0.001 px of the curve)" \
    "$WORK/paper_reference" "$WORK/a.gbrp" "$WORK/b.gbrp" "$WORK/out.gbrp" 600 800 9 34.5 67.5 16 0.001

# the comparison must be able to fail: the start point with rows and columns swapped
render "curve=cos:x0=33.5:y0=66.5:duration=0.32" "$WORK/swapped.gbrp" || exit 1
if "$WORK/paper_reference" "$WORK/a.gbrp" "$WORK/b.gbrp" "$WORK/swapped.gbrp" 600 800 9 34.5 67.5 16 0.001 >/dev/null; then
    notok "swapped start point differs from the reference"
else
    ok "swapped start point differs from the reference"
fi

# the paper's plain atan matters for a curve whose period is not pi: cos + sin
# with angle=half, from a start point off the frame (row -20.5, column 900.5,
# i.e. x0 = 899.5, y0 = -21.5)
render "curve=cossin:angle=half:x0=899.5:y0=-21.5:duration=0.32" "$WORK/half.gbrp" || exit 1
check "angle=half, cos + sin, start point off the frame: equal to the reference" \
    "$WORK/paper_reference" "$WORK/a.gbrp" "$WORK/b.gbrp" "$WORK/half.gbrp" 600 800 9 -20.5 900.5 16 0.001 cossin
# |cos + sin| repeats every pi, so only a curve that does not, such as the
# cardioid, tells atan from atan2
render "curve=cardioid:angle=half:x0=899.5:y0=-21.5:duration=0.32" "$WORK/half.gbrp" || exit 1
check "angle=half, cardioid, start point off the frame: equal to the reference" \
    "$WORK/paper_reference" "$WORK/a.gbrp" "$WORK/b.gbrp" "$WORK/half.gbrp" 600 800 9 -20.5 900.5 16 0.001 cardioid
render "curve=cardioid:x0=899.5:y0=-21.5:duration=0.32" "$WORK/full.gbrp" || exit 1
if "$WORK/paper_reference" "$WORK/a.gbrp" "$WORK/b.gbrp" "$WORK/full.gbrp" 600 800 9 -20.5 900.5 16 0.001 cardioid >/dev/null; then
    notok "angle=full differs from the paper's atan for the cardioid"
else
    ok "angle=full differs from the paper's atan for the cardioid"
fi
