# The timeline: main before the transition, blended frames, then the second
# input with continuing timestamps; early ends of either input.
. "$TOP/tests/integration/lib.sh"

S=64x48
MAIN="testsrc2=s=$S:r=25"
SECOND="smptehdbars=s=$S:r=25"

# reference crcs of each input alone
crc_of "$MAIN:d=2" > "$WORK/main.crc"
crc_of "$SECOND:d=2" > "$WORK/second.crc"

run() { crc_of "$1" > "$WORK/out.crc"; }
pts_list() { awk '{ printf "%s ", $1 }' "$WORK/out.crc"; }
seq_list() { seq "$@" | tr "\n" " "; }
crc_at() { sed -n "$(($2 + 1))p" "$1" | cut -d' ' -f2; }   # FILE INDEX (0-based)
frames() { wc -l < "$WORK/out.crc" | tr -d ' '; }

# offset 0.48 s = 12 frames, duration 0.4 s = 10 frames
run "$MAIN:d=2[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "62 frames: 12 main, 10 blended, 40 second" "$(frames)" 62
check_eq "timestamps 0..61, one per frame" "$(pts_list)" "$(seq_list 0 61)"
ok_main=1; for i in $(seq 0 11); do [ "$(crc_at "$WORK/out.crc" $i)" = "$(crc_at "$WORK/main.crc" $i)" ] || ok_main=0; done
check_eq "frames 0..11 are main's, unchanged" $ok_main 1
check_eq "frame 12 (p = 0) is main's frame 12" "$(crc_at "$WORK/out.crc" 12)" "$(crc_at "$WORK/main.crc" 12)"
mixed=1; for i in $(seq 13 21); do
    c=$(crc_at "$WORK/out.crc" $i)
    { [ "$c" = "$(crc_at "$WORK/main.crc" $i)" ] || [ "$c" = "$(crc_at "$WORK/second.crc" $((i - 12)))" ]; } && mixed=0
done
check_eq "frames 13..21 are mixes of both" $mixed 1
ok_second=1; for i in $(seq 22 61); do [ "$(crc_at "$WORK/out.crc" $i)" = "$(crc_at "$WORK/second.crc" $((i - 12)))" ] || ok_second=0; done
check_eq "frames 22..61 are second's frames 10..49" $ok_second 1
cp "$WORK/out.crc" "$WORK/base.crc"

# the second input's own start time does not matter
run "$MAIN:d=2[a];$SECOND:d=2,setpts=PTS+100[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "second input starting at pts 100: same output" "$(cat "$WORK/out.crc")" "$(cat "$WORK/base.crc")"

# the offset counts from main's first timestamp
run "$MAIN:d=2,setpts=PTS+50[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "main starting at pts 50: timestamps 50..111" "$(pts_list)" "$(seq_list 50 111)"

# main shorter than the offset: the transition starts at its end
run "$MAIN:d=0.4[a];$SECOND:d=2[b];[a][b]polaroverture=offset=1:duration=0.4"
check_eq "main ends before the offset: 10 + 10 + 40 frames" "$(frames)" 60
check_eq "main ends before the offset: timestamps 0..59" "$(pts_list)" "$(seq_list 0 59)"
check_eq "main ends before the offset: frame 10 shows main's last frame" \
    "$(crc_at "$WORK/out.crc" 10)" "$(crc_at "$WORK/main.crc" 9)"

# main ends during the transition: its last frame is held
run "$MAIN:d=0.6[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "main ends mid-transition: 62 frames" "$(frames)" 62
check_eq "main ends mid-transition: timestamps 0..61" "$(pts_list)" "$(seq_list 0 61)"
check_eq "main ends mid-transition: second passes after" \
    "$(crc_at "$WORK/out.crc" 61)" "$(crc_at "$WORK/second.crc" 49)"

# second ends during the transition: held until the end, the p = 1 frame
# (all second) included, then the output ends
run "$MAIN:d=2[a];$SECOND:d=0.2[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "second ends mid-transition: 23 frames" "$(frames)" 23
check_eq "second ends mid-transition: timestamps 0..22" "$(pts_list)" "$(seq_list 0 22)"
check_eq "second ends mid-transition: the last frame is second's last, held" \
    "$(crc_at "$WORK/out.crc" 22)" "$(crc_at "$WORK/second.crc" 4)"

# the same as a normal run's first 38 frames, which end with the completed wipe
run "$MAIN:d=2[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=1"
head -n 37 "$WORK/out.crc" > "$WORK/normal.crc"
run "$MAIN:d=2[a];$SECOND:d=0.4[b];[a][b]polaroverture=offset=0.48:duration=1"
check_eq "second of 0.4 s, duration 1: 38 frames, ending at p = 1" "$(frames)" 38
check_eq "second of 0.4 s, duration 1: the first 37 as a normal run's" \
    "$(head -n 37 "$WORK/out.crc")" "$(cat "$WORK/normal.crc")"
