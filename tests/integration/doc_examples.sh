# Every command line of the examples in doc/polaroverture.texi,
# doc/polarmask.texi, doc/polarswitch.texi and doc/polaroverture_opencl.texi
# runs, on inputs made here
# with the names they use (the live show through an RTMP server, in
# live_rtmp.sh).
. "$TOP/tests/integration/lib.sh"

cd "$WORK" || exit 1
ff -filter_complex "testsrc2=s=800x600:d=0.04" -frames:v 1 a.png
ff -filter_complex "smptehdbars=s=800x600:d=0.04" -frames:v 1 b.png
ff -filter_complex "testsrc2=s=320x240:r=25:d=7,format=yuv420p" -c:v mpeg4 -q:v 5 first.mp4
ff -filter_complex "smptehdbars=s=320x240:r=25:d=7,format=yuv420p" -c:v mpeg4 -q:v 5 second.mp4
# three cameras that look different (filters of the minimal build only)
i=0
for cam in testsrc2 testsrc smptehdbars; do
    ff -filter_complex "$cam=s=320x240:r=25:d=20,format=yuv420p" -c:v mpeg4 -q:v 5 cam$i.mp4
    i=$((i + 1))
done

# the lines between @example and @end example, with @@, @{ and @} unescaped
cat "$TOP/doc/polaroverture.texi" "$TOP/doc/polarmask.texi" "$TOP/doc/polarswitch.texi" \
    "$TOP/doc/polaroverture_opencl.texi" |
    sed -n '/^@example$/,/^@end example$/p' | grep -v '^@' |
    sed 's/@@/@/g; s/@{/{/g; s/@}/}/g' > examples.txt
check "the docs have their thirteen command lines" test "$(wc -l < examples.txt)" -eq 13

# run_example N LINE: the example's own words, run with the built ffmpeg
run_example() {
    eval "timeout 300 \"\$FFMPEG\" -nostdin -y -hide_banner -loglevel error ${2#ffmpeg }" > "example$1.log" 2>&1 </dev/null
}

# the zmq example binds FFmpeg's default port: one run of it at a time
exec 9>/tmp/polaroverture-zmq-example.lock
n=0
live=
while IFS= read -r line; do
    n=$((n + 1))
    case $line in
        *rtmp://127.0.0.1/live*|*zmqsend\ -b\ tcp://127.0.0.1:5601)
            ok "example $n: the live show through an RTMP server, run by live_rtmp.sh"
            continue ;;
        ffmpeg\ *-re\ *zmq*)
            # a live run: it waits, in real time, for the next line's command
            flock 9
            run_example $n "$line" &
            live=$!
            live_n=$n
            continue ;;
        *\|\ zmqsend)
            if [ -z "$live" ]; then
                notok "example $n follows a live ffmpeg command line"
                continue
            fi
            # two seconds into the main clip, as an operator would
            sleep 2
            reply=$(PATH="$BUILD/bin:$PATH" timeout 60 sh -c "$line" 2>&1)
            check_eq "example $n: zmqsend's reply" "$reply" "0 Success"
            # the transition (1 s) is over, the second clip plays: commands are still answered
            sleep 2
            reply=$(echo "polaroverture softness 0.1" | PATH="$BUILD/bin:$PATH" timeout 20 zmqsend 2>&1)
            check_eq "example $live_n: a command after the transition is answered" "$reply" "0 Success"
            if wait "$live"; then
                ok "example $live_n runs live, started by example $n"
            else
                notok "example $live_n runs live, started by example $n"
                sed 's/^/#   /' "example$live_n.log" | head -5
            fi
            flock -u 9
            live=
            continue ;;
        ffmpeg\ *) ;;
        *) notok "example $n is an ffmpeg or zmqsend command line"; continue ;;
    esac
    if run_example $n "$line"; then
        ok "example $n runs: $(echo "$line" | cut -c1-70)..."
    else
        notok "example $n runs: $line"
        sed 's/^/#   /' "example$n.log" | head -5
    fi
done < examples.txt
[ -z "$live" ] || notok "the live example $live_n has its zmqsend line"

