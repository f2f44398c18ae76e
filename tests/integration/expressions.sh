# Expressions whose evaluation never ends are refused, however they are
# spelled: FFmpeg's parser takes any text from a function's name to the next
# '(' for that function (while.(1,1) is while(1,1)). Every filter refuses
# them in curve, x0 and y0, as options and as commands, at once and saying
# why; a refused command leaves the running mix as it was.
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

# --- the slideshow checks its curves with the filter: refused at once too
printf 'P6 16 16 255\n' > a.ppm && head -c 768 /dev/zero >> a.ppm
cp a.ppm b.ppm
timeout -k 1 20 "$TOP/tools/polaroverture-slideshow" --ffmpeg "$FFMPEG" --curve 'while.(1,1)' \
    a.ppm b.ppm -o show.mp4 2>show.log
rc=$?
check_eq "slideshow --curve 'while.(1,1)': refused at once (exit status)" $rc 1
check "slideshow --curve 'while.(1,1)': saying why" grep -qF \
    "Invalid curve 'while.(1,1)': while() is not allowed in a curve, whose $SAMPLES samples must take a bounded time" show.log
