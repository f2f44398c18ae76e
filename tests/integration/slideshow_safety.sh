# tools/polaroverture-slideshow against hostile arguments: an output that is
# an input, a --background that is a graph, inputs that are not files,
# absurd times, signals at every stage, a full output directory.
# SLIDESHOW=FILE tests another copy of the script (the one before a fix).
. "$TOP/tests/integration/lib.sh"

# a tool of its own, the same on every FFmpeg version; under the sanitizers
# every one of its many ffmpeg runs would cost seconds
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "the slideshow's safety # SKIP: tested on the default build"
    exit 0
fi

cd "$WORK" || exit 1
slideshow=${SLIDESHOW:-$TOP/tools/polaroverture-slideshow}
show() { timeout 60 sh "$slideshow" --ffmpeg "$FFMPEG" "$@"; }
me=polaroverture-slideshow

ff -filter_complex "testsrc2=s=64x48:d=0.04" -frames:v 1 a.png
ff -filter_complex "smptehdbars=s=64x48:d=0.04" -frames:v 1 b.png
ff -filter_complex "testsrc=s=64x48:r=25:d=1" -c:v mpeg4 victim.mp4

# --- an output that is one of the inputs, under any name: refused before
# anything is written, the input untouched
sum=$(cksum < victim.mp4)
mkdir -p sub
ln -s victim.mp4 symlink.mp4
ln victim.mp4 hardlink.mp4
for o in victim.mp4 ./victim.mp4 sub/../victim.mp4 "$WORK/victim.mp4" symlink.mp4 hardlink.mp4; do
    out=$(show --hold 0.2 --duration 0.2 a.png victim.mp4 -o "$o" 2>&1)
    rc=$?
    check_eq "-o $o, with the input victim.mp4: refused, naming both, the input untouched" \
        "$rc:$out:$(cksum < victim.mp4)" \
        "1:$me: -o '$o' is the input 'victim.mp4' (the same file): the show would replace it; write it elsewhere:$sum"
done
# the input through a symlink, the output its target
out=$(show --hold 0.2 --duration 0.2 symlink.mp4 a.png -o victim.mp4 2>&1)
check_eq "an input that is a symlink to -o: refused, the input untouched" "$?:$out:$(cksum < victim.mp4)" \
    "1:$me: -o 'victim.mp4' is the input 'symlink.mp4' (the same file): the show would replace it; write it elsewhere:$sum"
check_eq "and nothing was written next to it" "$(ls -A | grep -c "^\.$me-" || true)" 0

# --- --background is a colour, checked by FFmpeg's parser: not a piece of
# graph (it went into every graph as given)
ff -filter_complex "testsrc2=s=24x48:d=0.04" -frames:v 1 tall.png
for bg in 'red[x];[x]null' 'black:s=8x8' "red'" 'notacolour' 'red@2' ''; do
    out=$(show --background "$bg" --hold 0.2 --duration 0.2 a.png b.png -o bg.mp4 2>&1)
    check_eq "--background '$bg': refused by name, nothing written" "$?:$out:$(ls | grep -c '^bg\.mp4$' || true)" \
        "1:$me: --background must be a colour (a name such as black, 0xRRGGBB[AA] or #RRGGBB[AA], with @ALPHA if wanted), not '$bg':0"
done
# any of FFmpeg's spellings of a colour is taken, and goes into the graph
for bg in '#336699' 'red@0.5'; do
    cmd=$(show --dry-run --background "$bg" --hold 0.2 --duration 0.2 a.png tall.png -o bg.mkv 2>/dev/null)
    check_eq "--background '$bg': taken, the letterbox's colour source is it" \
        "$?:$(echo "$cmd" | grep -o "color=c=[^:]*:" | sort -u)" "0:color=c=$bg:"
done
# rendered, the letterbox beside the tall still is it (0x336699 is RGB 51
# 102 153, through 4:2:0 and back)
show --background 0x336699 --codec ffv1 --hold 0.2 --duration 0.2 a.png tall.png -o bg.mkv 2>/dev/null
check_eq "--background 0x336699: rendered, 5 + 5 + 5 frames" "$?:$("$FFPROBE" -v error -count_frames \
    -show_entries stream=nb_read_frames -of csv=p=0 bg.mkv 2>&1)" "0:15"
