# The README's examples for the project's own ffmpeg, verbatim, on H.264/AAC
# clips of different rates with audio: each where its text says, and not a
# cut. (real_clips.sh runs the frame-rate line on more pairs; the system's
# FFmpeg, PyAV and mpv examples are in tests/system/readme_system.sh.)
. "$TOP/tests/integration/lib.sh"

# every link of the README to a file of the repository resolves
for link in $(grep -o '](\([^)#:]*\))' "$TOP/README.md" | sed 's/^](//; s/)$//' | sort -u); do
    check "README: the link to $link resolves" test -e "$TOP/$link"
done

if ! "$FFMPEG" -hide_banner -encoders 2>/dev/null | grep -q libx264; then
    ok "README examples # SKIP: this build has no libx264 (a minimal profile)"
    exit 0
fi
cd "$WORK" || exit 1

readme_clips 7

# example TITLE: the README's lines, build/bin/ made this build's
example() {
    readme_example "$1" | sed 's|^build/bin/ffmpeg |"$FFMPEG" -nostdin -y -hide_banner -loglevel error |;
                               s|build/bin/zmqsend|"$BUILD/bin/zmqsend"|'
}
transition() { transition_at "$1" first.mp4 second.mp4 "$2" "$3" "$4"; }

# --- two clips with audio: the transition from 4 to 6 s, audio = video = 11 s
cmd=$(example "Two clips with audio")
check "the README has the two clips example" test -n "$cmd"
eval "timeout 300 $cmd" > two.log 2>&1
check_eq "two clips with audio: runs" "$?" 0
v=$(end_of v out.mp4) a=$(end_of a out.mp4)
within "$v" 11 0.034 && within "$a" 11 0.034
check_eq "two clips with audio: video and audio both 11 s, within a frame (video $v, audio $a)" $? 0
transition out.mp4 4 6 2
mv out.mp4 two.mp4

# --- different frame rates: every frame of both, at the faster rate
cmd=$(example "Different frame rates")
eval "timeout 300 $cmd" > rates.log 2>&1
check_eq "different frame rates: runs" "$?" 0
check_eq "different frame rates: 30 fps, the faster input's; no audio" \
    "$("$FFPROBE" -v error -show_entries stream=codec_type,r_frame_rate -of csv=p=0 out.mp4 | tr '\n' ' ')" \
    "video,30/1 "
# 6 s of the first at 30 fps, then 5 s of the second at 25
check_eq "different frame rates: 180 frames of the first and 125 of the second" \
    "$("$FFPROBE" -v error -count_frames -show_entries stream=nb_read_frames -of csv=p=0 out.mp4)" 305
transition out.mp4 4 6 2
mv out.mp4 rates.mp4

# --- on the GPU: the filter's frames are those of the line above, which
# the CPU made (before encoding: the second clip's frames keep their own
# color properties on the GPU, which makes libx264's output differ)
cmd=$(example "On the GPU (OpenCL)")
check "the README has the OpenCL example" test -n "$cmd"
eval "timeout 300 $cmd" > gpu.log 2>&1
check_eq "OpenCL: runs" "$?" 0
transition gpu.mp4 4 6 2
frames_of() { eval "timeout 300 $(echo "$1" | sed 's/ [a-z]*\.mp4$/ -f framemd5 -/')" 2>/dev/null | grep -v '^#'; }
gpu=$(frames_of "$cmd") cpu=$(frames_of "$(example "Different frame rates")")
check "OpenCL: the CPU line's $(echo "$cpu" | wc -l) frames, before encoding (framemd5)" \
    test -n "$cpu" -a "$gpu" = "$cpu"

# --- the slideshow: 3 s stills around a 2 s clip, 1 s transitions
ff -f lavfi -i "testsrc2=s=320x240" -frames:v 1 a.jpg
ff -f lavfi -i "smptehdbars=s=320x240" -frames:v 1 b.png
ff -f lavfi -i "testsrc=s=320x240:r=25:d=2" -f lavfi -i "sine=f=660:d=2" \
    -c:v libx264 -preset ultrafast -pix_fmt yuv420p -c:a aac -shortest c.mp4
