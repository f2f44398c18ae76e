# A live show through a real server: nginx with the RTMP module on
# 127.0.0.1, two cameras pushed in real time (one over RTMP, one over SRT
# straight to the mixer), the vision mixer of doc/live.md switched by
# zmqsend 0 -> 1 -> 0 -> 1 (the last a cut), its mix published back and
# recorded from the server. The recording must show the right camera at
# each moment, have timestamps without gaps and audio as long as the
# video, and the mixer must keep real time.
. "$TOP/tests/integration/lib.sh"

# the default build only: it has SRT and the network (the minimal profile
# of the other versions has neither), and this takes half a minute
if [ "$BUILD" != "$TOP/build" ] || ! "$FFMPEG" -hide_banner -protocols 2>/dev/null | grep -qx '  srt'; then
    ok "live show through RTMP and SRT # SKIP: not the default build, or no SRT in it"
    exit 0
fi
nginx=$(command -v nginx || echo /usr/sbin/nginx)
module=/usr/lib/nginx/modules/ngx_rtmp_module.so
if [ ! -x "$nginx" ] || [ ! -f "$module" ]; then
    notok "nginx and its RTMP module are installed (tools/install-deps installs nginx and libnginx-mod-rtmp)"
    exit 0
fi

cd "$WORK" || exit 1
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
rtmp_port=$(free_port) srt_port=$(free_port) zmq_port=$(free_port)
server=rtmp://127.0.0.1:$rtmp_port/live

# --- the server, with its own config and pid file here, stopped however
# the test ends
mkdir -p nginx/logs
cat > nginx/nginx.conf <<EOF
load_module $module;
worker_processes 1;
error_log $WORK/nginx/logs/error.log;
events { worker_connections 64; }
rtmp {
    server {
        listen 127.0.0.1:$rtmp_port;
        application live { live on; record off; }
    }
}
EOF
pids=
stop_all() {
    for p in $pids; do kill "$p" 2>/dev/null; done
    [ ! -f nginx/nginx.pid ] || kill "$(cat nginx/nginx.pid)" 2>/dev/null
    wait 2>/dev/null
}
trap stop_all EXIT
if ! "$nginx" -p "$WORK/nginx" -c "$WORK/nginx/nginx.conf" -g "pid $WORK/nginx/nginx.pid;" 2>nginx/start.log; then
    notok "nginx starts with the RTMP module on 127.0.0.1:$rtmp_port"
    sed 's/^/#   /' nginx/start.log
    exit 0
fi
for i in $(seq 1 50); do [ -s nginx/nginx.pid ] && break; sleep 0.1; done
ok "nginx runs the RTMP server on 127.0.0.1:$rtmp_port (pid $(cat nginx/nginx.pid))"

ffbg() {   # LOG ARGS...: an ffmpeg in the background
    log=$1
    shift
    # --foreground: a TERM to timeout reaches ffmpeg once (without it, also
    # through the process group: a second signal aborts ffmpeg's output)
    timeout --foreground 90 "$FFMPEG" -nostdin -y -hide_banner "$@" >"$log" 2>&1 &
    pids="$pids $!"
}

# --- the mixer: doc/live.md's command line, on this test's ports; it
# listens for the SRT camera and waits for the RTMP one
recipe=$(sed -n '/^    build\/bin\/ffmpeg -analyzeduration/,/live\/mix$/p' "$TOP/doc/live.md" | sed 's/^    //; s/ *\\$//' | tr '\n' ' ')
check "doc/live.md has the mixer's command line" test -n "$recipe"
texi=$(sed -n '/^ffmpeg -analyzeduration .*polarswitch/p' "$TOP/doc/polarswitch.texi")
check_eq "doc/polarswitch.texi's live example is the same command line" \
    "$texi" "$(printf '%s\n' "$recipe" | sed 's/  */ /g; s|^build/bin/||; s/ $//')"
