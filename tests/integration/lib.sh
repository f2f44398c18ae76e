# Sourced by the integration tests: TAP-like "ok - NAME" / "not ok - NAME".
set -u

ok()    { echo "ok - $*"; }
notok() { echo "not ok - $*"; }

# check NAME COMMAND...: passes when COMMAND succeeds
check() {
    name=$1
    shift
    if "$@"; then ok "$name"; else notok "$name"; fi
}

# check_eq NAME GOT WANT
check_eq() {
    if [ "$2" = "$3" ]; then
        ok "$1"
    else
        notok "$1"
        echo "#   got:  $2"
        echo "#   want: $3"
    fi
}

# every run ends by itself: a hang is a failure, not a stuck suite
ff() { timeout -k 5 300 "$FFMPEG" -nostdin -y -hide_banner -loglevel error "$@"; }

# the major version of the FFmpeg under test (its libraries' messages differ)
ff_major() { "$FFMPEG" -version | sed -n '1s/^ffmpeg version n\{0,1\}\([0-9]*\).*/\1/p'; }

# framecrc of a filtergraph: prints "pts crc" per frame
crc_of() {
    ff -filter_complex "$1" -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }'
}

# rawstat, compiled once per test run
rawstat() {
    [ -x "$WORK/rawstat" ] || cc -O2 -o "$WORK/rawstat" "$TOP/tests/integration/rawstat.c" -lm || return 2
    "$WORK/rawstat" "$@"
}

# an exit status of a clean failure: non-zero, not a crash signal
# (SIGILL, SIGABRT, SIGBUS, SIGFPE, SIGSEGV) and not a timeout
failed_cleanly() {
    case $1 in
        0|124|132|134|135|136|139) return 1 ;;
        *) return 0 ;;
    esac
}

# failed_while_filtering RC: the exit status of an error while filtering: a
# clean failure, or 0 from FFmpeg 5.1's ffmpeg, which ends with status 0
# after one (the caller checks the error's message)
failed_while_filtering() {
    failed_cleanly "$1" || { [ "$1" -eq 0 ] && [ "$(ff_major)" -le 5 ]; }
}

# --- the README's examples, as a user checks their results

# readme_clips SECONDS: the README's first.mp4 and second.mp4, H.264/AAC,
# 30 fps with 440 Hz and 25 fps with 1000 Hz
readme_clips() {
    ff -f lavfi -i "testsrc2=s=320x240:r=30:d=$1" -f lavfi -i "sine=f=440:d=$1" \
        -c:v libx264 -preset ultrafast -pix_fmt yuv420p -c:a aac -shortest first.mp4
    ff -f lavfi -i "smptehdbars=s=320x240:r=25:d=$1" -f lavfi -i "sine=f=1000:d=$1" \
        -c:v libx264 -preset ultrafast -pix_fmt yuv420p -c:a aac -shortest second.mp4
}

# readme_example TITLE: the command lines under the README's "### TITLE",
# continuation lines joined
readme_example() {
    sed -n "/^### $1\$/,/^##/p" "$TOP/README.md" | sed -n 's/^    //p' |
        awk '/\\$/ { sub(/ *\\$/, " "); buf = buf $0; next } { print buf $0; buf = "" }' |
        sed 's/  */ /g'
}
# gray_at TIME FILE OUT: the frame at TIME, as gray samples
gray_at() { ff -ss "$1" -i "$2" -frames:v 1 -f rawvideo -pix_fmt gray "$3"; }
# end_of STREAM FILE: where the stream's last packet ends
end_of() {
    "$FFPROBE" -v error -select_streams "$1" -show_entries packet=pts_time,duration_time -of csv=p=0 "$2" |
        awk -F, '$1 + $2 > e { e = $1 + $2 } END { printf "%.3f", e }'
}
# within A B D: |A - B| < D (and both given)
within() {
    [ -n "$1" ] && [ -n "$2" ] && awk -v a="$1" -v b="$2" -v d="$3" 'BEGIN { exit !(a - b < d && b - a < d) }'
}
# transition_at OUT FIRST SECOND START END SECOND-AT: OUT shows FIRST's
# frame half a second before START, neither clip's alone half-way, and
# SECOND's (at its time SECOND-AT + 0.5) half a second after END
transition_at() {
    mid=$(awk -v a="$4" -v b="$5" 'BEGIN { print (a + b) / 2 }')
    gray_at "$(awk -v t="$4" 'BEGIN { print t - 0.5 }')" "$1" o1.gray
    gray_at "$(awk -v t="$4" 'BEGIN { print t - 0.5 }')" "$2" f1.gray
    gray_at "$mid" "$1" om.gray
    gray_at "$mid" "$2" fm.gray
    gray_at "$(awk -v a="$4" -v b="$5" -v s="$6" 'BEGIN { print s - (b - a) / 2 }')" "$3" sm.gray
    gray_at "$(awk -v t="$5" 'BEGIN { print t + 0.5 }')" "$1" o2.gray
    gray_at "$(awk -v s="$6" 'BEGIN { print s + 0.5 }')" "$3" s2.gray
    before=$(rawstat mad o1.gray f1.gray) after=$(rawstat mad o2.gray s2.gray)
    mid_first=$(rawstat mad om.gray fm.gray) mid_second=$(rawstat mad om.gray sm.gray)
    check "$1: the first clip before $4 s (|out - first| $before)" within "$before" 0 3
    check "$1: the second clip after $5 s (|out - second| $after)" within "$after" 0 3
    check "$1: half-way a mix, not a cut (|out - first| $mid_first, |out - second| $mid_second)" \
        awk -v a="$mid_first" -v b="$mid_second" 'BEGIN { exit !(a > 5 && b > 5) }'
}