check_eq "second of 0.4 s, duration 1: the p = 1 frame is second's last" \
    "$(crc_at "$WORK/out.crc" 37)" "$(crc_at "$WORK/second.crc" 9)"

# both end during the transition: both held, the transition completes
run "$MAIN:d=0.56[a];$SECOND:d=0.08[b];[a][b]polaroverture=offset=0.48:duration=0.4"
check_eq "both end mid-transition: 23 frames" "$(frames)" 23
check_eq "both end mid-transition: timestamps 0..22" "$(pts_list)" "$(seq_list 0 22)"
check_eq "both end mid-transition: the p = 1 frame is second's last" \
    "$(crc_at "$WORK/out.crc" 22)" "$(crc_at "$WORK/second.crc" 1)"

# different frame rates and time bases, which xfade refuses: main 25 fps in
# 1/25, second 50 fps in 1/1000; the output uses 1/1000, exact for both
G="$MAIN:d=2[a];smptehdbars=s=$S:r=50:d=2,settb=1/1000[b];[a][b]"
run "${G}polaroverture=offset=0.48:duration=0.4"
check_eq "25 + 50 fps: 12 main, 10 blended, 80 second frames" "$(frames)" 102
# the output has the faster rate, 50 fps, whose inverse ffmpeg encodes in
check_eq "25 + 50 fps: main's timestamps every 40 ms, then second's every 20 ms (in 1/50)" \
    "$(pts_list)" "$(seq_list 0 2 42)$(seq_list 44 1 123)"
check_eq "25 + 50 fps: encoded in 1/50, the faster input's rate" \
    "$(ff -filter_complex "${G}polaroverture=offset=0.48:duration=0.4" -f framecrc - | sed -n 's/^#tb 0: //p')" "1/50"
check "25 + 50 fps: the filter's own time base is 1/1000, exact for both" sh -c \
    '"$0" -nostdin -hide_banner -loglevel verbose -filter_complex "$1polaroverture=offset=0.48:duration=0.4" -f null - 2>&1 |
     grep -q "polaroverture.* time base 1/1000,"' "$FFMPEG" "$G"
if ff -filter_complex "${G}xfade=offset=0.48:duration=0.4" -f null - 2>/dev/null; then
    notok "xfade refuses the same inputs"
else
    ok "xfade refuses the same inputs"
fi

# properties come from main; a difference is a warning
warn=$("$FFMPEG" -nostdin -hide_banner -loglevel warning -filter_complex \
       "$MAIN:d=0.4[a];$SECOND:d=0.4,setsar=2[b];[a][b]polaroverture=duration=0.2" -f null - 2>&1)
check "differing sample aspect ratio: a warning" sh -c 'echo "$0" | grep -q "The inputs differ in color range"' "$warn"

# a mid-stream size change is an error, not a crash
out=$("$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex \
      "$MAIN:d=1[a];$SECOND:d=1,scale=w='if(gte(t,0.2),32,64)':h=48:eval=frame[b];[a][b]polaroverture=duration=0.5" -f null - 2>&1)
rc=$?
if [ "$(ff_major)" = 5 ]; then
    # FFmpeg 5.1's ffmpeg reports a filter's error and ends with status 0
    check "mid-stream size change: ffmpeg reports the filter's error" \
        sh -c 'echo "$0" | grep -q "Error while filtering: Invalid argument"' "$out"
else
    check "mid-stream size change: a clean failure (exit status $rc)" failed_cleanly $rc
fi
check "mid-stream size change: the error says so" sh -c 'echo "$0" | grep -q "The second input changed size from 64x48 to 32x48 mid-stream"' "$out"

# pairing: each blended frame takes the second input's frame at the same
# time since the start; with reach 1000 all of B shows at any p > 0, so
# blended frame k (40 ms apart) is the 50 fps second input's frame 2k
crc_of "testsrc2=s=$S:r=50:d=2" > "$WORK/second50.crc"
run "$MAIN:d=2[a];testsrc2=s=$S:r=50:d=2,setpts=PTS+37[b];[a][b]polaroverture=curve=circle:reach=1000:offset=0.48:duration=0.4"
paired=1
for k in 1 2 3 4 5 6 7 8 9; do
    [ "$(crc_at "$WORK/out.crc" $((12 + k)))" = "$(crc_at "$WORK/second50.crc" $((2 * k)))" ] || paired=0
done
check_eq "25 + 50 fps: blended frame k shows the second input's frame 2k" $paired 1
