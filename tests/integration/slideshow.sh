# tools/polaroverture-slideshow end to end: lengths by ffprobe, audio
# crossfaded, a mix at mid-transition, sizes fitted, errors.
. "$TOP/tests/integration/lib.sh"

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
check "--dry-run prints the ffmpeg command" sh -c 'echo "$0" | grep -q "polaroverture=curve=cos:softness=0:offset=1.000000:duration=1"' "$cmd"
check "--dry-run writes nothing" test ! -e dry.mp4

# errors
out=$($show c1.mp4 -o x.mp4 2>&1)
check "one input: an error" sh -c 'echo "$0" | grep -q "give at least two inputs"' "$out"
out=$($show --duration 0 c1.mp4 c2.mp4 -o x.mp4 2>&1)
check "duration 0: an error naming it" sh -c 'echo "$0" | grep -q -- "--duration must be a number > 0"' "$out"

# a rotated phone clip first (a display matrix on a 320x240 clip), paths with
# spaces, a transparent PNG on a chosen background, stills mixed with clips
ff -display_rotation 90 -i c1.mp4 -c copy "phone clip.mp4"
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
