# tools/polaroverture-slideshow end to end: lengths by ffprobe, audio
# crossfaded, a mix at mid-transition, sizes fitted, errors.
. "$TOP/tests/integration/lib.sh"

# a tool of its own, the same on every FFmpeg version: its many ffmpeg runs
# go on the default build only, which keeps the other versions' and the
# sanitizer build's runs lean
if [ "$BUILD" != "$TOP/build" ]; then
    ok "the slideshow tool # SKIP: tested on the default build"
    exit 0
fi

cd "$WORK" || exit 1
show="$TOP/tools/polaroverture-slideshow --ffmpeg $FFMPEG"
length() { "$FFPROBE" -v error -show_entries "$2" -of csv=p=0 "$1" | head -n 1; }
near() { awk -v g="$1" -v w="$2" 'BEGIN { exit !(g - w < 0.05 && w - g < 0.05) }'; }

ff -filter_complex "testsrc2=s=320x240:d=0.04" -frames:v 1 s1.png
ff -filter_complex "smptehdbars=s=640x360:d=0.04" -frames:v 1 s2.png
ff -filter_complex "mandelbrot=s=200x300" -frames:v 1 s3.png
$show --hold 2 --duration 1 --curve circle,rose3 s1.png s2.png s3.png -o stills.mp4 2>/dev/null
got=$(length stills.mp4 format=duration)
check "3 stills, hold 2, duration 1: 3*2 + 2*1 = 8 s (got $got)" near "$got" 8
check_eq "stills: the first one's size for all" "$(length stills.mp4 stream=width,height)" "320,240"

ff -filter_complex "testsrc2=s=320x240:r=25:d=2[v];sine=f=300:d=2[a]" -map "[v]" -map "[a]" -c:v mpeg4 -q:v 2 -c:a aac c1.mp4
ff -filter_complex "smptehdbars=s=320x240:r=25:d=2[v];sine=f=600:d=2[a]" -map "[v]" -map "[a]" -c:v mpeg4 -q:v 2 -c:a aac c2.mp4
ff -filter_complex "color=c=red:s=320x240:r=25:d=2.5[v];sine=f=900:d=2.5[a]" -map "[v]" -map "[a]" -c:v mpeg4 -q:v 2 -c:a aac c3.mp4
$show --duration 1 --softness 0.2 c1.mp4 c2.mp4 c3.mp4 -o clips.mp4 2>/dev/null
got=$(length clips.mp4 format=duration)
check "3 clips of 2, 2, 2.5 s, duration 1: 6.5 - 2 = 4.5 s (got $got)" near "$got" 4.5
check_eq "clips: the audio is there too" "$("$FFPROBE" -v error -select_streams a -show_entries stream=codec_type -of csv=p=0 clips.mp4)" "audio"
got=$("$FFPROBE" -v error -select_streams a -show_entries stream=duration -of csv=p=0 clips.mp4)
check "clips: the audio crossfades to the same length (got $got)" near "$got" 4.5

# mid-transition (t = 1.5 s): a mix, nearer each clip than the clips are to each other
gray() { ff -ss "$2" -i "$1" -frames:v 1 -f rawvideo -pix_fmt gray "$3"; }
gray clips.mp4 1.5 mid.gray
gray c1.mp4 1.5 a.gray
gray c2.mp4 0.5 b.gray
ab=$(rawstat mad a.gray b.gray) am=$(rawstat mad a.gray mid.gray) bm=$(rawstat mad b.gray mid.gray)
check "mid-transition is a mix of both clips (|A-B| $ab, |A-mid| $am, |B-mid| $bm)" \
    awk -v ab="$ab" -v am="$am" -v bm="$bm" 'BEGIN { exit !(am < ab && bm < ab && am > ab / 10 && bm > ab / 10) }'

# --dry-run prints the command and writes nothing
cmd=$($show --dry-run c1.mp4 s2.png -o dry.mp4)
check "--dry-run prints the ffmpeg command" sh -c 'echo "$0" | grep -q "polaroverture=curve=cos:softness=0:offset=1.000000:duration=1.000000"' "$cmd"
check "--dry-run writes nothing" test ! -e dry.mp4