# (a camera that leaves an RTMP server leaves its players waiting: the
# mixer gives up on it after 3 s, and then ends)
recipe=$(printf "%s\n" "$recipe" | sed "s|^build/bin/ffmpeg ||; s|rtmp://127.0.0.1/live|$server|g; s|-i $server/cam0|-rw_timeout 3000000 &|; s|127.0.0.1:9000|127.0.0.1:$srt_port|; s|127.0.0.1\\\\\\\\:5601|127.0.0.1\\\\\\\\:$zmq_port|")
# the recorder reads the mix back from the server as it is published, its
# timestamps kept: they are the mixer's
# the mixer first: it listens for the SRT camera and waits for the RTMP
# one, then the cameras together, and the recorder of the mix
eval "timeout 90 \"\$FFMPEG\" -nostdin -y -hide_banner -loglevel verbose -stats $recipe" > mixer.log 2>&1 &
mixer=$!
pids="$pids $mixer"
sleep 1
start=$(date +%s.%N)
ffbg cam0.log -re -f lavfi -i "color=c=red:s=320x240:r=25:d=15,drawbox=x=t*40:y=100:w=20:h=20:c=white:t=fill" \
    -re -f lavfi -i "sine=f=440:d=15:r=48000" -c:v libx264 -preset ultrafast -tune zerolatency -g 25 \
    -c:a aac -f flv "$server/cam0"
ffbg cam1.log -re -f lavfi -i "color=c=blue:s=320x240:r=25:d=15,drawbox=x=280-t*40:y=100:w=20:h=20:c=white:t=fill" \
    -re -f lavfi -i "sine=f=1000:d=15:r=48000" -c:v libx264 -preset ultrafast -tune zerolatency -g 25 \
    -c:a aac -f mpegts "srt://127.0.0.1:$srt_port?mode=caller"
# (it waits for the mix; SIGTERM ends it cleanly once the mix is over)
ffbg rec.log -rw_timeout 20000000 -copyts -i "$server/mix" -c copy rec.mkv
recorder=$!

# the operator: 0 -> 1 -> 0 -> 1, the last a cut, as the mix reaches 3, 6
# and 9 s; every reply is a success
zmq() { echo "polarswitch $1" | timeout 10 "$BUILD/bin/zmqsend" -b "tcp://127.0.0.1:$zmq_port" 2>&1; }
mix_time() {   # the mixer's output time, from its progress lines
    tr '\r' '\n' < mixer.log | sed -n 's/.*time=\([0-9]*\):\([0-9]*\):\([0-9.]*\) .*/\1 \2 \3/p' |
        tail -n 1 | awk '{ print $1 * 3600 + $2 * 60 + $3 }'
}
replies=
for step in "3 switch 1" "6 switch 0" "9 cut 1"; do
    set -- $step
    for i in $(seq 1 300); do
        awk -v t="$(mix_time)" -v at="$1" 'BEGIN { exit !(t + 0 >= at) }' && break
        sleep 0.1
    done
    replies="$replies$(zmq "$2 $3" | tr '\n' ' ')|"
done
check_eq "zmqsend: the three commands taken" "$replies" "0 Success |0 Success |0 Success |"
refused=$(zmq "cut 1" | tr '\n' ' ')
check "zmqsend: a cut to the input shown is refused with the reason ($refused)" \
    sh -c 'echo "$0" | grep -q "^22 Invalid argument input 1 is already shown"' "$refused"

wait $mixer
check_eq "the mixer ends when both cameras have (exit status)" $? 0
# the recorder, once it has the end of the mix: its progress has stood
# still for two seconds (it may lag behind the mix on a busy machine)
rec_time() { tr '\r' '\n' < rec.log | grep -o 'time=[0-9:.]*' | tail -n 1; }
before=
for i in $(seq 1 30); do
    sleep 1
    now=$(rec_time)
    [ "$now" = "$before" ] && [ "$now" = "$(sleep 1; rec_time)" ] && break
    before=$now
done
kill -TERM $recorder 2>/dev/null
wait $recorder