corner=$(ff -i bg.mkv -vf "select=eq(n\,14),crop=2:2:0:0" -frames:v 1 -f rawvideo -pix_fmt rgb24 - | od -An -v -tu1 | tr -s ' \n' ' ')
check "--background 0x336699: the letterbox is that colour (RGB of its corner: $corner)" \
    awk -v c="$corner" 'BEGIN { n = split(c, v, " "); if (n != 12) exit 1
        for (i = 1; i <= n; i++) { w = i % 3 == 1 ? 51 : i % 3 == 2 ? 102 : 153; if (v[i] - w > 4 || w - v[i] > 4) exit 1 } }'

# --- inputs that are not regular files (a FIFO blocked the probe for ever)
# and absurd times (--duration 1e300 became 2147483647 frames): refused
# before anything is probed
mkfifo in.fifo
mkdir -p dir.png
for f in in.fifo:FIFO dir.png:directory /dev/null:device; do
    out=$(show --hold 0.2 --duration 0.2 a.png "${f%:*}" -o notfile.mp4 2>&1)
    check_eq "an input that is a ${f#*:}: refused by name" "$?:$out" \
        "1:$me: '${f%:*}' is a ${f#*:}: an input must be a regular file"
done
# (an ffmpeg the script before this left blocked opening the FIFO sees it
# opened and closed: its end; opened read-write, the open does not block)
sh -c 'exec 3<> in.fifo'
for o in "--duration 1e300" "--hold 1e300" "--duration 3600.1" "--hold inf" "--duration nan"; do
    out=$(show $o a.png b.png -o absurd.mp4 2>&1)
    rc=$?
    set -- $o
    check_eq "$o: refused, with the range" "$rc:$out" \
        "1:$me: $1 must be a number > 0 and at most 3600 (seconds), not '$2'"
done
for f in 1001 99999999999999999999 00; do
    out=$(show --fps $f a.png b.png -o absurd.mp4 2>&1)
    check_eq "--fps $f: refused, with the range" "$?:$out" "1:$me: --fps must be a whole number from 1 to 1000, not '$f'"
done
cmd=$(show --dry-run --hold 3600 --duration 3600 --fps 1000 a.png b.png -o long.mp4 2>&1)
check "--hold 3600 --duration 3600 --fps 1000, the most: a still of 7.2 million frames, a transition of 3.6 million" \
    sh -c 'echo "$0" | grep -q "loop=loop=7199999:size=1" && echo "$0" | grep -q "duration=3600.000000"' "$cmd"

# --- stopped at any stage, by SIGTERM or by SIGINT (Ctrl-C), the show ends
# at once, with every process it started, however deep, and its temporary
# files: a probe, a piece or the curve check went on (11 minutes, once).
# fake/ffmpeg and fake/ffprobe are the real ones, but for the one run whose
# arguments hold $HANG_AT: it writes its pid to $WORK/hung, then sits
# through SIGTERM and SIGINT, as an ffmpeg opening a FIFO or in an endless
# computation does
mkdir -p fake
for prog in ffmpeg ffprobe; do
    cat > fake/$prog <<FAKE
#!/bin/sh
if [ -n "\${HANG_AT:-}" ]; then
    case " \$* " in
        *"\$HANG_AT"*) trap '' TERM INT; echo \$\$ >> "$WORK/hung"; exec sleep 120 ;;
    esac
fi
exec "$(dirname "$FFMPEG")/$prog" "\$@"
FAKE
    chmod +x fake/$prog
