# polaroverture_opencl: downloaded, its frames are polaroverture's, bit for
# bit, for each kind of edge, each format family and a command mid-stream;
# the errors say what to add.
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

if ! "$FFMPEG" -hide_banner -buildconf 2>/dev/null | grep -q -- '--enable-opencl'; then
    ok "polaroverture_opencl # SKIP: this build has no OpenCL"
    exit 0
fi
check "the build has polaroverture_opencl" sh -c \
    '"$0" -hide_banner -filters 2>/dev/null | grep -q " polaroverture_opencl "' "$FFMPEG"
# an OpenCL build is tested on a device: pocl (tools/install-deps) if no other
if ! ff -v verbose -init_hw_device opencl=gpu -filter_complex testsrc2=s=16x16:d=0.04 \
        -f framecrc /dev/null 2>device.log; then
    notok "an OpenCL device (pocl-opencl-icd): $(tail -n 1 device.log)"
    exit 0
fi
ok "an OpenCL device: $(sed -n 's/^\[[A-Za-z]* @ [^]]*\] [0-9]*\.[0-9]*: //p' device.log | head -n 1)"

GPU="-init_hw_device opencl=gpu -filter_hw_device gpu"
# same FORMAT OPTIONS [SIZE] [PRE]: the transition of two sources on the GPU
# and on the CPU (PRE before the main input's upload: sendcmd), compared
same() {
    fmt=$1 opts=$2 size=${3:-96x64} pre=${4:-}
    a="testsrc2=s=$size:r=25:d=1${pre:+,$pre}"
    b="smptehdbars=s=$size:r=25:d=1"
    gpu=$(ff $GPU -filter_complex "$a,format=$fmt,hwupload[a];$b,format=$fmt,hwupload[b];[a][b]polaroverture_opencl=$opts,hwdownload,format=$fmt" \
          -bitexact -f framecrc - 2>gpu.log | awk -F', *' '/^[0-9]/ { print $2, $6 }')
    cpu=$(crc_of "$(echo "$a" | sed 's/polaroverture_opencl/polaroverture/g'),format=$fmt[a];$b,format=$fmt[b];[a][b]polaroverture=$opts")
    # 30 frames (the second input from 0.2 s for 1 s), the transition's
    # unlike either end
    n=$(echo "$cpu" | wc -l) distinct=$(echo "$cpu" | awk '{ print $2 }' | sort -u | wc -l)
    if [ -n "$cpu" ] && [ "$gpu" = "$cpu" ] && [ "$n" -eq 30 ] && [ "$distinct" -ge 8 ]; then
        ok "$fmt $size, $opts${pre:+, $pre}: the CPU filter's $n frames ($distinct different)"
    else
        notok "$fmt $size, $opts${pre:+, $pre}: the CPU filter's frames (got $(echo "$gpu" | wc -l), $n of the CPU's, $distinct different)"
        tail -n 3 gpu.log | sed 's/^/#   /'
        echo "$gpu" > gpu.crc
        echo "$cpu" > cpu.crc
        diff gpu.crc cpu.crc | head -n 6 | sed 's/^/#   /'
    fi
}

# the edges: hard, soft, inverted, eased, spinning, area timing, fade
O=offset=0.2:duration=0.6
for opts in "$O" "$O:softness=0.3" "$O:invert=1" "$O:invert=1:softness=0.4" "$O:easing=inout" \
            "$O:spin=2:curve=rose3" "$O:spin=3:softness=0.5:curve=cardioid" "$O:curve=rose3:timing=area" \
            "$O:curve=rose3:timing=area:softness=0.3" "$O:transition=fade" "$O:curve=lemniscate:angle=half:x0=0:y0=H"; do
    same yuv420p "$opts"
done
# the format families: 4:2:0 with alpha, 4:2:2, 4:4:4 of odd size, 16 bits,
# GBR with alpha, gray
for fmt in yuva420p yuv422p yuv440p gbrap gray gray16 yuv444p16 yuva444p16 gbrap16; do
    same "$fmt" "$O:softness=0.2:spin=1"
done
same yuv444p "$O:softness=0.2" 97x63
same gbrp16 "$O:curve=cossin" 97x63
# commands mid-transition: a new shape (uploaded again) and a new edge
same yuv420p "$O" 96x64 "sendcmd=c='0.4 polaroverture_opencl curve rose3;0.5 polaroverture_opencl softness 0.3'"

