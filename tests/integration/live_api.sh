# Live timing through the libavfilter API (tests/integration/live_api.c):
# frames pushed in the order live streams bring them, late and early, and
# what comes out at each step. Built in the FFmpeg tree under test, with
# its flags (the sanitizers' too).
. "$TOP/tests/integration/lib.sh"

tree=$BUILD/ffmpeg
cp "$TOP/tests/integration/live_api.c" "$tree/tools/live_api.c"
if ! make -C "$tree" TOOLS=tools/live_api 'ELIBS=$(FF_EXTRALIBS)' tools/live_api >"$WORK/build.log" 2>&1; then
    tail -n 20 "$WORK/build.log"
    notok "live_api builds"
    exit 0
fi
"$tree/tools/live_api"
