# The README's examples for the system's FFmpeg, verbatim, with the drop-in
# of make system ($SYSTEM): its ffmpeg, the PyAV program and mpv, on
# H.264/AAC clips of 30 and 25 fps. Each gives 4 s of video (1 s of the
# first, the 1 s transition, the second's last 2 s) and, where it has
# audio, 4 s of audio too; the transition is at 1..2 s and is not a cut.
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

readme_clips 3
# the README's lines, build/system/bin/ made $SYSTEM/bin/
example() {
    readme_example "$1" | sed "s|build/system/bin/|\"\$SYSTEM\"/bin/|"
}
# durations OUT NAME [SLACK]: video and audio 4 s, within a frame (and SLACK)
durations() {
    d=$(awk -v s="${3:-0}" 'BEGIN { print 0.041 + s }')
    v=$(end_of v "$1") a=$(end_of a "$1")
    within "$v" 4 "$d" && within "$a" 4 "$d"
    check_eq "$2: video and audio both 4 s, within a frame (video $v, audio $a)" $? 0
}

# --- ffmpeg
cmd=$(example "The system's FFmpeg" | grep '/bin/ffmpeg ')
check "the README has the system ffmpeg line" test -n "$cmd"
eval "timeout 300 $cmd -nostdin -y -loglevel error" > ffmpeg.log 2>&1
check_eq "system ffmpeg: the README's line runs" $? 0
durations out.mp4 "system ffmpeg"
transition_at out.mp4 first.mp4 second.mp4 1 2 1
mv out.mp4 ffmpeg.mp4

# --- PyAV: the README's program
sed -n '/^### PyAV$/,/^##/p' "$TOP/README.md" | sed -n '/^```python$/,/^```$/p' | sed '1d;$d' > transition.py
check "the README has the PyAV program" test -s transition.py
usage=$(sed -n '/^### PyAV$/,/^##/p' "$TOP/README.md" | tr '\n' ' ' |
        sed -n 's/.*`build\/system\/bin\/python3 \(transition.py [^`]*\)`.*/\1/p')
check_eq "the README says how to run it" "$usage" "transition.py first.mp4 second.mp4 out.mp4"
timeout 300 "$SYSTEM/bin/python3" $usage > pyav.log 2>&1
check_eq "PyAV: the README's program runs" $? 0
sed 's/^/#   /' pyav.log | head -5
v=$(end_of v out.mp4)
check "PyAV: 4 s of video (got $v)" within "$v" 4 0.041
transition_at out.mp4 first.mp4 second.mp4 1 2 1
mv out.mp4 pyav.mp4

# --- mpv, encoding
if [ -x /usr/bin/mpv ]; then
    cmd=$(example "mpv")
    check "the README has the mpv line" test -n "$cmd"
    eval "timeout 300 $cmd --no-config --really-quiet" > mpv.log 2>&1
    check_eq "mpv: the README's line runs" $? 0
    sed 's/^/#   /' mpv.log | head -5
    # (mpv's matroska gives the last frame 1/30 s, and its vorbis packets
    # end up to 2 ms past the samples)
    durations out.mkv "mpv" 0.005
    transition_at out.mkv first.mp4 second.mp4 1 2 1
else
    notok "mpv: /usr/bin/mpv is not installed (tools/install-deps installs it)"
fi