# errors
out=$($show c1.mp4 -o x.mp4 2>&1)
check "one input: an error" sh -c 'echo "$0" | grep -q "give at least two inputs"' "$out"
out=$($show --duration 0 c1.mp4 c2.mp4 -o x.mp4 2>&1)
check "duration 0: an error naming it" sh -c 'echo "$0" | grep -q -- "--duration must be a number > 0"' "$out"

# a rotated phone clip first (a display matrix on a 320x240 clip), paths with
# spaces, a transparent PNG on a chosen background, stills mixed with clips
# (FFmpeg 5.1 has no -display_rotation: the mov muxer's rotate tag)
if [ "$(ff_major)" = 5 ]; then
    ff -i c1.mp4 -c copy -metadata:s:v:0 rotate=90 "phone clip.mp4"
else
    ff -display_rotation 90 -i c1.mp4 -c copy "phone clip.mp4"
fi
ff -filter_complex "color=c=red@0.0:s=240x320:d=0.04,format=rgba,drawbox=x=80:y=120:w=80:h=80:c=blue@1:t=fill:replace=1" \
    -frames:v 1 "see through.png"
$show --hold 1 --duration 0.5 --background white "phone clip.mp4" "see through.png" c2.mp4 -o "mixed show.mp4" 2>mixed.log
check_eq "a rotated clip first: exit status 0, the output is portrait" \
    "$?:$(length "mixed show.mp4" stream=width,height)" "0:240,320"
got=$(length "mixed show.mp4" format=duration)
check "rotated clip (2 s), still (hold 1), clip (2 s), duration 0.5: 2 + 2 + 2 - 1 = 5 s (got $got)" near "$got" 5
got=$("$FFPROBE" -v error -select_streams a -show_entries stream=duration -of csv=p=0 "mixed show.mp4")
check "stills with clips: the clips' audio is kept, the still silent, 5 s in all (got $got)" near "${got:-0}" 5
# at 2.6 s the still shows alone: its transparent corner is the background
ff -ss 2.6 -i "mixed show.mp4" -frames:v 1 -f rawvideo -pix_fmt gray still.gray
corner=$(head -c 20 still.gray | od -An -v -tu1 | awk '{ for (i = 1; i <= NF; i++) s += $i } END { print int(s / 20) }')
check "a transparent PNG shows the --background colour (white corner, got $corner)" test "$corner" -ge 230
box=$(dd if=still.gray bs=1 skip=$((160 * 240 + 120)) count=1 2>/dev/null | od -An -tu1 | tr -d ' ')
check "and its opaque part is drawn over it (blue box, luma $box)" test "$box" -le 60
if "$FFMPEG" -hide_banner -encoders 2>/dev/null | grep -q libwebp; then
    ff -i s2.png -c:v libwebp still.webp
    $show --hold 1 --duration 0.5 still.webp s1.png -o webp.mp4 2>/dev/null
    got=$(length webp.mp4 format=duration)
    check "a WebP still: 1 + 1 + 0.5 = 2.5 s (got $got)" near "$got" 2.5
else
    ok "a WebP still # SKIP: no libwebp in this build"
fi

# --- rendered in pieces (the default) against one graph (--one-graph):
# stills, a rotated clip, clips with and without audio
ff -filter_complex "smptehdbars=s=320x240:r=30:d=2" -c:v mpeg4 -q:v 2 silent.mp4
set -- --hold 1 --duration 0.5 --codec ffv1 s1.png "phone clip.mp4" s2.png silent.mp4 c2.mp4 s3.png
md5s() { "$FFMPEG" -nostdin -v error -i "$1" -map 0:v -f framemd5 - | grep -v '^#' | awk -F', *' '{ print $2, $6 }'; }
$show "$@" --one-graph -o one.mkv 2>/dev/null
$show "$@" --jobs 2 -o pieces2.mkv 2>pieces.log
$show "$@" --jobs 1 -o pieces1.mkv 2>/dev/null
md5s one.mkv > one.md5
md5s pieces2.mkv > pieces2.md5
md5s pieces1.mkv > pieces1.md5
# 38 + 50 + 51 + 50 + 50 + 38 frames, 5 transitions of 13
check_eq "pieces: 277 - 65 = 212 frames" "$(wc -l < pieces2.md5 | tr -d ' ')" 212
check_eq "pieces, lossless: frame for frame (timestamps and md5) the one-graph rendering" \
    "$(cat pieces2.md5)" "$(cat one.md5)"
