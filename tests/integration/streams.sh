# Real stream conditions: properties that change mid-stream, graph rebuilds,
# timestamp jumps and huge values, live alignment (align=pts) and memory.
. "$TOP/tests/integration/lib.sh"

S=64x48
MAIN="testsrc2=s=$S:r=25"
SECOND="smptehdbars=s=$S:r=25"

# ffl LOG ARGS...: like ff, with warnings kept in LOG
ffl() {
    log=$1
    shift
    timeout 120 "$FFMPEG" -nostdin -y -hide_banner -loglevel warning "$@" 2>"$log"
}
crc_warn() {   # crc_warn LOG GRAPH: "pts crc" lines, warnings in LOG
    ffl "$1" -filter_complex "$2" -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }'
}
pts_of() { cut -d' ' -f1 "$1" | tr '\n' ' '; }
crcs_of() { cut -d' ' -f2 "$1" | tr '\n' ' '; }
increasing() { awk 'NR > 1 && $1 <= last { bad = 1 } { last = $1 } END { exit bad }' "$1"; }
has() { grep -qF -- "$2" "$1"; }

# --- a pixel format change mid-stream (JPEGs 4:4:4, then 4:2:0) with
# -reinit_filter 0 reaches the filter: a clear error, not a crash
mkdir -p "$WORK/jpg"
for i in $(seq 1 50); do
    if [ "$i" -le 25 ]; then f=yuvj444p; else f=yuvj420p; fi
    cp "$TOP/tests/data/$f.jpg" "$WORK/jpg/$(printf %04d "$i").jpg"
done
ffl "$WORK/fmt.log" -reinit_filter 0 -framerate 25 -i "$WORK/jpg/%04d.jpg" \
    -f lavfi -i "testsrc=s=$S:r=25:d=3,format=yuvj444p" \
    -filter_complex "[0:v][1:v]polaroverture=offset=0.5:duration=1" -f null -
rc=$?
check "format change mid-stream: a clean failure (exit status $rc)" failed_cleanly $rc
check "format change mid-stream: the error names both formats and the fix" has "$WORK/fmt.log" \
    "The main input changed pixel format from yuvj444p to yuvj420p mid-stream; convert it before this filter (scale,format=yuvj444p) to keep it constant"
ffl "$WORK/fmt-fixed.log" -reinit_filter 0 -framerate 25 -i "$WORK/jpg/%04d.jpg" \
    -f lavfi -i "testsrc=s=$S:r=25:d=3,format=yuvj444p" \
    -filter_complex "[0:v]scale,format=yuvj444p[a];[a][1:v]polaroverture=offset=0.5:duration=1" \
    -f framecrc "$WORK/fmt-fixed.crc"
# offset 0.5 s is 12.5 frames: 13 main frames, 25 blended, 50 second
check_eq "format change with scale,format before the filter: all 88 frames" \
    "$?:$(grep -c '^0,' "$WORK/fmt-fixed.crc")" "0:88"

# --- ffmpeg rebuilds the graph when the second input changes size after the
# transition (640x360 PNGs, 320x180 from frame 100): the first instance had
# closed the main input; the run must end, not wait for it forever
mkdir -p "$WORK/png"
ff -f lavfi -i testsrc2=s=160x90:r=25:d=4 -start_number 1 "$WORK/png/%04d.png"
ff -f lavfi -i testsrc=s=80x44:r=25:d=2 -start_number 101 "$WORK/png/%04d.png"
ffl "$WORK/rebuild.log" -f lavfi -i "testsrc2=s=160x90:r=25:d=8" -framerate 25 -i "$WORK/png/%04d.png" \
    -filter_complex "[0:v]format=yuv420p[a];[1:v]scale=160:90,format=yuv420p[b];[a][b]polaroverture=offset=1:duration=1" \
    -f framecrc "$WORK/rebuild.crc"
rc=$?
check_eq "graph rebuilt after the transition: the run ends (exit status)" $rc 0
check "graph rebuilt after the transition: the restarted timeline is warned about" has "$WORK/rebuild.log" \
    "The second input starts at 4.000 s. If ffmpeg reconfigured the filter graph because an input changed size or format, the transition's timeline starts over here: keep the inputs constant with -reinit_filter 0 and scale,format filters before this one"
# the main input scaled, its size changing before the transition
ffl "$WORK/rebuild-main.log" -framerate 25 -i "$WORK/png/%04d.png" -f lavfi -i "testsrc2=s=160x90:r=25:d=8" \
    -filter_complex "[0:v]scale=160:90,format=yuv420p[a];[1:v]format=yuv420p[b];[a][b]polaroverture=offset=5:duration=0.5" \
    -f null -
check "graph rebuilt before the transition: warned about" has "$WORK/rebuild-main.log" \
    "The main input starts at 4.000 s. If ffmpeg reconfigured the filter graph"
