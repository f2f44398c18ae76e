# The bad-input battery: inputs that are odd rather than wrong run to their
# end, each under a timeout, with the exit status and message asserted.
. "$TOP/tests/integration/lib.sh"

S=64x48
G="testsrc2=s=$S:r=25:d=1[a];smptehdbars=s=$S:r=25:d=1[b];[a][b]"

# run_ok NAME EXPECTED_FRAMES WARNING_OR_EMPTY GRAPH
run_ok() {
    log=$(timeout 120 "$FFMPEG" -nostdin -hide_banner -loglevel warning -filter_complex "$4" \
          -bitexact -f framecrc "$WORK/out.crc" -y 2>&1)
    rc=$?
    n=$(grep -c '^0,' "$WORK/out.crc" 2>/dev/null)
    if [ $rc -eq 0 ] && [ "$n" = "$2" ] && { [ -z "$3" ] || echo "$log" | grep -qF "$3"; }; then
        ok "$1"
    else
        notok "$1"
        echo "#   exit status $rc, $n frames (want $2), log:"
        echo "$log" | sed 's/^/#   /' | head -5
    fi
}

# a curve that is NaN everywhere never switches: a cut at the end; an
# infinite one switches everything at once
run_ok "curve NaN everywhere: a cut at the end, with a warning" 25 \
    "The curve is zero or undefined in every direction" "${G}polaroverture=curve=0/0:duration=0.4"
crc_of "smptehdbars=s=$S:r=25:d=1" > "$WORK/second.crc"
crc_of "testsrc2=s=$S:r=25:d=1" > "$WORK/main.crc"
awk -F', *' '/^[0-9]/ { print $2, $6 }' "$WORK/out.crc" > "$WORK/nan.crc"
check_eq "curve NaN everywhere: main until p = 1" "$(sed -n 10p "$WORK/nan.crc" | cut -d' ' -f2)" \
    "$(sed -n 10p "$WORK/main.crc" | cut -d' ' -f2)"
run_ok "curve infinite everywhere: runs" 25 "" "${G}polaroverture=curve=1/0:duration=0.4"
awk -F', *' '/^[0-9]/ { print $2, $6 }' "$WORK/out.crc" > "$WORK/inf.crc"
check_eq "curve infinite everywhere: B from p > 0" "$(sed -n 2p "$WORK/inf.crc" | cut -d' ' -f2)" \
    "$(sed -n 2p "$WORK/second.crc" | cut -d' ' -f2)"

# mixed input formats: the common format is negotiated (the CLI converts one)
run_ok "mixed formats yuv420p and rgb24" 25 "" \
    "testsrc2=s=$S:r=25:d=1,format=yuv420p[a];smptehdbars=s=$S:r=25:d=1,format=rgb24[b];[a][b]polaroverture=duration=0.4"
# odd sizes with 4:2:0, 1x1, 10 bit with alpha (RGB first: the color
# source of FFmpeg 5.1 rounds a 4:2:0 size down to even)
run_ok "odd size with 4:2:0" 25 "" \
    "color=c=red:s=33x17:r=25:d=1,format=rgb24,format=yuv420p[a];color=c=blue:s=33x17:r=25:d=1,format=rgb24,format=yuv420p[b];[a][b]polaroverture=duration=0.4"
run_ok "1x1 frames" 25 "" \
    "color=c=red:s=1x1:r=25:d=1,format=rgb24,format=yuv420p[a];color=c=blue:s=1x1:r=25:d=1,format=rgb24,format=yuv420p[b];[a][b]polaroverture=softness=0.5:duration=0.4"
run_ok "10 bit with alpha" 25 "" \
    "testsrc2=s=$S:r=25:d=1,format=yuva444p10[a];color=c=0x3060a080:s=$S:r=25:d=1,format=yuva444p10[b];[a][b]polaroverture=duration=0.4"
# different time bases
run_ok "different time bases" 25 "" \
    "testsrc2=s=$S:r=25:d=1,settb=1/90000[a];smptehdbars=s=$S:r=25:d=1,settb=1/1000[b];[a][b]polaroverture=duration=0.4"
# early ends: main before the transition, second during it, second empty
run_ok "main ends before the transition" 40 "" \
    "testsrc2=s=$S:r=25:d=0.4[a];smptehdbars=s=$S:r=25:d=1.2[b];[a][b]polaroverture=offset=2:duration=0.4"
run_ok "second ends during the transition: held up to the p = 1 frame" 21 "" \
    "testsrc2=s=$S:r=25:d=2[a];smptehdbars=s=$S:r=25:d=0.2[b];[a][b]polaroverture=offset=0.4:duration=0.4"
run_ok "empty second input: main until the transition, with a warning" 10 \
    "The second input ended without any frame" \
    "testsrc2=s=$S:r=25:d=2[a];smptehdbars=s=$S:r=25:d=1,trim=start=5[b];[a][b]polaroverture=offset=0.4:duration=0.4"
run_ok "empty main input: the second input" 25 "" \
    "testsrc2=s=$S:r=25:d=1,trim=start=5[a];smptehdbars=s=$S:r=25:d=1[b];[a][b]polaroverture=duration=0.4"
