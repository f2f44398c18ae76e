# make demo: the three files from built-in sources, and from the user's own
# two inputs (a still and a clip of another size).
. "$TOP/tests/integration/lib.sh"

cd "$WORK" || exit 1
timeout 300 "$TOP/tools/demo" "$BUILD" > demo.log 2>&1
check_eq "make demo: exit status 0" $? 0
for f in polaroverture.mp4 polaroverture.gif paper-frames.png; do
    check "make demo writes demo/$f" test -s "demo/$f"
done
check_eq "the paper's contact sheet holds 3x3 frames of 266x200 with 4 px between" \
    "$("$FFPROBE" -v error -show_entries stream=width,height -of csv=p=0 demo/paper-frames.png)" "806,608"
d=$("$FFPROBE" -v error -show_entries format=duration -of csv=p=0 demo/polaroverture.mp4)
check "the demo video lasts 3.5 s (0.5 s of A, the 2 s transition, the rest of B; got $d)" \
    awk -v d="$d" 'BEGIN { exit !(d > 3.45 && d < 3.55) }'

rm -rf demo
ff -filter_complex "testsrc2=s=400x300:d=0.04" -frames:v 1 mine.png
ff -filter_complex "smptehdbars=s=320x240:r=25:d=4,format=yuv420p" -c:v mpeg4 clip.mp4
timeout 300 "$TOP/tools/demo" "$BUILD" mine.png clip.mp4 > demo2.log 2>&1
check_eq "make demo A=still B=clip: exit status 0" $? 0
check_eq "make demo A=... B=...: the video has A's size" \
    "$("$FFPROBE" -v error -show_entries stream=width,height -of csv=p=0 demo/polaroverture.mp4)" "400,300"

# a rotated phone clip (a display matrix of 90 degrees on a 320x240 clip)
# with a space in its name, and an image of another aspect: portrait output,
# the image letterboxed
# (FFmpeg 5.1 has no -display_rotation: the mov muxer's rotate tag)
if [ "$(ff_major)" = 5 ]; then
    ff -i clip.mp4 -c copy -metadata:s:v:0 rotate=90 "my phone clip.mp4"
else
    ff -display_rotation 90 -i clip.mp4 -c copy "my phone clip.mp4"
fi
ff -filter_complex "testsrc2=s=640x200:d=0.04" -frames:v 1 "wide image.png"
rm -rf demo
timeout 300 "$TOP/tools/demo" "$BUILD" "my phone clip.mp4" "wide image.png" > demo3.log 2>&1
check_eq "make demo A='my phone clip.mp4' (rotated) B='wide image.png': exit status 0" $? 0
check_eq "make demo: a rotated clip stays portrait" \
    "$("$FFPROBE" -v error -show_entries stream=width,height -of csv=p=0 demo/polaroverture.mp4)" "240,320"
# the last frame is the wide image, letterboxed: black rows above and below
ff -sseof -0.04 -i demo/polaroverture.mp4 -frames:v 1 -f rawvideo -pix_fmt gray last.gray
top=$(head -c $((240 * 20)) last.gray | od -An -v -tu1 | awk '{ for (i = 1; i <= NF; i++) s += $i } END { print int(s / (240 * 20)) }')
check "make demo: the wide image is letterboxed, not stretched (mean of the top rows $top)" test "$top" -le 20