check_eq "pieces: --jobs 1 and --jobs 2 give the same frames" "$(cat pieces1.md5)" "$(cat pieces2.md5)"
check "pieces: one line of progress, every piece counted" grep -q "11/11 pieces" pieces.log
end_of() {   # STREAM FILE: where its last packet ends
    "$FFPROBE" -v error -select_streams "$1" -show_entries packet=pts_time,duration_time -of csv=p=0 "$2" |
        awk -F, '$1 + $2 > e { e = $1 + $2 } END { print e }'
}
check "pieces: the audio (one pass) as long as the video, 8.48 s ($(end_of a pieces2.mkv), $(end_of v pieces2.mkv))" \
    awk -v a="$(end_of a pieces2.mkv)" -v v="$(end_of v pieces2.mkv)" 'BEGIN { exit !(a - v < 0.03 && v - a < 0.03 && v > 8.47 && v < 8.49) }'
if "$FFMPEG" -hide_banner -encoders 2>/dev/null | grep -q libx264; then
    set -- --hold 1 --duration 0.5 s1.png c1.mp4 s2.png c2.mp4
    $show "$@" --one-graph -o one.mp4 2>/dev/null
    $show "$@" -o pieces.mp4 2>/dev/null
    frame_times() { "$FFPROBE" -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 "$1" | tr -d ,; }
    check_eq "pieces, libx264: the same frame count and timestamps as one graph" \
        "$(frame_times pieces.mp4 | tr '\n' ' ')" "$(frame_times one.mp4 | tr '\n' ' ')"
fi

# --- a long show in bounded memory: 60 stills take no more than 6 do
# (120 ffmpeg runs)
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "60 stills in bounded memory # SKIP: under the sanitizers"
else
mkdir -p many
for i in $(seq 1 60); do cp s1.png "many/$i.png"; done
# peak N: a show of N stills, --jobs 1; its peak RSS in KB in rss-N and the
# most its temporary directory held (sampled every 0.1 s) in tmp-N
peak() {
    mkdir -p "tmp$1"
    ( m=0; while sleep 0.1; do
          d=$(du -sk "tmp$1" 2>/dev/null | cut -f1)
          [ "${d:-0}" -le $m ] || { m=$d; echo $m > "tmp-$1"; }
      done ) &
    sampler=$!
    /usr/bin/time -f '%M' -o "rss-$1" $show --tmpdir "tmp$1" --jobs 1 --hold 0.2 --duration 0.12 --codec ffv1 \
        $(seq 1 "$1" | sed 's|.*|many/&.png|') -o "many$1.mkv" 2>/dev/null
    kill $sampler
}
peak 6
peak 60
p6=$(tail -n 1 rss-6) p60=$(tail -n 1 rss-60)
check "60 stills in the memory of 6 (peak $p60 KB, $p6 KB)" test "$p60" -le $((p6 + 8192))
# 120 pieces of ~80 KB each: kept until the end they would be 10 MB
t6=$(cat tmp-6) t60=$(cat tmp-60)
check "60 stills in the temporary space of 6 (at most $t60 KB, $t6 KB)" test "$t60" -le $((t6 * 2 + 512))
# hold 5 frames, transitions 3: 60 * 5 + 59 * 3 frames, each once, in order
check_eq "60 stills: 60 * 0.2 + 59 * 0.12 s, every frame once" \
    "$("$FFPROBE" -v error -select_streams v -count_frames -show_entries stream=nb_read_frames -of csv=p=0 many60.mkv)" 477
