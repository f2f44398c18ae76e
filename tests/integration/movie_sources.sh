# Graphs whose sources are filters (movie, testsrc2 and sine), recorded
# audio only: ffmpeg has no input to feed them, and a sink link that ends
# while avfilter_graph_request_oldest() waits on it (a nullsink, a trim
# before it) made it answer EAGAIN, "feed an input", so that ffmpeg
# aborted with "Assertion best_input >= 0 failed" (concat as polarswitch).
# Now they end cleanly, and an audio-only recording of a mix is the mix's
# audio.
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

# record NAME GRAPH OUT.wav: the graph's [a] alone, exit status 0 and no
# assertion
record() {
    ff -filter_complex "$2" -map "[a]" "$3" 2>"$3.log"
    rc=$?
    check_eq "$1: exit status" "$rc" 0
    check "$1: no assertion" sh -c '! grep -q Assertion "$0"' "$3.log"
    grep -m 2 . "$3.log" | sed 's/^/#   /'
}
# samples FILE.wav: its number of samples
samples() {
    "$FFPROBE" -v error -select_streams a -show_entries stream=duration_ts -of csv=p=0 "$1"
}

# --- lavfi sources: 2 s at 25 fps, sine's 44100 Hz
A="testsrc2=s=160x120:r=25:d=2[v0];sine=f=440:d=2[a0]"
B="smptehdbars=s=160x120:r=25:d=2[v1];sine=f=1000:d=2[a1]"
MIX="$A;$B;[v0][a0][v1][a1]polarswitch=audio=1[v][a]"
record "lavfi, [v] to nullsink" "$MIX;[v]nullsink" lavfi.wav
check_eq "lavfi, [v] to nullsink: the mix's 2 s of audio" "$(samples lavfi.wav)" 88200
record "lavfi, [v] to trim=end_frame=0" "$MIX;[v]trim=end_frame=0,nullsink" lavfi-trim0.wav
record "lavfi, [v] to trim=end_frame=10" "$MIX;[v]trim=end_frame=10,nullsink" lavfi-trim10.wav

# --- movie sources (the full profile: movie, matroska)
if ! "$FFMPEG" -hide_banner -filters 2>/dev/null | grep -q ' movie ' ||
   ! "$FFMPEG" -hide_banner -muxers 2>/dev/null | grep -q ' matroska '; then
    ok "movie sources # SKIP: this build has no movie filter or no matroska"
    exit 0
fi
# a.mkv and b.mkv: 2 s of video at 25 fps and of audio at 48 kHz; short.mkv
# 1 s of video and 2 s of audio
ff -f lavfi -i testsrc2=s=160x120:r=25:d=2 -f lavfi -i sine=f=440:r=48000:d=2 \
    -c:v mpeg4 -c:a pcm_s16le a.mkv
ff -f lavfi -i smptehdbars=s=160x120:r=25:d=2 -f lavfi -i sine=f=1000:r=48000:d=2 \
    -c:v mpeg4 -c:a pcm_s16le b.mkv
ff -f lavfi -i testsrc2=s=160x120:r=25:d=1 -f lavfi -i sine=f=440:r=48000:d=2 \
    -c:v mpeg4 -c:a pcm_s16le short.mkv

# the line, and the mix recorded whole, video and audio
M="movie=a.mkv:s=dv+da[v0][a0];movie=b.mkv:s=dv+da[v1][a1];[v0][a0][v1][a1]polarswitch=audio=1[v][a]"
record "movie, [v] to nullsink" "$M;[v]nullsink" movie.wav
ff -filter_complex "$M" -map "[v]" -c:v mpeg4 whole.mkv -map "[a]" whole.wav
frames=$("$FFPROBE" -v error -count_packets -show_entries stream=nb_read_packets -of csv=p=0 whole.mkv)
check_eq "movie, [v] to nullsink: the audio of the mix recorded whole" "$(samples movie.wav)" "$(samples whole.wav)"
# (48000 / 25 samples a frame)
check_eq "movie, the mix recorded whole: its audio lasts as its $frames frames" \
    "$(samples whole.wav)" "$((frames * 1920))"
record "movie, [v] to trim=end_frame=0" "$M;[v]trim=end_frame=0,nullsink" movie-trim0.wav
# concat in the same shape
C="movie=a.mkv:s=dv+da[v0][a0];movie=b.mkv:s=dv+da[v1][a1];[v0][a0][v1][a1]concat=n=2:v=1:a=1[v][a]"
record "movie, concat, [v] to nullsink" "$C;[v]nullsink" concat.wav
check_eq "movie, concat, [v] to nullsink: both clips' audio" "$(samples concat.wav)" 192000
# one movie whose video ends first: all of its audio
record "movie, video shorter than audio, [v] to nullsink" \
    "movie=short.mkv:s=dv+da[v][a];[v]nullsink" short.wav
check_eq "movie, video shorter than audio: its 2 s of audio" "$(samples short.wav)" 96000
