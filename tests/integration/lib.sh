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
ff() { timeout 300 "$FFMPEG" -nostdin -y -hide_banner -loglevel error "$@"; }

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
