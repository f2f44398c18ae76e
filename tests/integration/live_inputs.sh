# Live inputs into one filtergraph: a camera that stalls holds back no
# other. Three cameras in real time into polarswitch, input 0 shown: two
# -re sources, and a FIFO that another ffmpeg writes in real time and that
# is stopped (SIGSTOP) for 3 s. With -live_input on every input the shown
# camera's frames keep coming through the stall; without it, ffmpeg reads
# only the input the graph asked for last (the stalled one) and holds the
# others back, and the output stops with it (doc/live-scheduling.md). The
# wall-clock arrival of each output frame gives the gaps; both runs go
# side by side and their figures are printed.
. "$TOP/tests/integration/lib.sh"

if ! "$FFMPEG" -hide_banner -h full 2>/dev/null | grep -q '^-live_input '; then
    ok "a stalled live input holds back no other # SKIP: this ffmpeg has no -live_input (patches/*/fftools-live-input.patch: 7.1 and 8.0+)"
    exit 0
fi
cd "$WORK" || exit 1

cam0="testsrc2=s=160x120:r=25:d=8"
# each line prefixed with its arrival time, in microseconds
stamp() {
    LC_ALL=C bash -c 'while IFS= read -r l; do printf "%s %s\n" "${EPOCHREALTIME/./}" "$l"; done'
}

# mix NAME OPTS0 OPTS: the mix, OPTS0 before input 0 and OPTS before the
# others, camera 2 stopped from 3 s to 6 s; NAME.out: the output's framecrc lines, NAME.err: camera 2's
# frames entering the graph (showinfo), both stamped
mix() {
    mkfifo "$1.cam2" "$1.log"
    "$FFMPEG" -nostdin -y -hide_banner -loglevel error -re -f lavfi -i "$cam0" \
        -f rawvideo -pix_fmt yuv420p "$1.cam2" &
    feeder=$!
    stamp < "$1.log" > "$1.err" &
    timeout 60 "$FFMPEG" -nostdin -hide_banner -loglevel info \
        $2 -re -f lavfi -i "$cam0" $3 -re -f lavfi -i "smptehdbars=s=160x120:r=25:d=8" \
        $3 -f rawvideo -pix_fmt yuv420p -s 160x120 -framerate 25 -i "$1.cam2" \
        -filter_complex "[2:v]showinfo[c2];[0:v][1:v][c2]polarswitch=inputs=3" \
        -flush_packets 1 -f framecrc - 2>"$1.log" | stamp > "$1.out" &
    mixer=$!
    sleep 3
    kill -STOP $feeder
    sleep 3
    kill -CONT $feeder
    wait $mixer
    # (one that never got a reader, if the mixer failed)
    kill -KILL $feeder 2>/dev/null
    wait
}
mix live -live_input -live_input &
# input 0 shown but not live (a slate, say): the live camera that stalls
# does not keep the graph from asking for it
mix slate "" -live_input &
mix plain "" "" &
wait

# gap FILE: the longest time between two consecutive frames of the first
# 200 of FILE (stamped framecrc lines, or showinfo lines), in seconds
frames() { grep -E "$2" "$1" | head -n 200; }
gap() {
    frames "$1" "$2" | awk '{ t = $1 / 1e6; if (NR > 1 && t - l > g) g = t - l; l = t }
                            END { printf "%.3f", g }'
}
out='^[0-9]+ 0, '
in2='^[0-9]+ \[Parsed_showinfo_0 .* n: '
live_gap=$(gap live.out "$out") slate_gap=$(gap slate.out "$out") plain_gap=$(gap plain.out "$out")
stall=$(gap live.err "$in2")
echo "# longest wait between output frames: $live_gap s with -live_input," \
     "$slate_gap s with it on the cameras only, $plain_gap s without"
echo "# longest wait between camera 2's frames into the graph: $stall s with -live_input," \
     "$(gap slate.err "$in2") s with it on the cameras only, $(gap plain.err "$in2") s without"

# the shown camera's 200 frames, every one in order, in both runs
want=$(crc_of "$cam0" | tr '\n' ' ')
for run in live slate plain; do
    check_eq "$run: the output shows camera 0's 200 frames in order" \
        "$(frames $run.out "$out" | awk -F', *' '{ print $2, $6 }' | tr '\n' ' ')" "$want"
done
check "camera 2 did stall: no frame of it for 2 s or more ($stall s)" \
    awk -v g="$stall" 'BEGIN { exit !(g >= 2) }'
check "with -live_input, the shown camera's frames kept arriving through the stall (longest wait $live_gap s, under 1 s)" \
    awk -v g="$live_gap" 'BEGIN { exit !(g > 0 && g < 1) }'
check "with -live_input on cameras 1 and 2 only, input 0's frames kept arriving (longest wait $slate_gap s, under 1 s)" \
    awk -v g="$slate_gap" 'BEGIN { exit !(g > 0 && g < 1) }'
check "without it, the output stopped for the stalled camera it does not show (longest wait $plain_gap s, 2 s or more)" \
    awk -v g="$plain_gap" 'BEGIN { exit !(g >= 2) }'
