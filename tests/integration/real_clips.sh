# As a user would: the README's command lines, verbatim, on H.264/AAC clips
# of different frame rates in mp4 and mkv, a still, and streaming outputs.
# Needs the default (full) build: libx264, AAC, matroska, mpegts, network.
. "$TOP/tests/integration/lib.sh"

if ! "$FFMPEG" -hide_banner -encoders 2>/dev/null | grep -q libx264; then
    ok "real clips # SKIP: this build has no libx264 (a minimal profile)"
    exit 0
fi
cd "$WORK" || exit 1

# clip NAME RATE SOURCE: 7 s of H.264 video and AAC audio, so that the main
# input lasts beyond the transition (offset 4 + duration 2)
clip() {
    ff -f lavfi -i "$3=s=320x240:r=$2:d=7" -f lavfi -i "sine=f=440:d=7" \
        -c:v libx264 -preset ultrafast -pix_fmt yuv420p -c:a aac -shortest "$1"
}
clip a30.mp4 30 testsrc2
clip b23976.mp4 24000/1001 smptehdbars
clip c25.mp4 25 testsrc
clip d2997.mp4 30000/1001 smptebars
clip a30.mkv 30 testsrc2
clip b23976.mkv 24000/1001 smptehdbars
ff -f lavfi -i testsrc2=s=320x240 -frames:v 1 still.png

# the README's command lines in "Examples", continuation lines joined
readme_lines() {
    sed -n '/^## Examples$/,/^## /p' "$TOP/README.md" |
        awk '/\\$/ { sub(/\\$/, ""); buf = buf $0; next } { print buf $0; buf = "" }' |
        sed -n 's/^ *\(build\/bin\/ffmpeg .*\)/\1/p' | sed 's/  */ /g'
}
line=$(readme_lines | grep -v 'acrossfade\|polarswitch' | head -n 1)
check "the README has its line for different frame rates" test -n "$line"

# frames SECONDS-FROM RATE FILE: video frames of FILE at or after SECONDS-FROM
frames_from() {
    "$FFPROBE" -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 "$2" |
        awk -v t="$1" '$1 + 0 >= t - 0.0005 { n++ } END { print n + 0 }'
}
frames_before() {
    "$FFPROBE" -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 "$2" |
        awk -v t="$1" '$1 + 0 < t - 0.0005 { n++ } END { print n + 0 }'
}
rate_of() { "$FFPROBE" -v error -select_streams v -show_entries stream="$1" -of csv=p=0 "$2"; }
count_of() {
    "$FFPROBE" -v error -select_streams v -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$1" |
        head -n 1
}
increasing_pts() {
    "$FFPROBE" -v error -select_streams v -show_entries frame=pts -of csv=p=0 "$1" |
        awk 'NR > 1 && $1 <= last { bad = 1 } { last = $1 } END { exit bad }'
}