check "60 stills: timestamps strictly increase" sh -c \
    '"$0" -v error -select_streams v -show_entries frame=pts -of csv=p=0 "$1" | awk "NR > 1 && \$1 <= l { b = 1 } { l = \$1 } END { exit b }"' \
    "$FFPROBE" many60.mkv
fi

# --- errors: named before rendering, pieces stopped, temporary files removed
mkdir -p tmp
printf 'not a picture' > broken.png
out=$($show --tmpdir "$WORK/tmp" s1.png broken.png s2.png -o broken.mp4 2>&1)
rc=$?
check_eq "an undecodable input: named before anything is rendered, exit status 1" \
    "$rc:$out" "1:polaroverture-slideshow: 'broken.png' cannot be decoded (no video stream, or a damaged or unknown format)"
out=$($show --tmpdir "$WORK/tmp" --codec no_such_codec s1.png s2.png s3.png -o nocodec.mp4 2>&1)
rc=$?
check "a failing piece stops the show, naming its inputs (exit status $rc)" sh -c \
    '[ "$1" -ne 0 ] && echo "$0" | grep -q "piece [0-9]* of 5 failed, with input(s)"' "$out" "$rc"
check_eq "no temporary files are left behind" "$(ls -A tmp)" ""
sleep 0.5
check_eq "and no ffmpeg of its own still runs" "$(pgrep -f "$WORK/tmp/" || true)" ""
check "--dry-run prints every command: the links, 5 pieces, the join and the rename" \
    test "$($show --dry-run s1.png s2.png s3.png -o x.mp4 | wc -l)" -eq 11
# stopped halfway (SIGTERM; Ctrl-C is SIGINT, trapped the same way): the
# pieces being rendered are stopped and the temporary directory removed
$show --tmpdir "$WORK/tmp" --jobs 1 --hold 2 --duration 1 --codec ffv1 s1.png s2.png s3.png s1.png s2.png -o stopped.mkv 2>/dev/null &
pid=$!
for i in $(seq 1 100); do [ -z "$(ls -A tmp)" ] || break; sleep 0.1; done
during=$(ls -A tmp)
kill -TERM $pid
wait $pid
rc=$?
sleep 0.5
check "while it ran, its pieces were in one directory under --tmpdir" test -n "$during"
check_eq "stopped by SIGTERM: exit status 143, no temporary files left" "$rc:$(ls -A tmp)" "143:"
# stopped while the output is being written: no file is left that looks
# like a show (before, a shorter mkv that still decodes)
$show --tmpdir "$WORK/tmp" --jobs 1 --hold 2 --duration 1 --codec ffv1 s1.png s2.png s3.png s1.png s2.png -o late.mkv 2>/dev/null &
pid=$!
for i in $(seq 1 300); do [ -z "$(ls -A | grep 'late\.mkv')" ] || break; sleep 0.1; done
writing=$(ls -A | grep 'late\.mkv')
kill -TERM $pid
wait $pid
sleep 0.5
check "stopped while writing: it was writing (to $writing)" test -n "$writing"
check_eq "stopped while writing: no output file, complete or not" "$(ls -A | grep -c 'late\.mkv' || true)" 0

# --- any byte in a file name: a name with a newline was split into two
# ffmpeg arguments (and an existing file overwritten), a % read as an image2
# pattern, a leading - as an option
ff -filter_complex "testsrc=s=64x48:d=0.2" victim.mkv
before=$(cksum < victim.mkv)
odd=$(printf 'img1.png\nvictim.mkv')
cp s1.png "$odd"
$show --hold 1 --duration 0.5 "$odd" s2.png -o "names.mp4" 2>names.log
rc=$?
check_eq "a name with a newline: exit status 0, and the file after it is untouched" "$rc:$(cksum < victim.mkv)" "0:$before"
check "a name with a newline: 1 + 1 + 0.5 = 2.5 s (got $(length names.mp4 format=duration))" near "$(length names.mp4 format=duration)" 2.5
cp s2.png 'shot%d.png'
cp s3.png shot1.png
$show --hold 1 --duration 0.5 'shot%d.png' s1.png -o pattern.mp4 2>/dev/null
check_eq "a name with %: that file, not an image2 sequence (its size, 640x360, not shot1.png's)" \
    "$(length pattern.mp4 stream=width,height)" "640,360"