# nv12 and p010 need two-channel (CL_RG) images. They are compared with the
# CPU filter on the same samples in planar layout: nv12 as yuv420p (a
# lossless reordering), p010's 16-bit words as yuv420p16 (read as p016,
# whose layout is p010's, so that no sample is rescaled)
if ff $GPU -filter_complex testsrc2=s=64x48:d=0.04,format=nv12,hwupload,hwdownload,format=nv12 \
        -f framecrc /dev/null 2>/dev/null; then
    a="testsrc2=s=96x64:r=25:d=1,format=yuv420p" b="smptehdbars=s=96x64:r=25:d=1,format=yuv420p"
    opts="$O:softness=0.3"
    gpu=$(ff $GPU -filter_complex "$a,format=nv12,hwupload[a];$b,format=nv12,hwupload[b];[a][b]polaroverture_opencl=$opts,hwdownload,format=nv12,format=yuv420p" \
          -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }')
    cpu=$(crc_of "$a,format=nv12,format=yuv420p[a];$b,format=nv12,format=yuv420p[b];[a][b]polaroverture=$opts")
    check "nv12, $opts: the CPU filter's $(echo "$cpu" | wc -l) frames on yuv420p" test -n "$cpu" -a "$gpu" = "$cpu"
    raw="-f rawvideo -s 96x64 -r 25"
    ff -filter_complex "$a,format=p010le" -f rawvideo a.p010 && ff -filter_complex "$b,format=p010le" -f rawvideo b.p010
    ff $GPU $raw -pix_fmt p010le -i a.p010 $raw -pix_fmt p010le -i b.p010 \
        -filter_complex "[0]hwupload[a];[1]hwupload[b];[a][b]polaroverture_opencl=$opts,hwdownload,format=p010le" -f rawvideo out.p010
    gpu=$(ff $raw -pix_fmt p016le -i out.p010 -vf format=yuv420p16le -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }')
    cpu=$(ff $raw -pix_fmt p016le -i a.p010 $raw -pix_fmt p016le -i b.p010 \
          -filter_complex "[0]format=yuv420p16le[a];[1]format=yuv420p16le[b];[a][b]polaroverture=$opts" -bitexact -f framecrc - |
          awk -F', *' '/^[0-9]/ { print $2, $6 }')
    check "p010, $opts: the CPU filter's $(echo "$cpu" | wc -l) frames on yuv420p16 of the same words" test -n "$cpu" -a "$gpu" = "$cpu"
else
    # (opencl_oclgrind.sh runs them on a device that has them)
    if [ -n "${OPENCL_TWO_CHANNEL-}" ]; then
        notok "nv12 and p010: this OpenCL device has two-channel (CL_RG) images"
    else
        ok "nv12 # SKIP: this OpenCL device has no two-channel (CL_RG) images"
        ok "p010 # SKIP: this OpenCL device has no two-channel (CL_RG) images"
    fi
    # hwupload converts p010 to a format the device has (5.1: yuv420p16,
    # 9.0: yuv444p10msb): polaroverture_opencl takes it, or the error says
    # why, and does not offer p010
    graph="testsrc2=s=96x64:d=0.2,format=p010,hwupload[a];smptehdbars=s=96x64:d=0.2,format=p010,hwupload[b];[a][b]polaroverture_opencl,hwdownload"
    ff -v verbose $GPU -filter_complex "$graph" -f null - >p010-verbose.log 2>&1
    fmt=$(sed -n 's/.* fmt:p010le .* -> .* fmt:\([a-z0-9]*\) .*/\1/p' p010-verbose.log | head -n 1)
    if [ -z "$fmt" ]; then
        notok "p010 without two-channel images: the format hwupload converts it to"
    elif ff $GPU -filter_complex "$graph,format=$fmt" -f framecrc /dev/null 2>p010.log; then
        ok "p010 without two-channel images: converted on upload to $fmt, which polaroverture_opencl takes"
    else
        check_eq "p010 without two-channel images: the error says why" \
            "$(sed -n 's/^\[[^]]* @ [^]]*\] //; /cannot be blended/p' p010.log)" \
            "OpenCL frames of $fmt cannot be blended: the formats are polaroverture's (8- and 16-bit planar YUV, with alpha, GBR(A)P, gray); nv12, p010 and p016 need two-channel (CL_RG) images, which this OpenCL device has not, so hwupload converts them to a format it has: convert to one of polaroverture's before hwupload (e.g. format=yuv420p16 for p010)"
    fi
fi

# --- errors
out=$(ff -filter_complex "testsrc2=s=96x64:d=0.2[a];smptehdbars=s=96x64:d=0.2[b];[a][b]polaroverture_opencl" -f framecrc /dev/null 2>&1)
rc=$?
check "software frames: a clean error (exit status $rc)" failed_cleanly "$rc"
check "software frames: the error says to upload them to an OpenCL device" sh -c 'echo "$0" | grep -q "$1"' "$out" \
    "The main input has yuv420p frames, not OpenCL frames: upload them to an OpenCL device with hwupload (with -init_hw_device opencl=gpu -filter_hw_device gpu)"
