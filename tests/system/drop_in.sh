# make system: the system's own ffmpeg, PyAV and mpv run polaroverture
# through the drop-in libavfilter ($SYSTEM), and give the frames the
# project's own build ($FFMPEG) gives for the same input.
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

sysbin=$SYSTEM/bin
crcs() { awk -F', *' '/^[0-9]/ { print $6 }' "$1"; }
probe() { "$FFPROBE" -v error "$@"; }

# --- ffmpeg -filters: the system's list plus exactly the two filters
/usr/bin/ffmpeg -hide_banner -filters >system.filters 2>&1
"$sysbin/ffmpeg" -hide_banner -filters >dropin.filters 2>&1
# (polaroverture_opencl where the system's libavfilter has OpenCL)
added="polaroverture polarmask polarswitch"
! grep -q -- '--enable-opencl' "$SYSTEM/system.txt" || added="polaroverture polaroverture_opencl polarmask polarswitch"
check_eq "ffmpeg -filters: the drop-in adds $added, nothing else" \
    "$(diff system.filters dropin.filters | sed -n 's/^> *[^ ]* *\([a-z0-9_]*\) .*/\1/p' | tr '\n' ' ')$(diff system.filters dropin.filters | grep -c '^<')" \
    "$added 0"
check_eq "ffmpeg -filters: as many filters as the system's plus $(echo $added | wc -w)" \
    "$(grep -c -- '->' dropin.filters)" "$(($(grep -c -- '->' system.filters) + $(echo $added | wc -w)))"
# the library itself: same soname, same exported symbols and versions
syslib=$(sed -n 's/^library //p' "$SYSTEM/system.txt")
exports() { objdump -T "$1" | awk '$2 == "g" && $(NF - 1) ~ /^LIBAV/ { print $(NF - 1), $NF }' | sort; }
soname() { objdump -p "$1" | awk '$1 == "SONAME" { print $2 }'; }
check_eq "the drop-in has the system library's soname" \
    "$(soname "$SYSTEM"/lib/libavfilter.so.*)" "$(soname "$syslib")"
check "the drop-in exports the system library's $(exports "$syslib" | wc -l) symbols, with their versions" \
    test -n "$(exports "$syslib")" -a "$(exports "$SYSTEM"/lib/libavfilter.so.*)" = "$(exports "$syslib")"
"$sysbin/ffmpeg" -hide_banner -version >version.txt 2>&1
check_eq "the wrapper runs the system's ffmpeg (its version), no library configuration mismatch" \
    "$(grep -c 'mismatch' version.txt):$(head -n 1 version.txt | awk '{ print $2, $3 }' | grep -c "version $(sed -n 's/^package libavfilter[-a-z]*[0-9]* [0-9]*://p' "$SYSTEM/system.txt" | head -n 1)")" "0:1"

# --- H.264 + AAC clips (25 and 30 fps), transition to H.264 + AAC
ff -f lavfi -i testsrc2=s=320x180:r=25:d=3 -f lavfi -i sine=f=440:d=3 \
    -c:v libx264 -pix_fmt yuv420p -c:a aac -shortest a.mp4
ff -f lavfi -i smptehdbars=s=320x180:r=30:d=3 -f lavfi -i sine=f=660:d=3 \
    -c:v libx264 -pix_fmt yuv420p -c:a aac -shortest b.mp4
graph="[0:v][1:v]polaroverture=curve=rose3:offset=1:duration=1"
"$sysbin/ffmpeg" -nostdin -y -v error -i a.mp4 -i b.mp4 \
    -filter_complex "$graph[v];[0:a][1:a]acrossfade=d=1[a]" -map '[v]' -map '[a]' \
    -fps_mode passthrough -c:v libx264 -c:a aac out.mp4
check_eq "system ffmpeg: H.264 + AAC clips to H.264 + AAC (exit status)" $? 0
check_eq "system ffmpeg: the output's streams" \
    "$(probe -show_entries stream=codec_name,width,height -of csv=p=0 out.mp4 | tr '\n' ' ')" \
    "h264,320,180 aac "