# a graph that keeps its inputs constant is not rebuilt: exact output
ffl "$WORK/noreinit.log" -f lavfi -i "testsrc2=s=160x90:r=25:d=8" -reinit_filter 0 -framerate 25 -i "$WORK/png/%04d.png" \
    -filter_complex "[0:v]format=yuv420p[a];[1:v]scale=160:90,format=yuv420p[b];[a][b]polaroverture=offset=1:duration=1" \
    -f framecrc "$WORK/noreinit.crc"
check_eq "-reinit_filter 0 and scale: 25 main, 25 blended, 125 second frames, no restart warning" \
    "$?:$(grep -c '^0,' "$WORK/noreinit.crc"):$(grep -c 'polaroverture.*timeline starts over' "$WORK/noreinit.log")" "0:175:0"

# --- timestamps beyond what the output time base can hold (1/1000000000,
# the inputs' own)
for opt in offset duration; do
    ffl "$WORK/huge.log" -filter_complex \
        "$MAIN:d=2,settb=1/1000000000[a];$SECOND:d=2,settb=1/1000000000[b];[a][b]polaroverture=$opt=10000000000" -f null -
    rc=$?
    check "$opt=10000000000 s at 1/1000000000: a clean failure" failed_cleanly $rc
    check "$opt=10000000000 s at 1/1000000000: the error names the limit" has "$WORK/huge.log" \
        "Invalid $opt 1e+10 s: in the output time base 1/1000000000 it must be at most 1.15292e+09 s"
done
crc_warn "$WORK/huge.log" "$MAIN:d=2[a];$SECOND:d=2[b];[a][b]polaroverture=offset=10000000000:duration=0.4" > "$WORK/huge.crc"
check_eq "offset=10000000000 s at 1/25: the transition at main's end, 50 + 10 + 40 frames" \
    "$(wc -l < "$WORK/huge.crc" | tr -d ' ')" 100

# --- timestamp jumps: logged, output timestamps increasing, no frame lost,
# the transition not turned into a cut
G="$MAIN:d=2[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.4"
crc_warn "$WORK/j.log" "$G" > "$WORK/nojump.crc"
crc_warn "$WORK/jf.log" "$MAIN:d=2,setpts='PTS+100*gte(N\,5)'[a];$SECOND:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.4" \
    > "$WORK/jf.crc"
check "main jumps +100 ticks before the transition: logged" has "$WORK/jf.log" \
    "The main input's timestamps jump forward by 4.000 s at 0.160 s; the jump does not count as time of the transition"
check_eq "main jumps +100 ticks before the transition: the same 62 frames, transition included" \
    "$(crcs_of "$WORK/jf.crc")" "$(crcs_of "$WORK/nojump.crc")"
check_eq "main jumps +100 ticks before the transition: timestamps keep the jump" \
    "$(pts_of "$WORK/jf.crc")" "$(seq 0 4 | tr '\n' ' ')$(seq 105 161 | tr '\n' ' ')"

G="$SECOND:d=6[b];[a][b]polaroverture=offset=4:duration=4"
crc_warn "$WORK/j.log" "$MAIN:d=6[a];$G" > "$WORK/nojump.crc"
crc_warn "$WORK/jb.log" "$MAIN:d=6,setpts='PTS-100*gte(N\,115)'[a];$G" > "$WORK/jb.crc"
check "main jumps -100 ticks mid-transition: logged" has "$WORK/jb.log" \
    "The main input's timestamps go back by 4.000 s at 4.560 s; its frames are moved on to follow the previous one"
check_eq "main jumps -100 ticks mid-transition: every frame, as without the jump" \
    "$(cat "$WORK/jb.crc")" "$(cat "$WORK/nojump.crc")"
check "main jumps -100 ticks mid-transition: timestamps increase" increasing "$WORK/jb.crc"

G="$MAIN:d=2[a];$SECOND:d=2"
crc_warn "$WORK/j.log" "$G[b];[a][b]polaroverture=offset=0.48:duration=0.4" > "$WORK/nojump.crc"
crc_warn "$WORK/js.log" "$G,setpts='PTS-25*gte(N\,30)'[b];[a][b]polaroverture=offset=0.48:duration=0.4" > "$WORK/js.crc"
check "second jumps -25 ticks after the transition: logged" has "$WORK/js.log" \
    "The second input's timestamps go back by 1.000 s at 1.160 s"
check_eq "second jumps -25 ticks after the transition: all 40 of its frames, as without the jump" \
    "$(cat "$WORK/js.crc")" "$(cat "$WORK/nojump.crc")"

