# Live timing through the libavfilter API (tests/integration/live_api.c):
# frames pushed in the order live streams bring them, late and early, and
# what comes out at each step. Built in the FFmpeg tree under test, with
# its flags (the sanitizers' too).
. "$TOP/tests/integration/lib.sh"

tree=$BUILD/ffmpeg
cp "$TOP/tests/integration/live_api.c" "$tree/tools/live_api.c"
# libavfilter's allocations through live_api's wrappers, which fail one
# on demand
wrap=
for f in av_malloc av_mallocz av_realloc av_malloc_array av_realloc_array av_calloc; do
    wrap="$wrap -Wl,--wrap=$f"
done
rm -f "$tree/tools/live_api"
if ! make -C "$tree" TOOLS=tools/live_api "ELIBS=\$(FF_EXTRALIBS)$wrap" tools/live_api >"$WORK/build.log" 2>&1; then
    tail -n 20 "$WORK/build.log"
    notok "live_api builds"
    exit 0
fi
# no thread cache: malloc's bytes in use then count what is freed at once,
# which the leak checks of the allocation failures compare
GLIBC_TUNABLES=glibc.malloc.tcache_count=0 "$tree/tools/live_api"
