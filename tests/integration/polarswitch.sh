# polarswitch through ffmpeg: what each input shows and when, timestamps,
# audio against video, masks built only for shape commands, zmq replies,
# errors, and memory over many inputs and a long stream.
. "$TOP/tests/integration/lib.sh"

S=96x64
# three inputs of one clock, told apart by their mean luma: testsrc2 as it
# is (about 78), negated (about 178) and dark (about 16)
SRC="testsrc2=s=$S:r=25:d=4,format=yuv420p"
three() {   # COMMANDS OPTIONS: the graph of three inputs
    echo "$SRC,sendcmd=c='$1',split=3[a][b][c];[b]negate[b2];[c]lut=y=val/3[c2];[a][b2][c2]polarswitch=inputs=3:$2"
}
# the mean luma of each output frame, rounded
lumas() {
    ff -filter_complex "$1" -f rawvideo -pix_fmt gray - |
        od -An -v -tu1 -w$((96 * 64)) | awk '{ s = 0; for (i = 1; i <= NF; i++) s += $i; printf "%d ", s / NF / 10 }'
}
class_at() {   # LUMAS FRAME: the input (a, b, c) a frame shows, or ? for a mix
    echo "$1" | awk -v n="$2" '{ v = $(n + 1); print (v <= 3 ? "c" : v >= 6 && v <= 9 ? "a" : v >= 16 && v <= 19 ? "b" : "?") }'
}

# --- switch, cut and switch back: which input each frame shows
L=$(lumas "$(three '1 polarswitch switch 1; 2 polarswitch cut 2; 3 polarswitch switch 0' duration=0.5:transition=fade)")
check_eq "100 frames for 4 s of input" "$(echo "$L" | wc -w | tr -d ' ')" 100
got=""
for n in 10 24 31 45 49 50 51 70 74 81 90 95; do got="$got$(class_at "$L" "$n")"; done
# 0-24 input 0; 25-37 the fade to input 1, shown until 49; input 2 from 50
# (the cut at 2 s); 75-87 the fade back; input 0 from 88
check_eq "switch 1 at 1 s, cut 2 at 2 s, switch 0 at 3 s: each frame from the right input" "$got" "aa?bbcccc?aa"

# --- timestamps: strictly increasing, continuing, one frame per frame of
# the shown input
G=$(three '0.5 polarswitch switch 1; 1.5 polarswitch cut 2; 2.5 polarswitch switch 1' duration=0.4)
check_eq "timestamps 0..99 across two switches and a cut" \
    "$(crc_of "$G" | cut -d' ' -f1 | tr '\n' ' ')" "$(seq 0 99 | tr '\n' ' ')"

# --- the masks: built at configuration, and again only for shape commands
builds() { "$FFMPEG" -nostdin -hide_banner -loglevel debug -filter_complex "$1" -f null - 2>&1 | grep -c "Masks built"; }
check_eq "three switches and a cut with one shape: the masks are built once" \
    "$(builds "$(three '0.5 polarswitch switch 1; 1.5 polarswitch switch 2; 2.2 polarswitch cut 0; 3 polarswitch switch 1' duration=0.4)")" 1
check_eq "a curve command between switches: one build more" \
    "$(builds "$(three '0.5 polarswitch switch 1; 1.2 polarswitch curve rose3; 1.5 polarswitch switch 2' duration=0.4)")" 2
# a shape command applies from the next switch, and to the running one
a=$(crc_of "$(three '1 polarswitch curve rose3; 1.5 polarswitch switch 1' duration=0.4)")
b=$(crc_of "$(three '1.5 polarswitch switch 1' duration=0.4:curve=rose3)")
check_eq "a curve set before a switch: its frames as with the option" "$a" "$b"