# --- align=pts: the second input is a processed copy of the main one
# (split), paired by timestamp; frames before the transition are dropped
COPY="$MAIN:d=4,split[m][c];[c]hflip[h];[m][h]"
crc_warn "$WORK/pts.log" "${COPY}polaroverture=offset=2:duration=0.4:align=pts" > "$WORK/pts.crc"
crc_of "$MAIN:d=4,hflip" > "$WORK/flipped.crc"
crc_of "$MAIN:d=4" > "$WORK/main.crc"
check_eq "align=pts: 50 main, 10 blended, 40 copy frames, timestamps 0..99" \
    "$(pts_of "$WORK/pts.crc")" "$(seq 0 99 | tr '\n' ' ')"
check_eq "align=pts: after the transition each frame is the copy at the same time" \
    "$(sed -n '61,100p' "$WORK/pts.crc")" "$(sed -n '61,100p' "$WORK/flipped.crc")"
check_eq "align=pts: before it, main unchanged" "$(sed -n '1,50p' "$WORK/pts.crc")" "$(sed -n '1,50p' "$WORK/main.crc")"
# the blends pair equal times: the same as two independent sources in step
crc_of "$MAIN:d=4[m];$MAIN:d=4,hflip,trim=start=2,setpts=PTS-STARTPTS[h];[m][h]polaroverture=offset=2:duration=0.4" \
    > "$WORK/start.crc"
check_eq "align=pts: blends pair main and copy frames of the same time" \
    "$(sed -n '51,60p' "$WORK/pts.crc")" "$(sed -n '51,60p' "$WORK/start.crc")"
check_eq "align=pts: no queue warning" "$(cat "$WORK/pts.log")" ""
crc_warn "$WORK/startmode.log" "${COPY}polaroverture=offset=2:duration=0.4" > "$WORK/startmode.crc"
check_eq "align=start with a copy: the copy starts over at the transition (xfade's rule)" \
    "$(sed -n '61p' "$WORK/startmode.crc" | cut -d' ' -f2)" "$(sed -n '11p' "$WORK/flipped.crc" | cut -d' ' -f2)"

# memory over long waits: the copy waits 250 or 1500 frames of 320x240
rss() {   # rss MODE FRAMES: peak KB
    /usr/bin/time -f '%M' -o "$WORK/rss" timeout 300 "$FFMPEG" -nostdin -hide_banner -loglevel warning \
        -filter_complex "testsrc2=s=320x240:r=25,trim=end_frame=$(($2 + 50)),split[m][c];[c]hflip[h];[m][h]polaroverture=offset=$(($2 / 25)):duration=1:align=$1" \
        -f null - 2>"$WORK/rss-$1.log"
    tail -n 1 "$WORK/rss"
}
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "memory bounds # SKIP under sanitizers (their own allocator)"
else
    short=$(rss pts 250) long=$(rss pts 1500)
    check "align=pts: memory bounded: 1500 frames waited use at most 8 MB more than 250 ($short KB, $long KB)" \
        test $((long - short)) -le 8192
    short=$(rss start 250) long=$(rss start 1500)
    check "align=start: the copy's queue is what grows ($short KB, $long KB)" test $((long - short)) -ge 100000
    check "align=start: a growing queue is warned about, naming align=pts" has "$WORK/rss-start.log" \
        "of the second input are queued for the transition and the queue grows with the wait; for a live feed or a copy of the main input use align=pts"
fi

# a live start in align=pts: offset=-1 and the start command
printf '%s\n' "1.2 polaroverture start;" > "$WORK/cmds.txt"
crc_warn "$WORK/ptsstart.log" "$MAIN:d=4,sendcmd=f=$WORK/cmds.txt,split[m][c];[c]hflip[h];[m][h]polaroverture=offset=-1:duration=0.4:align=pts" \
    > "$WORK/ptsstart.crc"
check_eq "align=pts with start at 1.2 s: 31 main, 10 blended, then the copy from 41, timestamps 0..99" \
    "$(pts_of "$WORK/ptsstart.crc")" "$(seq 0 99 | tr '\n' ' ')"
check_eq "align=pts with start: the copy's own frames after the transition" \
    "$(sed -n '42,100p' "$WORK/ptsstart.crc")" "$(sed -n '42,100p' "$WORK/flipped.crc")"

# a backward jump of the second input during the transition: its frames are
# moved on to follow, so the output is that of the input without the jump
# (the next frame was compared by its timestamp before the move, and the
# second input paired one frame late; main at 50 fps looks between frames)
for align in start pts; do
    smooth=$(crc_of "testsrc2=s=$S:r=50:d=3[a];testsrc=s=$S:r=25:d=3[b];[a][b]polaroverture=duration=1.6:align=$align")
    jumped=$(crc_of "testsrc2=s=$S:r=50:d=3[a];testsrc=s=$S:r=25:d=3,settb=1/25,setpts='if(gte(N,10),PTS-5,PTS)'[b];[a][b]polaroverture=duration=1.6:align=$align")
    check_eq "align=$align: a second input that jumps back mid-transition pairs as without the jump" "$jumped" "$smooth"
done