# --- the recording
"$FFPROBE" -v error -select_streams v -show_entries packet=pts_time -of csv=p=0 rec.mkv | sort -n > v.pts
"$FFPROBE" -v error -select_streams a -show_entries packet=pts_time,duration_time -of csv=p=0 rec.mkv > a.pts
check "the recording has 10 s of video at least ($(wc -l < v.pts) frames)" test "$(wc -l < v.pts)" -ge 250
gap=$(awk 'NR > 1 { d = $1 - l; if (d > m) m = d } { l = $1 } END { printf "%.3f", m }' v.pts)
check "video timestamps increase with no gap over 1.5 frames (largest step $gap s)" \
    awk -v g="$gap" 'BEGIN { exit !(g > 0 && g <= 0.060) }'
vend=$(tail -n 1 v.pts | awk '{ printf "%.3f", $1 + 0.04 }')
aend=$(awk -F, '$1 + $2 > e { e = $1 + $2 } END { printf "%.3f", e }' a.pts)
check "audio as long as the video within a frame (audio $aend s, video $vend s)" \
    awk -v a="$aend" -v v="$vend" 'BEGIN { d = a - v; exit !(d < 0.04 && d > -0.04 && a > 10) }'

# the mixer's own times of the switches (its output timeline, which the
# recording keeps)
times=$(sed -n 's/.*Switch from input [0-9] to [0-9] at \([0-9.]*\) s/\1/p; s/.*Cut to input [0-9] at \([0-9.]*\) s/\1/p' mixer.log | tr '\n' ' ')
set -- $times
check_eq "the mixer switched twice and cut once" "$#" 3
s1=${1:-0} s2=${2:-0} c=${3:-0}
# the camera a frame shows: red (cam0), blue (cam1) or a mix, by the share
# of blue in its mean Cb (red's is about 90, blue's 240)
camera_at() {
    ff -copyts -ss "$1" -i rec.mkv -frames:v 1 -f rawvideo -pix_fmt yuv444p - |
        od -An -v -tu1 -w$((320 * 240)) |
        awk 'NR == 2 { for (i = 1; i <= NF; i++) u += $i; f = (u / NF - 90) / 150 }
             END { print (f < 0.15 ? "red" : f > 0.85 ? "blue" : "mix") }'
}
at() { awk -v t="$1" -v d="$2" 'BEGIN { printf "%.3f", t + d }'; }
got=
# p = 0.4 of a circle is most of the frame's middle: a mix
for t in 1.5 "$(at "$s1" -0.5)" "$(at "$s1" 0.4)" "$(at "$s1" 1.5)" \
         "$(at "$s2" 0.4)" "$(at "$s2" 1.5)" "$(at "$c" -0.3)" "$(at "$c" 0.3)"; do
    got="$got $(camera_at "$t")"
done
check_eq "each switch shows the right camera at the right time (at 1.5 s, around $s1, $s2 and the cut at $c)" \
    "$got" " red red mix blue mix red red blue"

# real time over its last 8 s (before, it caught up with what the cameras
# sent while it opened them): output time against wall time between two of
# its progress lines
speed=$(tr '\r' '\n' < mixer.log | sed -n 's/.*time=\([0-9:.]*\) .*elapsed=\([0-9:.]*\).*/\1 \2/p' |
        awk 'function s(t, a) { split(t, a, ":"); return a[1] * 3600 + a[2] * 60 + a[3] }
             { o[NR] = s($1); e[NR] = s($2) }
             END { for (n = 1; o[n] < o[NR] - 0.5; n++) ;
                   for (i = n; i > 1 && e[n] - e[i] < 8; i--) ;
                   if (e[n] - e[i] >= 8) printf "%.3f", (o[n] - o[i]) / (e[n] - e[i]) }')
check "the mixer kept real time (output time ${speed:-?}x the wall time over its last 8 s of output)" \
    awk -v s="${speed:-0}" 'BEGIN { exit !(s >= 0.98) }'
check "the mixer warned of no queue" sh -c '! grep -qi "queue" mixer.log'