# the transition itself, before encoding: the same frames as the project's
# own build (both decode the H.264 exactly)
"$sysbin/ffmpeg" -nostdin -y -v error -i a.mp4 -i b.mp4 -filter_complex "$graph" \
    -an -bitexact -f framecrc dropin.crc
ff -i a.mp4 -i b.mp4 -filter_complex "$graph" -an -bitexact -f framecrc own.crc
check "system ffmpeg: the transition's frames, as the project's build (CRC of each of $(crcs own.crc | wc -l) frames)" \
    test -n "$(crcs own.crc)" -a "$(crcs dropin.crc)" = "$(crcs own.crc)"
# the mixer too: a switch and a cut, with audio, as the project's build (in
# one graph: ffmpeg's own inputs would come as its threads push them)
mix="testsrc2=s=320x180:r=25:d=3,format=yuv420p[v0];sine=f=440:d=3[a0];
smptehdbars=s=320x180:r=30:d=3,format=yuv420p[v1];sine=f=660:d=3[a1];
[v0][a0][v1][a1]polarswitch=audio=1:duration=0.6[v][a];[v]sendcmd=c='0.8 polarswitch switch 1; 2 polarswitch cut 0'[vs]"
"$sysbin/ffmpeg" -nostdin -y -v error -filter_complex "$mix" -map '[vs]' -map '[a]' \
    -bitexact -f framecrc dropin-mix.crc
ff -filter_complex "$mix" -map '[vs]' -map '[a]' -bitexact -f framecrc own-mix.crc
# (0.8 + 0.6 s of the first at 25 fps, 0.6 s of the second at 30, 1 s of
# the first: 78 frames)
vcrcs() { awk -F', *' '$1 == 0 { print $6 }' "$1"; }
check "system ffmpeg: polarswitch's video as the project's build (CRC of each of $(vcrcs own-mix.crc | wc -l) frames)" \
    test "$(vcrcs own-mix.crc | wc -l)" -eq 78 -a "$(vcrcs dropin-mix.crc)" = "$(vcrcs own-mix.crc)"
# (the audio's samples differ in their last bit between FFmpeg versions,
# from sine and the conversion to s16 on)
acount() { grep -c '^1,' "$1"; }
check_eq "system ffmpeg: polarswitch's audio, as many frames as the project's build" \
    "$(acount dropin-mix.crc)" "$(acount own-mix.crc)"
check_eq "system ffmpeg: H.264 out has every frame" \
    "$(probe -count_frames -select_streams v -show_entries stream=nb_read_frames -of csv=p=0 out.mp4)" \
    "$(crcs own.crc | wc -l)"

# --- PyAV (python3-av): buffer sources -> polaroverture -> buffersink
W=96 H=64 N=15
ff -f lavfi -i testsrc2=s=${W}x$H:r=25:d=0.6 -pix_fmt gray -f rawvideo A.gray
ff -f lavfi -i smptehdbars=s=${W}x$H:r=25:d=0.6 -pix_fmt gray -f rawvideo B.gray
opts="curve=cardioid:softness=0.3:duration=0.4"
"$sysbin/python3" "$TOP/tests/system/pyav_graph.py" A.gray B.gray $W $H $N "$opts" pyav.gray >pyav.pts
check_eq "PyAV: the graph runs (exit status)" $? 0
ff -f rawvideo -pix_fmt gray -s ${W}x$H -r 25 -i A.gray -f rawvideo -pix_fmt gray -s ${W}x$H -r 25 -i B.gray \
    -filter_complex "[0][1]polaroverture=$opts" -f rawvideo own.gray
check_eq "PyAV: $N frames, pts 0..$((N - 1))" "$(tr '\n' ' ' <pyav.pts)" "$(seq 0 $((N - 1)) | tr '\n' ' ')"
check "PyAV: the blended frames are the project's build's, sample for sample" cmp -s pyav.gray own.gray
head -c $((W * H)) A.gray >A.first
tail -c $((W * H)) B.gray >B.last
check "PyAV: the first frame is A's, the last B's" \
    sh -c 'head -c '$((W * H))' pyav.gray | cmp -s - A.first && tail -c '$((W * H))' pyav.gray | cmp -s - B.last'

