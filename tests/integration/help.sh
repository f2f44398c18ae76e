# ffmpeg -h filter=polaroverture documents the filter; xfade is there too.
. "$TOP/tests/integration/lib.sh"

help=$("$FFMPEG" -hide_banner -h filter=polaroverture 2>&1)
echo "$help" | sed 's/^/# /'
has() { echo "$help" | grep -q -- "$1"; }
check "help names the filter" has "Filter polaroverture"
check "help shows input #0 main" has "#0: main (video)"
check "help shows input #1 second" has "#1: second (video)"
check "help shows slice threading" has "slice threading supported"
for opt in curve x0 y0 duration offset reach timing softness easing invert angle spin transition align; do
    check "help lists option $opt" has "^  *$opt  "
done
check "help lists align's values" sh -c 'echo "$0" | grep -q "^ *start  .*as in xfade" && echo "$0" | grep -q "^ *pts  .*live feeds"' "$help"
for preset in cos sin2 cos2 cossin cosec3 circle cardioid rose3 rose4 lemniscate; do
    check "help lists preset $preset" has "$preset="
done
check "xfade help works" sh -c '"$0" -hide_banner -h filter=xfade 2>&1 | grep -q "Filter xfade"' "$FFMPEG"
