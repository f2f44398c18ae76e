# tools/polaroverture-slideshow against hostile arguments: an output that is
# an input, a --background that is a graph, inputs that are not files,
# absurd times, signals at every stage, a full output directory.
# SLIDESHOW=FILE tests another copy of the script (the one before a fix).
. "$TOP/tests/integration/lib.sh"

# a tool of its own, the same on every FFmpeg version; under the sanitizers
# every one of its many ffmpeg runs would cost seconds
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "the slideshow's safety # SKIP: tested on the default build"
    exit 0
fi

cd "$WORK" || exit 1
slideshow=${SLIDESHOW:-$TOP/tools/polaroverture-slideshow}
show() { timeout 60 sh "$slideshow" --ffmpeg "$FFMPEG" "$@"; }
me=polaroverture-slideshow

ff -filter_complex "testsrc2=s=64x48:d=0.04" -frames:v 1 a.png
ff -filter_complex "smptehdbars=s=64x48:d=0.04" -frames:v 1 b.png
ff -filter_complex "testsrc=s=64x48:r=25:d=1" -c:v mpeg4 victim.mp4

# --- an output that is one of the inputs, under any name: refused before
# anything is written, the input untouched
sum=$(cksum < victim.mp4)
mkdir -p sub
ln -s victim.mp4 symlink.mp4
ln victim.mp4 hardlink.mp4
for o in victim.mp4 ./victim.mp4 sub/../victim.mp4 "$WORK/victim.mp4" symlink.mp4 hardlink.mp4; do
    out=$(show --hold 0.2 --duration 0.2 a.png victim.mp4 -o "$o" 2>&1)
    rc=$?
    check_eq "-o $o, with the input victim.mp4: refused, naming both, the input untouched" \
        "$rc:$out:$(cksum < victim.mp4)" \
        "1:$me: -o '$o' is the input 'victim.mp4' (the same file): the show would replace it; write it elsewhere:$sum"
done
# the input through a symlink, the output its target
out=$(show --hold 0.2 --duration 0.2 symlink.mp4 a.png -o victim.mp4 2>&1)
check_eq "an input that is a symlink to -o: refused, the input untouched" "$?:$out:$(cksum < victim.mp4)" \
    "1:$me: -o 'victim.mp4' is the input 'symlink.mp4' (the same file): the show would replace it; write it elsewhere:$sum"
check_eq "and nothing was written next to it" "$(ls -A | grep -c "^\.$me-" || true)" 0
