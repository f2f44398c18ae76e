# Expressions whose evaluation never ends are refused, however they are
# spelled: FFmpeg's parser takes any text from a function's name to the next
# '(' for that function (while.(1,1) is while(1,1)). Every filter refuses
# them in curve, x0 and y0, as options and as commands, at once and saying
# why; a refused command leaves the running mix as it was; a zmq client is
# told the reason of a refusal, not only its number.
. "$TOP/tests/integration/lib.sh"

cd "$WORK" || exit 1
S=64x48
G="testsrc2=s=$S:r=25:d=0.4[a];smptehdbars=s=$S:r=25:d=0.4[b];[a][b]"
SAMPLES=131074
CURVES="while.(1,1) while~(1,1) while+(1,1) root.(root.(root.(theta-1e9,9),9),9)"
FILTERS="polaroverture polarswitch polarmask"
"$FFMPEG" -hide_banner -filters 2>/dev/null | grep -q " polaroverture_opencl " &&
    FILTERS="$FILTERS polaroverture_opencl"

# an ffmpeg that must end by itself: after 20 s it is killed (which ends
# one deaf to SIGTERM too), and the test says so
run() {
    timeout -k 1 20 "$FFMPEG" -nostdin -y -hide_banner -loglevel error "$@"
}
# outcome LOG STATUS: "refused: " and the first error without its
# "[filter @ 0x...] ", or how ffmpeg ended otherwise
outcome() {
    case $2 in
        124|137) echo "still running after 20 s" ;;
        *) if failed_cleanly "$2"; then
               echo "refused: $(sed -n '1s/^\[[^]]*\] //p' "$1")"
           else
               echo "exit status $2"
           fi ;;
    esac
}
# refused NAME WANT FILTER OPTIONS: FILTER with OPTIONS is refused at once
# with the error WANT
refused() {
    case $3 in
        polarmask) run -f lavfi -i "polarmask=s=$S:d=0.2:$4" -f null - 2>out.log ;;
        *) run -filter_complex "$G$3=$4" -f null - 2>out.log ;;
    esac
    check_eq "$1" "$(outcome out.log $?)" "refused: $2"
}
name_of() { echo "$1" | sed 's/[^a-z].*//'; }

# --- as options, of every filter
for f in $FILTERS; do
    for c in $CURVES; do
        refused "$f curve=$c: refused at once" \
            "Invalid curve '$c': $(name_of "$c")() is not allowed in a curve, whose $SAMPLES samples must take a bounded time" \
            $f "curve='$c'"
    done
    for o in "x0 while(1,1)" "y0 while.(1,1)" "x0 root~(root~(root~(W-1e9,9),9),9)"; do
        set -- $o
        refused "$f $1=$2: refused at once" \
            "Invalid $1 '$2': $(name_of "$2")() is not allowed in $1, whose evaluation must take a bounded time" \
            $f "$1='$2'"
    done