# --- mpv: two files, --lavfi-complex, encode mode (both 25 fps: mpv's
# encoder drops frames of a mixed-rate output that it would show twice)
if [ -x "$sysbin/mpv" ]; then
    ff -f lavfi -i testsrc=s=320x180:r=25:d=3 -c:v libx264 -pix_fmt yuv420p c.mp4
    graph="polaroverture=curve=rose3:offset=1:duration=1"
    timeout 120 "$sysbin/mpv" --no-config --really-quiet a.mp4 --external-file=c.mp4 \
        --lavfi-complex="[vid1][vid2]$graph[vo]" \
        --no-audio --o=mpv.mkv --of=matroska --ovc=rawvideo >mpv.log 2>&1
    check_eq "mpv: encodes the transition (exit status)" $? 0
    ff -i mpv.mkv -f framecrc mpv.crc
    ff -i a.mp4 -i c.mp4 -filter_complex "[0:v][1:v]$graph" -an -bitexact -f framecrc own-mpv.crc
    check "mpv: the frames of the project's build (CRC of each of $(crcs own-mpv.crc | wc -l) frames)" \
        test -n "$(crcs own-mpv.crc)" -a "$(crcs mpv.crc)" = "$(crcs own-mpv.crc)"
else
    notok "mpv: /usr/bin/mpv is not installed (tools/install-deps installs it)"
fi

# --- the guard: a drop-in built for another FFmpeg refuses to run
mkdir -p old/lib
sed 's/^\(package libavfilter[-a-z]*[0-9]*\) .*/\1 7:0.0.0-0/' "$SYSTEM/system.txt" >old/system.txt
cp "$SYSTEM"/lib/libavfilter.so.* old/lib/
"$TOP/tools/system-ffmpeg" install old "$WORK/old/installed" "$WORK/old/bin" "" 2>/dev/null
out=$("$WORK/old/bin/ffmpeg" -version 2>&1)
rc=$?
check_eq "upgraded system FFmpeg: the wrapper refuses (exit status)" $rc 1
check "upgraded system FFmpeg: the wrapper names the versions" sh -c 'echo "$0" | grep -q "libavfilter[0-9]* is .* now; the libavfilter in .* was built for 7:0.0.0-0"' "$out"
check "upgraded system FFmpeg: says to rerun make system, runs no ffmpeg" \
    sh -c 'echo "$0" | grep -q "run '"'make system'"' again" && ! echo "$0" | grep -q "^ffmpeg version"' "$out"
check_eq "tools/system-ffmpeg check: the installed FFmpeg is the one built for" \
    "$("$TOP/tools/system-ffmpeg" check "$SYSTEM" 2>&1; echo $?)" 0

# --- make install-system / uninstall-system: exactly their files, under PREFIX
prefix=$WORK/prefix
mkdir -p "$prefix/bin"
echo keep >"$prefix/bin/ffmpeg"
make -s -C "$TOP" install-system PREFIX="$prefix" >install.log 2>&1
check_eq "make install-system (exit status)" $? 0
installed=$(cd "$prefix" && find . -type f | sort | tr '\n' ' ')
want="./bin/ffmpeg ./bin/polaroverture-ffmpeg ./bin/polaroverture-ffprobe"
for p in ffplay mpv python3; do [ ! -x /usr/bin/$p ] || want="$want ./bin/polaroverture-$p"; done
want="$want ./lib/polaroverture/check-system ./lib/polaroverture/$(cd "$SYSTEM/lib" && ls libavfilter.so.*)"
check_eq "make install-system: the library, its guard and the wrappers" \
    "$installed" "$(echo $want | tr ' ' '\n' | sort | tr '\n' ' ')"
check "make install-system: the installed ffmpeg has the filter" \
    sh -c '"$0/bin/polaroverture-ffmpeg" -hide_banner -h filter=polaroverture 2>&1 | grep -q "^Filter polaroverture"' "$prefix"
make -s -C "$TOP" uninstall-system PREFIX="$prefix" >uninstall.log 2>&1
check_eq "make uninstall-system: only what install-system wrote is gone" \
    "$(cd "$prefix" && find . | sort | tr '\n' ' ')" ". ./bin ./bin/ffmpeg ./lib "