# offset 4, duration 2: main's frames before 6 s, then second's from its 2 s
for pair in "a30.mp4 b23976.mp4 30/1" "c25.mp4 a30.mp4 30/1" "d2997.mp4 a30.mp4 30/1" \
            "b23976.mp4 a30.mp4 30/1" "a30.mkv b23976.mkv 30/1"; do
    set -- $pair
    first=$1 second=$2 rate=$3
    want=$(($(frames_before 6 "$first") + $(frames_from 2 "$second")))
    for enc in default mpeg4 ffv1; do
        case $enc in
            default) out=out-$first-$second.mp4 args= ;;
            mpeg4)   out=out-$first-$second-mpeg4.mp4 args="-c:v mpeg4" ;;
            ffv1)    out=out-$first-$second.mkv args="-c:v ffv1" ;;
        esac
        cmd=$(echo "$line" | sed "s|build/bin/ffmpeg|\"\$FFMPEG\" -nostdin -y -hide_banner -loglevel error|;
                                  s|first.mp4|$first|; s|second.mp4|$second|; s| out.mp4| $args $out|")
        name="$first + $second, $enc"
        if eval "timeout 300 $cmd" > "$out.log" 2>&1; then
            ok "$name: the README's line runs"
        else
            notok "$name: the README's line runs"
            sed 's/^/#   /' "$out.log" | head -5
            continue
        fi
        check_eq "$name: every frame is there" "$(count_of "$out")" "$want"
        check_eq "$name: r_frame_rate is the faster input's" "$(rate_of r_frame_rate "$out")" "$rate"
        check "$name: timestamps increase" increasing_pts "$out"
    done
done

# a still (-loop 1, 25 fps) as the main input, a 30 fps clip after it
ff -loop 1 -framerate 25 -t 6 -i still.png -i a30.mp4 \
    -filter_complex "[0:v]format=yuv420p[a];[a][1:v]polaroverture=curve=circle:offset=4:duration=2" out-still.mp4
check_eq "a still and a 30 fps clip: libx264 output, 100 + 50 + 150 frames at 30 fps" \
    "$?:$(count_of out-still.mp4):$(rate_of r_frame_rate out-still.mp4)" "0:300:30/1"
ff -loop 1 -framerate 25 -t 6 -i still.png -i a30.mp4 -c:v mpeg4 \
    -filter_complex "[0:v]format=yuv420p[a];[a][1:v]polaroverture=curve=circle:offset=4:duration=2" out-still-mpeg4.mp4
check_eq "a still and a 30 fps clip: mpeg4 output, 300 frames at 30 fps" \
    "$?:$(count_of out-still-mpeg4.mp4):$(rate_of r_frame_rate out-still-mpeg4.mp4)" "0:300:30/1"

# the README's audio recipe: total audio length equals total video length
audio=$(readme_lines | grep acrossfade | head -n 1)
check "the README has its audio recipe" test -n "$audio"
cmd=$(echo "$audio" | sed "s|build/bin/ffmpeg|\"\$FFMPEG\" -nostdin -y -hide_banner -loglevel error|;
                           s|first.mp4|a30.mp4|; s|second.mp4|b23976.mp4|")
if eval "timeout 300 $cmd" > audio.log 2>&1; then
    # the video ends where its last frame does
    v=$("$FFPROBE" -v error -select_streams v -show_entries packet=pts_time,duration_time -of csv=p=0 out.mp4 |
        awk -F, '$1 + $2 > e { e = $1 + $2 } END { print e }')
    a=$("$FFPROBE" -v error -select_streams a -show_entries stream=duration -of csv=p=0 out.mp4)
    check "audio recipe: audio lasts as long as the video (audio $a s, video $v s, 6 + 7 - 2 = 11 s)" \
        awk -v a="$a" -v v="$v" 'BEGIN { exit !(a - v < 0.05 && v - a < 0.05 && v > 10.95 && v < 11.05) }'
else
    notok "the README's audio recipe runs"
    sed 's/^/#   /' audio.log | head -5
fi

# streaming: mpegts to a pipe, read by ffprobe from the pipe
"$FFMPEG" -nostdin -hide_banner -loglevel error -i a30.mp4 -i b23976.mp4 -filter_complex \
    "[0:v][1:v]polaroverture=offset=4:duration=2" -c:v libx264 -preset ultrafast -f mpegts - |
    "$FFPROBE" -v error -select_streams v -count_frames -show_entries stream=nb_read_frames,codec_name \
        -of csv=p=0 -i - | head -n 1 > pipe.txt
check_eq "mpegts to a pipe, read back by ffprobe: h264, every frame" "$(cat pipe.txt)" \
    "h264,$(($(frames_before 6 a30.mp4) + $(frames_from 2 b23976.mp4)))"
# stdin as "-" (cat file | ffmpeg -i -: matroska, which needs no seeking)
# and mp4 to a pipe (fragmented)
cat a30.mkv | "$FFMPEG" -nostdin -hide_banner -loglevel error -i - -i b23976.mp4 -filter_complex \
    "[0:v][1:v]polaroverture=offset=4:duration=2" -c:v libx264 -preset ultrafast \
    -movflags frag_keyframe+empty_moov -f mp4 - > piped.mp4
check_eq "cat clip.mkv | ffmpeg -i - ... -f mp4 -: every frame" "$(count_of piped.mp4)" \
    "$(($(frames_before 6 a30.mkv) + $(frames_from 2 b23976.mp4)))"

# to udp://127.0.0.1 (this machine only), received by a second ffmpeg
port=$((20000 + $$ % 20000))
timeout 60 "$FFMPEG" -nostdin -hide_banner -loglevel error -y -i "udp://127.0.0.1:$port?timeout=10000000" \
    -c copy -f mpegts udp-received.ts &
receiver=$!
sleep 1
timeout 60 "$FFMPEG" -nostdin -hide_banner -loglevel error -re -i a30.mp4 -re -i b23976.mp4 -filter_complex \
    "[0:v][1:v]polaroverture=offset=1:duration=1" -t 3 -c:v libx264 -preset ultrafast -an \
    -f mpegts "udp://127.0.0.1:$port?pkt_size=1316"
wait $receiver
got=$(count_of udp-received.ts)
check "mpegts over udp://127.0.0.1: the receiver got the stream ($got frames of about 90)" \
    test "${got:-0}" -ge 60