cmd=$(example "A slideshow" | sed 's|^tools/|"$TOP"/tools/|')
check "the README has the slideshow example" test -n "$cmd"
eval "timeout 300 $cmd --ffmpeg \"\$FFMPEG\"" > show.log 2>&1
check_eq "slideshow: runs" "$?" 0
# the stills 3 s each on their own, a transition of 1 s after each; the
# clip's 2 s begin with the second transition
v=$(end_of v show.mp4) a=$(end_of a show.mp4)
within "$v" 9 0.041 && within "$a" "$v" 0.041
check_eq "slideshow: 3 + 1 + 3 + 2 = 9 s of video, the audio as long (video $v, audio $a)" $? 0
gray_at 1.5 show.mp4 s.gray
ff -i a.jpg -f rawvideo -pix_fmt gray a.gray
check "slideshow: the first still at 1.5 s (|show - a.jpg| $(rawstat mad s.gray a.gray))" \
    within "$(rawstat mad s.gray a.gray)" 0 3

# --- the live switch: the mix starts on the first clip, the switch at about
# 2 s makes a 1 s transition to the second, audio following
cmd=$(example "A live switch with polarswitch")
mixer=$(printf '%s\n' "$cmd" | head -n 1) operator=$(printf '%s\n' "$cmd" | sed -n 2p)
check "the README has the live switch and its command" test -n "$mixer" -a -n "$operator"
exec 9>/tmp/polaroverture-zmq-5601.lock
flock 9
eval "timeout 60 $mixer" > mix.log 2>&1 &
pid=$!
sleep 2
reply=$(eval "timeout 10 $operator" 2>&1)
check_eq "live switch: zmqsend's reply" "$reply" "0 Success"
wait $pid
check_eq "live switch: the mixer ends with the clips" "$?" 0
flock -u 9
v=$(end_of v mix.mkv) a=$(end_of a mix.mkv)
within "$v" 7 0.041 && within "$a" 7 0.041
check_eq "live switch: 7 s of video and as much audio, within a frame (video $v, audio $a)" $? 0
# the switch's time, from the mix: the first frame that is not the first clip's
gray_at 0.5 mix.mkv m.gray
gray_at 0.5 first.mp4 f.gray
check "live switch: the first clip at the start (|mix - first| $(rawstat mad m.gray f.gray))" \
    within "$(rawstat mad m.gray f.gray)" 0 3
gray_at 6.5 mix.mkv m.gray
gray_at 6.5 second.mp4 s.gray
check "live switch: the second clip at the end, its own frame of that time (|mix - second| $(rawstat mad m.gray s.gray))" \
    within "$(rawstat mad m.gray s.gray)" 0 3

# --- doc/live.md's live starts: each ffmpeg line with -re and the zmqsend
# line after it, the command two seconds in; 7 s in all, the second clip's
# own frames at the end, and the audio as long where there is audio
exec 8>/tmp/polaroverture-zmq-example.lock
sed -n 's/^    //p' "$TOP/doc/live.md" |
    awk '/\\$/ { sub(/ *\\$/, " "); buf = buf $0; next } { print buf $0; buf = "" }' |
    sed 's/  */ /g' | grep -A1 '^build/bin/ffmpeg -re ' | grep -v '^--$' > live-md.txt
check_eq "doc/live.md has two live starts, each with its command" \
    "$(grep -c '^build/bin/ffmpeg -re' live-md.txt):$(grep -c 'zmqsend$' live-md.txt)" "2:2"
n=0
while IFS= read -r mixer && IFS= read -r operator; do
    n=$((n + 1))
    out=$(printf '%s\n' "$mixer" | awk '{ print $NF }')
    mixer=$(printf '%s\n' "$mixer" | sed 's|^build/bin/ffmpeg |"$FFMPEG" -nostdin -y -hide_banner -loglevel error |')
    operator=$(printf '%s\n' "$operator" | sed 's|build/bin/zmqsend|"$BUILD/bin/zmqsend"|')
    flock 8
    eval "timeout 60 $mixer" > live$n.log 2>&1 &
    pid=$!
    sleep 2
    reply=$(eval "timeout 10 $operator" 2>&1)
    wait $pid
    status=$?
    flock -u 8
    check_eq "doc/live.md, live start $n: zmqsend's reply, the exit status" "$reply:$status" "0 Success:0"
    v=$(end_of v "$out")
    check "doc/live.md, live start $n: $out has the clips' 7 s (got $v)" within "$v" 7 0.041
    if printf '%s\n' "$mixer" | grep -q audio=1; then
        a=$(end_of a "$out")
        check "doc/live.md, live start $n: as much audio (got $a)" within "$a" 7 0.041
    fi
    gray_at 6.5 "$out" m.gray
    gray_at 6.5 second.mp4 s.gray
    check "doc/live.md, live start $n: the second clip's own frame at 6.5 s (|out - second| $(rawstat mad m.gray s.gray))" \
        within "$(rawstat mad m.gray s.gray)" 0 3
done < live-md.txt