check_eq "the paper's example writes 9 frames" "$(ls frame*.png 2>/dev/null | wc -l | tr -d ' ')" 9
check_eq "the fade example writes 9 frames" "$(ls fade*.png 2>/dev/null | wc -l | tr -d ' ')" 9
check "the polarmask example writes a 16-bit PGM" sh -c 'head -c 20 rose3.pgm | grep -q 65535'
# main until the start, then all 7 s of the second clip
# (the show's length needs the cameras read in step: under the sanitizers,
# ten times slower, ffmpeg's threads let one lag past the second within
# which a switch drops its old frames, and the switch then delays it)
show=show.mp4:20
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "show.mp4 lasts 20 s # SKIP under sanitizers"
    show=
fi
for f in soft-iris.mp4:11 rose-spin.mp4:8 live.mp4:9.52 mask-wipe.mp4:7 gpu.mp4:8 $show; do
    got=$("$FFPROBE" -v error -show_entries format=duration -of csv=p=0 "${f%:*}")
    check "${f%:*} lasts ${f#*:} s (got $got)" awk -v g="$got" -v w="${f#*:}" 'BEGIN { exit !(g - w < 0.05 && w - g < 0.05) }'
done
# started live about 2 s in, both clips on one clock (align=pts): the
# second clip's own frames after the transition, to its end at 7 s; without
# the command the first clip would play to its end (and the output last 14 s)
got=$("$FFPROBE" -v error -show_entries format=duration -of csv=p=0 live-zmq.mp4)
check "live-zmq.mp4 started by the command: the clips' 7 s (got $got)" \
    awk -v g="$got" 'BEGIN { exit !(g > 6.9 && g < 7.1) }'
gray_at() { ff -ss 6.5 -i "$1" -frames:v 1 -f rawvideo -pix_fmt gray "$2"; }
gray_at live-zmq.mp4 out.gray
gray_at second.mp4 second.gray
gray_at first.mp4 first.gray
near=$(rawstat mad out.gray second.gray) far=$(rawstat mad out.gray first.gray)
check "live-zmq.mp4 at 6.5 s: the second clip's frame (|out - second| $near, |out - first| $far)" \
    awk -v n="$near" -v f="$far" 'BEGIN { exit !(n < 3 && f > 20) }'

# the show: each stretch from the camera the script names, at the same
# time of that camera (the cameras are on one clock)
for at in 3:0 7:1 12:2 18:0; do
    t=${at%:*} cam=${at#*:}
    ff -ss "$t" -i show.mp4 -frames:v 1 -f rawvideo -pix_fmt gray show.gray
    ff -ss "$t" -i cam$cam.mp4 -frames:v 1 -f rawvideo -pix_fmt gray cam.gray
    check "show.mp4 at $t s: camera $cam's frame (|show - cam$cam| $(rawstat mad show.gray cam.gray))" \
        awk -v d="$(rawstat mad show.gray cam.gray)" 'BEGIN { exit !(d < 3) }'
done

# the manual: FFmpeg's ffmpeg-filters page documents the filter
make -s -C "$BUILD/ffmpeg" doc/ffmpeg-filters.1 >/dev/null 2>&1
MANWIDTH=100 man -l "$BUILD/ffmpeg/doc/ffmpeg-filters.1" 2>/dev/null |
    sed -n '/^   polaroverture$/,/^   pp7*$/p' > section.txt
check "man ffmpeg-filters has the polaroverture section" grep -q "^   polaroverture$" section.txt
for opt in curve x0 y0 duration offset reach timing softness easing invert angle spin transition align; do
    check "man ffmpeg-filters documents $opt" grep -q "^       $opt$" section.txt
done
MANWIDTH=100 man -l "$BUILD/ffmpeg/doc/ffmpeg-filters.1" 2>/dev/null > manual.txt
check "man ffmpeg-filters has the polarmask section" grep -q "^   polarmask$" manual.txt
check "man ffmpeg-filters has the polaroverture_opencl section" grep -q "^   polaroverture_opencl$" manual.txt

# make install puts ffmpeg, ffprobe, zmqsend, the man page and the slideshow
# tool under the prefix; it is the default build's target (another version's
# build directory is made by make check-versions with its own settings)
if [ "$BUILD" != "$TOP/build" ]; then
    ok "make install # SKIP: tested on the default build"
    exit 0
fi
make -s -C "$TOP" install PREFIX="$WORK/prefix" >/dev/null 2>&1
for f in bin/ffmpeg bin/ffprobe bin/zmqsend bin/polaroverture-slideshow share/man/man1/ffmpeg-filters.1; do
    check "make install: $f" test -s "$WORK/prefix/$f"
done
