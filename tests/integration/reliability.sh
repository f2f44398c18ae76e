# What a hostile probe found: far start points, held frames made faster
# than the output takes them, command floods, slow curves.
. "$TOP/tests/integration/lib.sh"

S=64x48
G="testsrc2=s=$S:r=25:d=0.6[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]"

# --- a start point of any finite magnitude: 2.1e34 to 3.4e38 crashed (the
# direction of a sample overflowed to +inf and indexed the curve's table at
# INT_MIN); far away, nothing switches before p = 1, which is warned about
main_crcs=$(crc_of "testsrc2=s=$S:r=25:d=0.6" | head -n 5 | cut -d' ' -f2 | tr '\n' ' ')
for x0 in 2.2e34 -1e35 3.3e38 -3.5e38 1e300; do
    out=$(ff -loglevel warning -filter_complex "${G}polaroverture=x0=$x0:duration=0.2" -bitexact -f framecrc - 2>&1)
    rc=$?
    check_eq "x0=$x0: exit status 0, 15 frames" "$rc:$(echo "$out" | grep -c '^0,')" "0:15"
    check "x0=$x0: nothing switches before p = 1, which is warned about" sh -c \
        'echo "$0" | grep -q "Nothing switches before the transition ends"' "$out"
    got=$(echo "$out" | awk -F', *' '/^0,/ { print $6 }' | head -n 5 | tr '\n' ' ')
    check_eq "x0=$x0: the transition's frames before p = 1 are the main input's" "$got" "$main_crcs"
done
for graph in "${G}polaroverture=y0=-1e37:softness=0.5:spin=2" "${G}polaroverture=x0=1e35:transition=fade" \
             "${G}polaroverture=x0=1e35:timing=area:softness=0.3" "polarmask=s=$S:d=0.08:x0=1e35:y0=-2e36:timing=area"; do
    ff -filter_complex "$graph" -f null -
    check_eq "${graph##*]}: exit status 0" $? 0
done
printf '%s\n' "0.2 polaroverture x0 1e35;" "0.3 polaroverture y0 -3e38;" > "$WORK/far.cmd"
n=$(ff -filter_complex "testsrc2=s=$S:r=25:d=0.6,sendcmd=f=$WORK/far.cmd[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]polaroverture=duration=0.4" \
       -f framecrc - | grep -c '^0,')
check_eq "x0 1e35 as a runtime command: the stream goes on (exit status, frames)" "$?:$n" "0:15"

# --- held frames as the output takes them: both inputs ending before a long
# transition made held frames without bound (630 MB for two 1 s inputs and
# duration=100; duration=1e9 was killed at 24 GB, -frames:v ignored)
# (inputs from files: ffmpeg's own sources within the graph are pulled by
# the output, files' frames are pushed)
ff -f lavfi -i testsrc2=s=320x240:r=25:d=1 -c:v mpeg4 "$WORK/one.mp4"
ff -f lavfi -i smptehdbars=s=320x240:r=25:d=1 -c:v mpeg4 "$WORK/two.mp4"
start=$(date +%s)
# (ASan reserves terabytes of address space: no limit under sanitizers,
# where the next check's peak RSS is the bound)
vlimit=4000000
[ -z "${POLAROVERTURE_SANITIZED:-}" ] || vlimit=unlimited
n=$( (ulimit -v $vlimit; ff -i "$WORK/one.mp4" -i "$WORK/two.mp4" -filter_complex "polaroverture=duration=1000000000" \
     -frames:v 40 -f framecrc -) | grep -c '^0,')
rc=$?
took=$(( $(date +%s) - start ))
check_eq "duration=1e9 s with both inputs ended: -frames:v 40 ends the run (frames)" "$n" "40"
check "and at once (in $took s)" test "$took" -le 20
# peak RSS of a run in KB (GNU time)
peak_kb() {
    /usr/bin/time -f %M -o "$WORK/rss" "$FFMPEG" -nostdin -hide_banner -loglevel error \
        -i "$WORK/one.mp4" -i "$WORK/two.mp4" -filter_complex "$1" -f null - && tail -n 1 "$WORK/rss"
}
short=$(peak_kb "polaroverture=duration=2")
long=$(peak_kb "polaroverture=duration=100")
check "duration=100 (2475 held frames) in the memory of duration=2 ($long KB, $short KB)" \
    test "$long" -le $((short + 20480))