done
ff -filter_complex "testsrc=s=64x48:r=25:d=1[v];sine=d=1[a]" -map "[v]" -map "[a]" -c:v mpeg4 -c:a aac clip.mkv
# tree PID: PID's descendants, however deep
tree() {
    ps -A -o pid= -o ppid= | awk -v top="$1" '{ parent[$1] = $2 }
        END { for (p in parent) { q = p; for (d = 0; d < 100 && q != top && (q in parent); d++) q = parent[q]
                                   if (q == top && p != top) print p } }'
}
# running PID...: those of them that run (a zombie has ended)
running() {
    for p; do
        case $(ps -o stat= -p "$p" 2>/dev/null) in ''|Z*) ;; *) printf '%s ' "$p" ;; esac
    done
}
# stop_at NAME SIGNAL PATTERN ARGS...: the show of ARGS, sent SIGNAL once the
# ffmpeg or ffprobe whose arguments hold PATTERN runs; it must end within
# 10 s with the status 128 + SIGNAL, no process it started left running,
# none with its --tmpdir in its arguments, its --tmpdir empty, no output
stop_at() {
    name=$1 sig=$2 pattern=$3
    shift 3
    t=$WORK/tmp-$name
    mkdir -p "$t"
    : > hung
    # (an asynchronous command of a script ignores SIGINT, unless reset)
    HANG_AT=$pattern env --default-signal=INT sh "$slideshow" --ffmpeg "$WORK/fake/ffmpeg" --tmpdir "$t" \
        "$@" -o "stop-$name.mkv" 2> "stop-$name.log" &
    pid=$!
    i=0
    while [ ! -s hung ] && [ $i -lt 300 ] && [ -n "$(running $pid)" ]; do sleep 0.1; i=$((i + 1)); done
    hung=$(cat hung)
    started=$(tree $pid)
    kill -$sig $pid
    i=0
    while [ -n "$(running $pid)" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
    if [ -n "$(running $pid)" ]; then
        rc="still running after 10 s"
        kill -KILL $pid
        wait $pid
    else
        wait $pid
        rc=$?
    fi
    left=$(running $(printf '%s\n' $started $hung | sort -u))
    by_tmp=$(pgrep -f "$t/" | tr '\n' ' ')
    case $sig in TERM) want=143 ;; INT) want=130 ;; esac
    check_eq "SIG$sig during the $name ($pattern): status $want, no process left, no temporary file, no output" \
        "${hung:+hung}:$rc:$left:$by_tmp:$(ls -A "$t"):$(ls -A | grep -c "stop-$name\.mkv" || true)" "hung:$want::::0"
    # what the script before this left
    [ -z "$left$by_tmp" ] || kill -KILL $left $by_tmp 2>/dev/null
}
if env --default-signal=INT true 2>/dev/null; then
    set -- --hold 0.2 --duration 0.2 --codec ffv1
    stop_at curve-check TERM "polaroverture=duration=0.08" "$@" a.png b.png
    stop_at probe INT "stream=codec_type" "$@" a.png b.png
    stop_at piece TERM "trim=start_frame" --jobs 1 "$@" a.png b.png
    stop_at audio-pass INT "aformat=sample_rates" "$@" a.png clip.mkv
    stop_at one-graph TERM "polaroverture=curve=" --one-graph "$@" a.png b.png
    stop_at joiner INT "-f concat" "$@" a.png b.png
else
    ok "stopped at any stage # SKIP: no env --default-signal to give the show a SIGINT"
fi

# --- the output's directory full (a 256 KB tmpfs, where mounting one is
# allowed), --tmpdir not: the output's directory is named, not --tmpdir
# (before: "no space left in --tmpdir /tmp (78913072 KB free)")
mkdir -p fullout space
if mount -t tmpfs -o size=256k tmpfs fullout 2>/dev/null; then
    trap 'umount "$WORK/fullout" 2>/dev/null' EXIT
    ff -filter_complex "testsrc2=s=640x360:d=0.04" -frames:v 1 big1.png
    ff -filter_complex "mandelbrot=s=640x360" -frames:v 1 big2.png
    for mode in pieces one-graph; do
        case $mode in
            pieces) opt= what="joining the pieces failed" ;;
            one-graph) opt=--one-graph what="rendering the show failed" ;;
        esac
        out=$(show $opt --tmpdir "$WORK/space" --codec ffv1 --hold 0.2 --duration 0.2 big1.png big2.png \
              -o fullout/show.mkv 2>&1)
        rc=$?
        check_eq "a full output directory ($mode): said so, not --tmpdir; nothing left in either" \
            "$rc:$(echo "$out" | tail -n 1 | sed 's/([0-9]* KB free)/(N KB free)/'):$(ls -A fullout)$(ls -A space)" \
            "1:$me: $what: no space left in the directory of -o fullout/show.mkv (N KB free):"
    done
    umount fullout
    trap - EXIT
else
    ok "a full output directory # SKIP: cannot mount a tmpfs here"
fi