dashed="-it's \$HOME \\ [1].png"
cp s1.png "./$dashed"
$show --hold 1 --duration 0.5 -o "dashed out.mp4" -- "$dashed" s2.png 2>/dev/null
check_eq "after --, a name with a leading -, quotes, \$ and a backslash: exit status 0, 320x240" \
    "$?:$(length "dashed out.mp4" stream=width,height)" "0:320,240"

# --- a failed show leaves no file that looks like one: an existing output
# stays as it was, and nothing is left next to it
printf 'the old show' > kept.mp4
$show --codec no_such_codec s1.png s2.png -o kept.mp4 >/dev/null 2>&1
check_eq "a failed show: the existing output is untouched, no temporary one is left" \
    "$(cat kept.mp4):$(ls -A | grep -c "^\.polaroverture-slideshow-" || true)" "the old show:0"

# --- the curves: a list splits at the commas outside parentheses, --curve
# repeats, and each is checked before rendering
cmd=$($show --dry-run --curve 'max(cos(theta),0.3),circle' --curve rose3 s1.png s2.png s3.png s1.png -o x.mp4)
# (--dry-run quotes the graph: the curve's own quotes are '\'')
check_eq "an expression with commas is one curve of a list; --curve again adds to it" \
    "$(echo "$cmd" | grep -o "curve=[^:]*" | tr '\n' ' ')" "curve='\\''max(cos(theta),0.3)'\\'' curve=circle curve=rose3 "
$show --hold 0.4 --duration 0.2 --curve 'max(cos(theta),0.3)' s1.png s2.png -o comma.mp4 2>/dev/null
check_eq "an expression with commas renders" "$?:$(length comma.mp4 stream=width,height)" "0:320,240"
out=$($show --tmpdir "$WORK/tmp" --curve 'cos,rose3(' s1.png s2.png s3.png -o badcurve.mp4 2>&1)
rc=$?
check "a bad curve: named before anything is rendered (exit status $rc)" sh -c \
    '[ "$1" -eq 1 ] && echo "$0" | grep -q -- "--curve '"'"'rose3('"'"' is not a curve: " && ! echo "$0" | grep -q pieces' "$out" "$rc"

# --- times are whole frames: a rounding is said
$show --dry-run --duration 0.5 s1.png s2.png -o x.mp4 2>round.log >/dev/null
check "a duration that is not whole frames: the rounding is warned about" \
    grep -q -- "--duration 0.5 is 12.5 frames at 25 fps: rounded to 13 (0.52 s)" round.log

# --- a --tmpdir that fills up: said so, with ffmpeg's own error, and
# nothing left (a 4 MB tmpfs, where mounting one is allowed)
mkdir -p full
if mount -t tmpfs -o size=4m tmpfs full 2>/dev/null; then
    ff -filter_complex "testsrc2=s=1280x720:d=0.04" -frames:v 1 big1.png
    ff -filter_complex "mandelbrot=s=1280x720" -frames:v 1 big2.png
    out=$($show --tmpdir "$WORK/full" --codec ffv1 --hold 2 --duration 1 big1.png big2.png big1.png -o full.mkv 2>&1)
    rc=$?
    left=$(ls -A full)
    umount full
    check "a full --tmpdir: said so (exit status $rc)" sh -c \
        '[ "$1" -eq 1 ] && echo "$0" | grep -q "no space left in --tmpdir $2"' "$out" "$rc" "$WORK/full"
    check "a full --tmpdir: ffmpeg's error is kept" sh -c 'echo "$0" | grep -q "No space left on device"' "$out"
    check_eq "a full --tmpdir: nothing left in it, no output" "$left:$(ls -A | grep -c 'full\.mkv' || true)" ":0"
else
    ok "a full --tmpdir # SKIP: cannot mount a tmpfs here"
fi
