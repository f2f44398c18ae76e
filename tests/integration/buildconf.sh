# The default build is an ffmpeg a user can work with: the components that
# real pipelines meet are there (a minimal profile build is skipped).
. "$TOP/tests/integration/lib.sh"

if ! "$FFMPEG" -hide_banner -buildconf 2>/dev/null | grep -q -- '--enable-libx264'; then
    ok "the full build's components # SKIP: a minimal profile build"
    exit 0
fi
# has KIND NAME...: each NAME is listed by ffmpeg -KIND
has() {
    kind=$1
    shift
    list=$("$FFMPEG" -hide_banner "-$kind" 2>/dev/null)
    for name; do
        if echo "$list" | grep -qE "^ *([A-Z.]+ +)?$name( |$)"; then
            ok "$kind: $name"
        else
            notok "$kind: $name"
        fi
    done
}
has decoders h264 hevc vp8 vp9 libdav1d mpeg2video prores dnxhd ffv1 mjpeg png webp gif tiff rawvideo \
    aac mp3float opus vorbis flac ac3 pcm_s16le
has encoders libx264 libx265 libvpx libvpx-vp9 aac libopus libmp3lame flac png mjpeg ffv1 prores_ks
has demuxers mov,mp4,m4a,3gp,3g2,mj2 matroska,webm mpegts flv avi nut ogg wav mp3 image2 image2pipe yuv4mpegpipe concat hls
has muxers mp4 mov matroska webm mpegts flv avi nut ogg wav mp3 image2 image2pipe yuv4mpegpipe hls segment
has protocols file pipe fd tcp udp rtp
has filters polaroverture polarmask xfade drawtext scale fps overlay afade adelay apad acrossfade
check "-buildconf says GPL" sh -c '"$0" -hide_banner -buildconf 2>&1 | grep -q -- --enable-gpl' "$FFMPEG"
# drawtext with the system's fonts (fontconfig), around the filter
ff -filter_complex "testsrc2=s=160x90:d=0.4[a];smptehdbars=s=160x90:d=0.4[b];[a][b]polaroverture=duration=0.2,drawtext=text=polaroverture:fontcolor=white:fontsize=20" \
    -f null -
check_eq "drawtext after the filter, with fontconfig's default font: exit status 0" $? 0
