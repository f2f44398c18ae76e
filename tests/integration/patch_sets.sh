# tools/patch-set: every supported version has its patch set, a source tree
# gets the set of its filter API, and an unsupported version a clear error.
. "$TOP/tests/integration/lib.sh"

for v in $(awk '!/^#/ && NF { print $1 }' "$TOP/tools/ffmpeg-versions"); do
    set=$("$TOP/tools/patch-set" "$v")
    check "FFmpeg $v: patches/$set has the registration patches" \
        test -f "$TOP/patches/$set/libavfilter-allfilters.c.patch"
done
check_eq "9.0.2 takes the 8.0+ set" "$("$TOP/tools/patch-set" 9.0.2)" "ffmpeg-8.0+"
check_eq "7.1.5 takes the 7.1 set" "$("$TOP/tools/patch-set" 7.1.5)" "ffmpeg-7.1"
check_eq "5.1.9 takes the 5.1 set" "$("$TOP/tools/patch-set" 5.1.9)" "ffmpeg-5.1"
check_eq "6.1 (untested) takes the 5.1 set" "$("$TOP/tools/patch-set" 6.1)" "ffmpeg-5.1"
# the tree under test: its own allfilters.c decides, as for --ffmpeg-source
case $("$FFMPEG" -hide_banner -version | awk 'NR == 1 { print $3 }') in
    5.*) want=ffmpeg-5.1 ;;
    7.*) want=ffmpeg-7.1 ;;
    *) want=ffmpeg-8.0+ ;;
esac
check_eq "the tested tree is recognised by its allfilters.c" \
    "$("$TOP/tools/patch-set" --source "$BUILD/ffmpeg")" "$want"
out=$("$TOP/tools/patch-set" 4.4 2>&1)
rc=$?
check_eq "4.4: refused" "$rc" 1
check_eq "4.4: the error names the supported versions" "$out" \
    "patch-set: no patches for FFmpeg 4.4: the supported versions are 5.1, 7.1, 8.x and 9.x"
out=$("$TOP/tools/patch-set" --source "$WORK" 2>&1)
check_eq "a directory without FFmpeg: the error says what is missing" "$out" \
    "patch-set: cannot tell the filter API of $WORK (no 'extern const FFFilter/AVFilter ff_' in libavfilter/allfilters.c)"
