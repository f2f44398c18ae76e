# Soak: 20,000 frames with a command every 3 seconds; peak memory at 2,000
# and at 20,000 frames within 10%, and exactly the expected frame count.
. "$TOP/tests/integration/lib.sh"

: > "$WORK/cmds.txt"
i=0
for t in $(seq 3 3 800); do
    case $((i % 5)) in
        0) c="curve rose3" ;;
        1) c="softness 0.2" ;;
        2) c="x0 W/4" ;;
        3) c="curve cos" ;;
        4) c="softness 0" ;;
    esac
    echo "$t polaroverture $c;" >> "$WORK/cmds.txt"
    i=$((i + 1))
done

soak() {   # FRAMES: the transition spans all of them
    d=$(awk -v n="$1" 'BEGIN { print n / 25 }')
    /usr/bin/time -f "%M" -o "$WORK/rss" timeout 600 "$FFMPEG" -nostdin -hide_banner -loglevel error \
        -filter_complex "testsrc2=s=160x90:r=25:d=$d,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=160x90:r=25:d=$((d + 1))[b];[a][b]polaroverture=duration=$d" \
        -f framecrc "$WORK/soak.crc" -y
    echo "$? $(grep -c '^0,' "$WORK/soak.crc") $(cat "$WORK/rss")"
}

set -- $(soak 2000)
rc_short=$1 frames_short=$2 rss_short=$3
set -- $(soak 20000)
check_eq "soak: 20,000 frames exit status 0" "$1" 0
check_eq "soak: exactly 20,000 + 25 frames (transition, then the second input)" "$2" 20025
check_eq "soak: 2,000 frames exit status 0" "$rc_short" 0
echo "# peak RSS: $rss_short KiB at 2,000 frames, $3 KiB at 20,000"
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "soak: peak memory flat # SKIP under sanitizers (their quarantine grows)"
else
    check "soak: peak memory at 20,000 frames within 10% of 2,000 ($rss_short, $3 KiB)" \
        awk -v a="$rss_short" -v b="$3" 'BEGIN { exit !(b <= a * 1.1) }'
fi