# --- commands that arrive before the next frame cost one build: a flood of
# zmq commands rebuilt the masks for each (0.66x at 1080p)
{
    printf '0.28 '
    for i in $(seq 1 60); do printf 'polaroverture x0 %d, ' "$i"; done
    printf 'polaroverture y0 7, polaroverture curve rose3, polaroverture reach 0.8;\n'
} > "$WORK/flood.cmd"
fl="testsrc2=s=$S:r=25:d=0.6,sendcmd=f=$WORK/flood.cmd[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]polaroverture=duration=0.4"
builds=$("$FFMPEG" -nostdin -hide_banner -loglevel debug -filter_complex "$fl" -f null - 2>&1 | grep -c "Masks built")
check_eq "63 commands before one frame: one build, after the first one" "$builds" 2
# and the frames are those of the last values
one="testsrc2=s=$S:r=25:d=0.6,sendcmd=c='0.28 polaroverture x0 60, polaroverture y0 7, polaroverture curve rose3, polaroverture reach 0.8'[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]polaroverture=duration=0.4"
check_eq "after the flood, the frames of its last values" "$(crc_of "$fl")" "$(crc_of "$one")"

# --- a curve's cost is bounded: while(), taylor() and root() are refused,
# and so is a curve of more than 64 operations, by its text, before any
# sample (one took 92 s, deaf to Ctrl-C, before; expressions.sh has more)
out=$(ff -filter_complex "${G}polaroverture=curve=while(1\,1)" -f null - 2>&1)
rc=$?
check "while() in a curve: a clean error (exit status $rc)" failed_cleanly $rc
check "while() in a curve: the error says why" sh -c 'echo "$0" | grep -qF "Invalid curve '"'"'while(1,1)'"'"': while() is not allowed in a curve, whose 131074 samples must take a bounded time"' "$out"
# 4096 sines and cosines an evaluation (a balanced sum: FFmpeg 9.0 parses
# at most 100 levels): some 15 s for the 65537 samples
slow=$(awk 'function sum(k) { return k ? "(" sum(k - 1) "+" sum(k - 1) ")" : "sin(theta)*cos(theta)" }
            BEGIN { printf "%s*0+cos(theta)", sum(12) }')
printf '%s' "${G}polaroverture=curve=$slow" > "$WORK/slow.graph"
if [ "$(ff_major)" -ge 8 ]; then script="-/filter_complex $WORK/slow.graph"; else script="-filter_complex_script $WORK/slow.graph"; fi
start=$(date +%s)
ff $script -f null - 2>"$WORK/slow.log"
rc=$?
took=$(( $(date +%s) - start ))
check "a curve too slow to sample: a clean error (exit status $rc)" failed_cleanly $rc
check "a curve too slow to sample: said so" grep -q "Invalid curve '.*': at most 64 operations are allowed, and it has 24580 " "$WORK/slow.log"
check "a curve too slow to sample: refused within 4 s (in $took s)" test "$took" -le 4
# as a command: the stream goes on with the shape it had
printf '0.2 polaroverture curve %s;\n' "$slow" > "$WORK/slow.cmd"
ff -filter_complex "testsrc2=s=$S:r=25:d=0.6,sendcmd=f=$WORK/slow.cmd[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]polaroverture=duration=0.4" \
    -bitexact -f framecrc "$WORK/slow.crc" 2>"$WORK/slow-cmd.log"
rc=$?
check_eq "a slow curve as a command: the stream goes on (exit status, frames)" "$rc:$(grep -c '^0,' "$WORK/slow.crc")" "0:15"
check "a slow curve as a command: the previous shape is kept, and said so" \
    grep -q "Command 'curve .*' refused (Invalid argument); the previous value is kept" "$WORK/slow-cmd.log"
check_eq "a slow curve as a command: the frames of the shape before" \
    "$(awk -F', *' '/^0,/ { print $2, $6 }' "$WORK/slow.crc")" "$(crc_of "${G}polaroverture=duration=0.4")"
