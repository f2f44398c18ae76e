# The operator's side of polarswitch (SPEC 7.2): preview, takes without an
# input, the tally in each frame's metadata, and the status reply through
# zmq in a live run.
. "$TOP/tests/integration/lib.sh"

cd "$WORK" || exit 1
three() {   # CMDS: three 64x48 sources, 3 s, the commands by sendcmd
    echo "testsrc2=s=64x48:r=25:d=3,sendcmd=c='$1'[a];smptehdbars=s=64x48:r=25:d=3[b];color=c=red:s=64x48:r=25:d=3[c];[a][b][c]polarswitch=inputs=3:duration=0.4"
}

# --- preview 2 at 0.5 s, a switch without an input at 1 s (to 2, 0 the
# preview then), a cut without one at 2 s (back to 0): frame by frame, the
# tally read by the metadata filter (which the minimal builds lack: there
# live_api reads it)
if ! "$FFMPEG" -hide_banner -filters 2>/dev/null | grep -q " metadata "; then
    ok "the tally of a sendcmd run # SKIP: this build has no metadata filter"
else
ff -filter_complex "$(three '0.5 polarswitch preview 2; 1 polarswitch switch; 2 polarswitch cut'),metadata=mode=print:file=tally.txt" \
    -f framecrc take.crc
check_eq "switch and cut without an input: exit status, 75 frames" "$?:$(grep -c '^0,' take.crc)" "0:75"
# each frame's tally as "program preview transition"
awk -F= '/^frame:/ { if (t != "") print t; t = "" }
         /polarswitch.program/ { t = $2 } /polarswitch.preview/ { t = t " " $2 }
         /polarswitch.transition/ { t = t " " $2 } END { print t }' tally.txt | uniq -c |
    awk '{ printf "%s%d x %s %s %s", (NR > 1 ? ", " : ""), $1, $2, $3, $4 }' > runs.txt
check_eq "the tally: 13 frames 0 (preview 1), 12 0 (preview 2), a transition 0>2 of 10, 16 on 2, 24 on 0 (the cut at 2 s comes with input 0's frame at 2 s, after input 2's)" \
    "$(cat runs.txt)" "13 x 0 1 none, 12 x 0 2 none, 10 x 0 0 0>2, 16 x 2 0 none, 24 x 0 2 none"
check_eq "the progress: 0 to 0.9 in steps of 0.1 over the transition" \
    "$(grep -o 'polarswitch.progress=[0-9.]*' tally.txt | sed -n '26,35p' | cut -d= -f2 | tr '\n' ' ')" \
    "0.000000 0.100000 0.200000 0.300000 0.400000 0.500000 0.600000 0.700000 0.800000 0.900000 "
# the same frames as the takes with their inputs
ff -filter_complex "$(three '1 polarswitch switch 2; 2 polarswitch cut 0')" -f framecrc named.crc
check_eq "the frames are those of switch 2 and cut 0" "$(grep '^0,' take.crc | md5sum)" "$(grep '^0,' named.crc | md5sum)"
fi

# --- live: the status through zmq while the mix runs in real time
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
timeout --foreground 60 "$FFMPEG" -nostdin -hide_banner -loglevel error \
    -re -f lavfi -i testsrc2=s=64x48:r=25:d=20 -re -f lavfi -i smptehdbars=s=64x48:r=25:d=20 \
    -filter_complex "[0:v][1:v]polarswitch=duration=0.4,zmq=b=tcp\\\\://127.0.0.1\\\\:$port" -f null - 2>live.log &
live=$!
trap 'kill $live 2>/dev/null' EXIT
zmq() { echo "polarswitch $1" | timeout 10 "$BUILD/bin/zmqsend" -b "tcp://127.0.0.1:$port" 2>&1; }
sleep 1.5
reply=$(zmq status)
fields() {  # a status reply: its code, then the fields the test knows
    printf '%s\n' "$1" | python3 -c '
import json, sys
lines = sys.stdin.read().split("\n", 1)
s = json.loads(lines[1])
t = s["transition"]
print(lines[0], s["program"], s["preview"], "none" if t is None else "%d>%d" % (t["from"], t["to"]),
      " ".join("%s/%s/%dx%d/%g/%s/%s" % (i["alive"], i["ended"], i["width"], i["height"], i["rate"],
                                      i["audio"], i["age"] is not None and 0 <= i["age"] < 1) for i in s["inputs"]))' 2>&1
}
check_eq "zmq status: one line of JSON, programme 0, preview 1, both inputs alive with a recent frame" \
    "$(fields "$reply")" "0 Success 0 1 none True/False/64x48/25/False/True True/False/64x48/25/False/True"
check_eq "zmq switch without an input" "$(zmq switch)" "0 Success"
sleep 1
check_eq "zmq status after it: programme 1, preview 0" \
    "$(fields "$(zmq status)" | cut -d' ' -f1-5)" "0 Success 1 0 none"
check_eq "zmq preview 5 of 2 inputs: refused with the reason" "$(zmq 'preview 5')" \
    "$(printf '%s\n%s' '22 Invalid argument' 'expected an input from 0 to 1')"
kill $live
wait $live
check_eq "the live mix ends at a TERM, as ffmpeg does (exit status)" $? 255