out=$(ff $GPU -filter_complex "testsrc2=s=96x64:d=0.2,format=yuv420p,hwupload[a];smptehdbars=s=96x64:d=0.2,format=yuv444p,hwupload[b];[a][b]polaroverture_opencl" -f framecrc /dev/null 2>&1)
rc=$?
check "OpenCL frames of two formats: a clean error (exit status $rc)" failed_cleanly "$rc"
check "OpenCL frames of two formats: the error names both" sh -c 'echo "$0" | grep -q "$1"' "$out" \
    "The main input's OpenCL frames hold yuv420p but the second input's hold yuv444p: both must hold the same format (a format filter before hwupload)"
# refused NAME GRAPH MESSAGE: GRAPH, with the device, fails cleanly, and
# one line of the log is MESSAGE (after its "[filter @ address] ")
refused() {
    ff $GPU -filter_complex "$2" -f framecrc /dev/null 2>refused.log
    rc=$?
    check "$1: a clean error (exit status $rc)" failed_cleanly "$rc"
    if sed 's/^\[[^]]* @ [^]]*\] //' refused.log | grep -qxF "$3"; then
        ok "$1: the error says what to do"
    else
        notok "$1: the error says \"$3\""
        head -n 3 refused.log | sed 's/^/#   /'
    fi
}
sw=yuv420p,hwupload
refused "software frames before hwdownload" \
    "testsrc2=s=96x64:d=0.2[a];smptehdbars=s=96x64:d=0.2[b];[a][b]polaroverture_opencl,hwdownload,format=yuv420p" \
    "The main input has yuv420p frames, not OpenCL frames: upload them to an OpenCL device with hwupload (with $GPU)"
refused "only the second input uploaded" \
    "testsrc2=s=96x64:d=0.2,format=yuv420p[a];smptehdbars=s=96x64:d=0.2,format=$sw[b];[a][b]polaroverture_opencl,hwdownload,format=yuv420p" \
    "The main input has yuv420p frames, not OpenCL frames: upload them to an OpenCL device with hwupload (with $GPU)"
refused "only the main input uploaded" \
    "testsrc2=s=96x64:d=0.2,format=$sw[a];smptehdbars=s=96x64:d=0.2,format=yuv420p[b];[a][b]polaroverture_opencl,hwdownload,format=yuv420p" \
    "The second input has yuv420p frames, not OpenCL frames: upload them to an OpenCL device with hwupload (with $GPU)"
refused "a software filter after it, no hwdownload" \
    "testsrc2=s=96x64:d=0.2,format=$sw[a];smptehdbars=s=96x64:d=0.2,format=$sw[b];[a][b]polaroverture_opencl,format=yuv420p" \
    "The output's frames are OpenCL frames but what follows takes yuv420p frames: download them with hwdownload (hwdownload,format=yuv420p)"
out=$(ff -filter_complex "testsrc2=s=96x64:d=0.2,format=yuv420p,hwupload[a];smptehdbars=s=96x64:d=0.2,format=yuv420p,hwupload[b];[a][b]polaroverture_opencl" -f framecrc /dev/null 2>&1)
rc=$?
check "no OpenCL device: a clean error (exit status $rc)" failed_cleanly "$rc"
# hwupload's own message: what to add is a device
check "no OpenCL device: the error asks for a device" sh -c 'echo "$0" | grep -q "hardware device"' "$out"

[ -z "${OPENCL_DOC_LINES-}" ] || return 0

# --- an OpenCL call that fails mid-frame (tests/integration/opencl_fail.c,
# preloaded: not under Oclgrind, which preloads its own): the error names
# it, and the filter finishes its queue, whose commands may still use the
# frames it frees, before anything else is done with it
if cc -O2 -shared -fPIC -o opencl_fail.so "$TOP/tests/integration/opencl_fail.c" -ldl; then
    # failing NAME CALL MESSAGE: the second call of CALL fails
    failing() {
        rm -f cl.log
        env LD_PRELOAD="$WORK/opencl_fail.so" PO_CL_FAIL="$2 2" PO_CL_LOG="$WORK/cl.log" \
            ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0" \
            timeout 300 "$FFMPEG" -nostdin -y -hide_banner -loglevel error $GPU -filter_complex "testsrc2=s=96x64:r=25:d=1,format=$sw[a];smptehdbars=s=96x64:r=25:d=1,format=$sw[b];[a][b]polaroverture_opencl=offset=0.2:duration=0.2,hwdownload,format=yuv420p" \
            -f framecrc /dev/null 2>failing.log
        rc=$?
        check "$1 fails: a clean error (exit status $rc)" failed_while_filtering "$rc"
        check_eq "$1 fails: the error" \
            "$(sed -n 's/^\[Parsed_polaroverture_opencl[^]]*\] //p' failing.log | head -n 1)" "$3"
        check_eq "$1 fails: the queue finished, then released" "$(cat cl.log 2>/dev/null | tr '\n' ' ')" "fail finish release "
    }
    failing "the kernel of a plane" clEnqueueNDRangeKernel "Failed to enqueue the kernel for plane 1: -5."
    failing "the copy of a plane of the second input" clEnqueueCopyImage "Failed to copy plane 1: -5."
    failing "the upload of the masks" clEnqueueWriteBuffer "Failed to upload the masks: -5."
