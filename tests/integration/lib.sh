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

ff() { "$FFMPEG" -nostdin -hide_banner -loglevel error "$@"; }

# framecrc of a filtergraph: prints "pts crc" per frame
crc_of() {
    ff -filter_complex "$1" -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }'
}