done
# a long curve is refused by its length, before a sample is taken: 4096
# sines and cosines (a balanced sum: FFmpeg parses at most 100 levels)
long=$(awk 'function sum(k) { return k ? "(" sum(k - 1) "+" sum(k - 1) ")" : "sin(theta)*cos(theta)" }
            BEGIN { printf "%s*0+cos(theta)", sum(12) }')
printf '%s' "${G}polaroverture=curve=$long" > long.graph
if [ "$(ff_major)" -ge 8 ]; then script="-/filter_complex long.graph"; else script="-filter_complex_script long.graph"; fi
run $script -f null - 2>out.log
check_eq "a curve of 24580 operations: refused at once, saying how many are allowed" "$(outcome out.log $?)" \
    "refused: Invalid curve '$(echo "$long" | cut -c1-96)...': at most 64 operations are allowed, and it has 24580 (a number, a name, an operator or a function is one, clip() counts its first argument twice): its $SAMPLES samples must take a bounded time"

# --- as commands: refused, the rest of the stream as without them
A="testsrc2=s=$S:r=25:d=1"
B="smptehdbars=s=$S:r=25:d=1"
# refused_commands NAME FILTER FRAMES TAKEN REFUSED WANT: FILTER with the
# sendcmd lines TAKEN, then with the refused ones REFUSED too: the same
# FRAMES frames, and the errors WANT
refused_commands() {
    printf '%s\n' "$4" > taken.cmd
    printf '%s\n' "$4" "$5" > all.cmd
    run -filter_complex "$A${4:+,sendcmd=f=taken.cmd}[a];$B[b];[a][b]$2" -bitexact -f framecrc taken.crc 2>/dev/null
    run -filter_complex "$A,sendcmd=f=all.cmd[a];$B[b];[a][b]$2" -bitexact -f framecrc all.crc 2>all.log
    frames() { awk -F', *' '/^[0-9]/ { print $2, $6 }' "$1" | tr '\n' ' '; }
    check_eq "$1: refused commands leave its $3 frames as they were" \
        "$(frames all.crc | wc -w) $(frames all.crc)" "$(($3 * 2)) $(frames taken.crc)"
    check_eq "$1: each command refused, saying why" "$(sed 's/^\[[^]]*\] //' all.log)" "$6"
}
refused_commands "polaroverture, during the transition" \
    polaroverture=offset=0.2:duration=0.6:curve=rose3 30 "" \
    "0.3 polaroverture curve 'while.(1,1)';
0.4 polaroverture x0 'while(1,1)';
0.5 polaroverture y0 'root.(1,1)';" \
"Invalid curve 'while.(1,1)': while() is not allowed in a curve, whose $SAMPLES samples must take a bounded time
Command 'curve while.(1,1)' refused (Invalid argument); the previous value is kept
Invalid x0 'while(1,1)': while() is not allowed in x0, whose evaluation must take a bounded time
Command 'x0 while(1,1)' refused (Invalid argument); the previous value is kept
Invalid y0 'root.(1,1)': root() is not allowed in y0, whose evaluation must take a bounded time
Command 'y0 root.(1,1)' refused (Invalid argument); the previous value is kept"
refused_commands "polarswitch, during a switch (the mix and its shape)" \
    polarswitch=duration=0.6:curve=cardioid:spin=2 25 "0.2 polarswitch switch 1;" \
    "0.4 polarswitch x0 'while(1,1)';
0.44 polarswitch curve 'root.(root.(root.(theta-1e9,9),9),9)';" \
"Invalid x0 'while(1,1)': while() is not allowed in x0, whose evaluation must take a bounded time
Command 'x0 while(1,1)' refused (Invalid argument); the previous value is kept
Invalid curve 'root.(root.(root.(theta-1e9,9),9),9)': root() is not allowed in a curve, whose $SAMPLES samples must take a bounded time
Command 'curve root.(root.(root.(theta-1e9,9),9),9)' refused (Invalid argument); the previous value is kept"

# --- zmq: a running mix answers refused commands with the reason, and
# goes on answering
if ! "$FFMPEG" -hide_banner -filters 2>/dev/null | grep -q " zmq " || [ ! -x "$BUILD/bin/zmqsend" ]; then
    ok "zmq replies # SKIP: this build has no zmq filter or no zmqsend"
else
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    mixer=
    stop_mixer() { [ -z "$mixer" ] || kill "$mixer" 2>/dev/null; wait 2>/dev/null; }
    trap stop_mixer EXIT
    # (sources read in real time by -re: the minimal builds have no realtime filter)
    timeout -k 1 25 "$FFMPEG" -nostdin -hide_banner -loglevel error \
        -re -f lavfi -i "testsrc2=s=$S:r=25:d=20" -re -f lavfi -i "smptehdbars=s=$S:r=25:d=20" -filter_complex \
        "[0:v][1:v]polarswitch=duration=0.4,zmq=b=tcp\\\\://127.0.0.1\\\\:$port" \
        -f null - 2>zmq.log &
    mixer=$!
    zmq() { echo "polarswitch $1" | timeout 10 "$BUILD/bin/zmqsend" -b "tcp://127.0.0.1:$port" 2>&1 | tr '\n' '|'; }
    for cmd in "softness 7|34 Numerical result out of range|softness takes a number from 0 to 1" \
               "easing fast|22 Invalid argument|easing takes one of linear, in, out, inout" \
               "curve sin(|22 Invalid argument|Invalid curve 'sin(': expected a preset (cos, sin2, cos2, cossin, cosec3, circle, cardioid, rose3, rose4, lemniscate) or an expression in theta, W and H" \
               "x0 while.(1,1)|22 Invalid argument|Invalid x0 'while.(1,1)': while() is not allowed in x0, whose evaluation must take a bounded time" \
               "switch 1|0 Success"; do
        check_eq "zmqsend '${cmd%%|*}': the reply" "$(zmq "${cmd%%|*}")" "${cmd#*|}|"
    done
    # (polarswitch's own commands come first: the shaping ones are the same in
    # every filter)
    reply=$(zmq "speed 2")
    check "zmqsend 'speed 2': the reply says there is no such command, and which are ($reply)" \
        sh -c 'case $0 in "38 Function not implemented|no such command; the commands are switch, cut, "*"curve, x0, y0, reach, softness, easing, invert, spin|") ;; *) exit 1 ;; esac' "$reply"
    stop_mixer
    mixer=
    for l in "Command 'softness 7' refused (Numerical result out of range); the previous value is kept" \
             "Command 'curve sin(' refused (Invalid argument); the previous value is kept" \
             "Command 'x0 while.(1,1)' refused (Invalid argument); the previous value is kept"; do
        check "zmq: logged: $l" sh -c 'sed "s/^\[[^]]*\] //" "$0" | grep -qxF "$1"' zmq.log "$l"
    done
    check "zmq: logged: Command 'speed 2' refused: no such command; ..." \
        grep -q "\] Command 'speed 2' refused: no such command; the commands are switch, cut, .*curve, x0, y0, reach, softness, easing, invert, spin$" zmq.log
fi

# --- the slideshow checks its curves with the filter: refused at once too
printf 'P6 16 16 255\n' > a.ppm && head -c 768 /dev/zero >> a.ppm
cp a.ppm b.ppm
timeout -k 1 20 "$TOP/tools/polaroverture-slideshow" --ffmpeg "$FFMPEG" --curve 'while.(1,1)' \
    a.ppm b.ppm -o show.mp4 2>show.log
rc=$?
check_eq "slideshow --curve 'while.(1,1)': refused at once (exit status)" $rc 1
check "slideshow --curve 'while.(1,1)': saying why" grep -qF \
    "Invalid curve 'while.(1,1)': while() is not allowed in a curve, whose $SAMPLES samples must take a bounded time" show.log
