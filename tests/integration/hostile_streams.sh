# Streams that attack the timeline: timestamps that would wrap the int64
# arithmetic, a bad frame on an input that is not shown, a graph that
# ffmpeg rebuilds under polarswitch, and doc/live.md's graph that keeps it.
. "$TOP/tests/integration/lib.sh"

S=64x48

# --- huge alternating timestamps: the timeline's shift after each jump
# back wrapped int64 (polaroverture's pts went from 9.0e18 to -7.4e18;
# polarswitch gave 10 frames, dropped the rest and exited 0)
huge="testsrc2=s=$S:r=25:d=2,setpts='1e18*if(mod(N,2),-1,1)'[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]"
for filter in "polaroverture=duration=0.4" "polarswitch=duration=0.4"; do
    ff -loglevel error -filter_complex "$huge$filter" -f null - 2>"$WORK/huge.log"
    rc=$?
    check "${filter%%=*}: timestamps of +-1e18 are refused (exit status $rc)" failed_while_filtering $rc
    case $filter in
        polaroverture*) who="The main input" ;;
        *) who="Input 0" ;;
    esac
    check_eq "${filter%%=*}: the error names the timestamp and the limit" \
        "$(grep -c "^\[.*$who's timestamp 1000000000000000000 (in 1/25) goes to 1.2e+17 s on the output, after its timestamps went back by 8e+16 s, beyond the limit of 4.61169e+16 s$" "$WORK/huge.log")" 1
done

# --- ffmpeg rebuilds the graph when an input changes size (PNGs of 160x90,
# 80x44 from frame 101, at 4 s): polarswitch starts over, showing map, and
# says so; doc/live.md's graph (-reinit_filter 0, scale, fps and format on
# each input) keeps it
mkdir -p "$WORK/png"
ff -f lavfi -i testsrc2=s=160x90:r=25:d=4 -start_number 1 "$WORK/png/%04d.png"
ff -f lavfi -i testsrc=s=80x44:r=25:d=2 -start_number 101 "$WORK/png/%04d.png"
ff -loglevel warning -f lavfi -i "smptehdbars=s=160x90:r=25:d=6" -framerate 25 -i "$WORK/png/%04d.png" \
    -filter_complex "[1:v]scale=160:90,format=yuv420p[c1];[0:v]format=yuv420p[c0];[c0][c1]polarswitch=map=1" \
    -f framecrc "$WORK/rebuild.crc" 2>"$WORK/rebuild.log"
check_eq "rebuilt graph: the run ends (exit status)" $? 0
check "rebuilt graph: polarswitch warns that the mix starts over" grep -q \
    "The output starts at [0-9.]* s, showing input 1. If ffmpeg reconfigured the filter graph because an input changed size or format, the mix starts over here: keep the inputs constant with -reinit_filter 0 and scale, fps and format filters on each input" \
    "$WORK/rebuild.log"

graph=$(sed -n "s/^ *-filter_complex '\(\[0:v\]scale=1280:720,fps=25.*\)' \\\\$/\1/p" "$TOP/doc/live.md")
check "doc/live.md has the graph for cameras that change size" test -n "$graph"
# this test's sizes, audio and zmq port (the rest as it is)
graph=$(printf '%s\n' "$graph" | sed 's/1280:720/160:90/g; s/5601/5671/')
ff -loglevel warning -reinit_filter 0 -f lavfi -i "smptehdbars=s=160x90:r=25:d=6" -f lavfi -i "sine=d=6" \
    -reinit_filter 0 -framerate 25 -i "$WORK/png/%04d.png" -f lavfi -i "sine=f=880:d=6" \
    -filter_complex "$(printf '%s\n' "$graph" | sed 's/\[1:a\]/[3:a]/; s/\[1:v\]/[2:v]/; s/\[0:a\]/[1:a]/')" \
    -map "[vz]" -map "[a]" -f framecrc "$WORK/kept.crc" 2>"$WORK/kept.log"
rc=$?
# (150 frames, one for each of camera 0's; 7.1's ffmpeg, which reads these
# inputs in another order, gives held frames after them)
n=$(grep -c '^0,' "$WORK/kept.crc")
check "doc/live.md's graph, a camera changing size: exit status $rc, $n frames (150 or more), no restart" \
    test "$rc:$(grep -c 'starts over' "$WORK/kept.log")" = "0:0" -a "$n" -ge 150