else
    notok "tests/integration/opencl_fail.c compiles (the OpenCL headers)"
fi

# --- doc/opencl.md's lines: the upload one gives the CPU filter's frames;
# the VAAPI and NVIDIA ones run where there is such a device, and where
# there is none, a build with the hardware paths names the device missing
ff -filter_complex "testsrc2=s=320x240:r=25:d=4,format=yuv420p" -c:v mpeg4 -q:v 5 first.mp4
ff -filter_complex "smptehdbars=s=320x240:r=25:d=4,format=yuv420p" -c:v mpeg4 -q:v 5 second.mp4
sed -n 's/^    //p' "$TOP/doc/opencl.md" |
    awk '/\\$/ { sub(/ *\\$/, " "); buf = buf $0; next } { print buf $0; buf = "" }' | grep -E '^build/bin/ffmpeg ' > doc-lines.txt
check_eq "doc/opencl.md has its three command lines" "$(wc -l < doc-lines.txt | tr -d ' ')" 3
# doc_line N LOG: run doc/opencl.md's Nth line with this build's ffmpeg
doc_line() {
    line=$(sed -n "$1p" doc-lines.txt)
    eval "timeout 300 \"\$FFMPEG\" -nostdin -y -hide_banner -loglevel error ${line#build/bin/ffmpeg }" > "$2" 2>&1
}
upload=$(sed -n 1p doc-lines.txt)
cpu=$(echo "$upload" | sed 's/,hwupload//g; s/polaroverture_opencl=/polaroverture=/; s/,hwdownload,format=yuv420p//; s/gpu-rose\.mp4/cpu-rose.mp4/')
doc_line 1 doc1.log
check_eq "doc/opencl.md, the upload line: runs" "$?" 0
eval "timeout 300 \"\$FFMPEG\" -nostdin -y -hide_banner -loglevel error ${cpu#build/bin/ffmpeg }" > doc1cpu.log 2>&1
check_eq "doc/opencl.md, the upload line: the CPU filter's frames, decoded" \
    "$(ff -i gpu-rose.mp4 -f framemd5 - | grep -v '^#')" "$(ff -i cpu-rose.mp4 -f framemd5 - | grep -v '^#')"
# hw_line N NAME TYPE PRESENT MESSAGE: the line of a hardware path
hw_line() {
    if ! "$FFMPEG" -hide_banner -init_hw_device list | grep -qx "$3"; then
        ok "doc/opencl.md, the $2 line # SKIP: this build has no $3 devices (not the full profile)"
    elif [ "$4" = yes ]; then
        doc_line "$1" doc$1.log
        check_eq "doc/opencl.md, the $2 line: runs" "$?" 0
    else
        doc_line "$1" doc$1.log
        rc=$?
        # the system's ffmpeg has not got this project's messages
        msg=$5
        [ -z "${DROP_IN-}" ] || msg=$(grep -m 1 '^Device creation failed: ' doc$1.log)
        if failed_cleanly $rc && [ -n "$msg" ] && grep -qxF "$msg" doc$1.log; then
            ok "doc/opencl.md, the $2 line: no device here, and ffmpeg says so (\"$msg\")"
        else
            notok "doc/opencl.md, the $2 line: no device here, and ffmpeg says so (exit status $rc)"
            tail -n 3 doc$1.log | sed 's/^/#   /'
        fi
    fi
}
hint="check that it exists and that its driver is installed (-v verbose tells what was tried)."
hw_line 2 VAAPI vaapi "$([ -e /dev/dri/renderD128 ] && echo yes)" "Cannot open the vaapi device /dev/dri/renderD128: $hint"
hw_line 3 NVIDIA cuda "$(/sbin/ldconfig -p 2>/dev/null | grep -q 'libcuda\.so\.1 ' && echo yes)" \
    "Cannot open a cuda device: check that there is one and that its driver is installed (-v verbose tells what was tried)."