# --- refused commands: the reason in the log
log=$("$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex \
      "$(three '0.5 polarswitch switch 0; 0.6 polarswitch switch 3; 0.7 polarswitch switch 1; 0.8 polarswitch switch 2; 0.9 polarswitch cut x; 1 polarswitch speed 2; 1.1 polarswitch timing area' duration=1)" -f null - 2>&1)
for want in "Command 'switch 0' refused: input 0 is already shown" \
            "Command 'switch 3' refused: expected an input from 0 to 2" \
            "Command 'switch 2' refused: a transition from input 0 to 1 runs until 1.720 s" \
            "Command 'cut x' refused: expected an input from 0 to 2" \
            "Command 'speed 2' refused: no such command; the commands are switch, cut, preview, status, curve, x0, y0, reach, softness, easing, invert, spin" \
            "Command 'timing area' refused: this option cannot change at run time"; do
    check "refused: $want" sh -c 'echo "$0" | grep -qF "$1"' "$log" "$want"
done
# an input that has ended (input 1, 1 s long)
log=$("$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex \
      "$SRC,sendcmd=c='2 polarswitch switch 1',split[a][b];[b]trim=end=1[b1];[a][b1]polarswitch" -f null - 2>&1)
check "a switch to an input that has ended: refused, saying so" sh -c 'echo "$0" | grep -qF "Command '"'"'switch 1'"'"' refused: input 1 has ended"' "$log"

# --- errors at configuration
out=$(ff -filter_complex "testsrc2=s=64x48:d=1[a];testsrc2=s=80x48:d=1[b];[a][b]polarswitch" -f null - 2>&1)
check "inputs of other sizes: a clean failure naming both" sh -c \
    'echo "$0" | grep -qF "Input 1 is 80x48 but input 0 is 64x48: all inputs must have the same size (insert a scale filter)"' "$out"
out=$(ff -filter_complex "testsrc2=d=1[a];testsrc2=d=1[b];[a][b]polarswitch=map=2" -f null - 2>&1)
check "map beyond the inputs: refused, naming them" sh -c 'echo "$0" | grep -qF "Invalid map 2: there are inputs 0 to 1"' "$out"
out=$(ff -filter_complex "testsrc2=d=1[a];testsrc2=d=1[b];[a][b]polarswitch=inputs=17" -f null - 2>&1)
check "17 inputs: av_opt names the range" sh -c 'echo "$0" | grep -qF "for parameter '"'"'inputs'"'"' out of range [2 - 16]"' "$out"

# --- audio follows the video: as long, the shown input's tone, crossfaded
# over exactly the transition
AG="$SRC,sendcmd=c='1 polarswitch switch 1; 3 polarswitch cut 0',split[a][b];[b]negate[b2];
sine=f=440:d=4:r=48000[x];sine=f=2000:d=4:r=48000[y];[a][x][b2][y]polarswitch=audio=1:duration=1[v][au]"
ff -filter_complex "$AG" -map "[v]" -map "[au]" -c:v mpeg4 -c:a pcm_s16le "$WORK/av.mov"
dur() { "$FFPROBE" -v error -select_streams "$1" -show_entries packet=pts_time,duration_time -of csv=p=0 "$WORK/av.mov" |
        awk -F, '$1 + $2 > e { e = $1 + $2 } END { printf "%.3f", e }'; }
check "audio and video both 4 s, within a frame (video $(dur v), audio $(dur a))" \
    awk -v v="$(dur v)" -v a="$(dur a)" 'BEGIN { exit !(v == 4 && a > 3.96 && a < 4.04) }'
# the tone in a window: the share of zero crossings of 2000 Hz (of 440 Hz)
tone() {
    ff -ss "$1" -t 0.1 -i "$WORK/av.mov" -map 0:a -ac 1 -c:a pcm_s16le -fflags +bitexact -f wav - |
        tail -c +45 | od -An -v -td2 -w2 |
        awk 'NR > 1 && ($1 < 0) != (l < 0) { z++ } { l = $1 } END { printf "%d", z / 2 / 0.1 }'
}
t1=$(tone 0.5) t2=$(tone 1.45) t3=$(tone 2.5) t4=$(tone 3.5)
check "input 0's 440 Hz before the switch (crossings at $t1 Hz)" test "$t1" -ge 400 -a "$t1" -le 480
check "both during the crossfade, neither alone ($t2 Hz)" test "$t2" -gt 500 -a "$t2" -lt 1900
check "input 1's 2000 Hz after it ($t3 Hz)" test "$t3" -ge 1900 -a "$t3" -le 2100
check "input 0's again after the cut at 3 s ($t4 Hz)" test "$t4" -ge 400 -a "$t4" -le 480

# --- memory: 16 inputs over 60 s take what 16 inputs over 6 s take (the
# ones not shown are dropped as they come)
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "memory over a long stream # SKIP under sanitizers"
else
    peak() {
        g="testsrc2=s=320x240:r=25:d=$1,format=yuv420p,sendcmd=c='1 polarswitch switch 5; 3 polarswitch cut 15',split=16"
        for i in $(seq 0 15); do g="$g[s$i]"; done
        g="$g;"
        for i in $(seq 0 15); do g="$g[s$i]"; done
        /usr/bin/time -f %M -o "$WORK/rss" "$FFMPEG" -nostdin -hide_banner -loglevel error \
            -filter_complex "${g}polarswitch=inputs=16:duration=0.5" -f null - && tail -n 1 "$WORK/rss"
    }
    short=$(peak 6) long=$(peak 60)
    check "16 inputs, 60 s in the memory of 6 s ($long KB, $short KB)" test "$long" -le $((short + 8192))
fi
