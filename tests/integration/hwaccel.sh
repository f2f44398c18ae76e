# The hardware paths around polaroverture_opencl. Every build: a device
# type it has not got is refused as such (FFmpeg said "Cannot allocate
# memory"). The full profile: ffmpeg lists VAAPI, QSV, DRM, CUDA and OpenCL,
# has the decoders, encoders and filters of a GPU pipeline, and a device
# that this machine has not got gets an error that says what to check.
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

# run ffmpeg ARGS...: its status in $rc, its messages in $out
run() {
    out=$(timeout 60 "$FFMPEG" -nostdin -hide_banner "$@" 2>&1)
    rc=$?
}
# refused WHAT MESSAGE ARGS...: ffmpeg ends cleanly with MESSAGE
refused() {
    what=$1 msg=$2
    shift 2
    run "$@"
    if failed_cleanly "$rc" && printf '%s\n' "$out" | grep -qxF -- "$msg"; then
        ok "$what: refused (exit status $rc) with \"$msg\""
    else
        notok "$what: refused with \"$msg\" (exit status $rc)"
        printf '%s\n' "$out" | tail -n 4 | sed 's/^/#   /'
    fi
}

types=$("$FFMPEG" -hide_banner -init_hw_device list | sed '1d; /^$/d')
# a device type that FFmpeg knows and this build has not got
absent=
for t in vulkan vdpau d3d11va videotoolbox; do
    printf '%s\n' "$types" | grep -qx "$t" || { absent=$t; break; }
done
refused "-init_hw_device $absent (not in this build)" \
    "Invalid device specification \"$absent\": this build of FFmpeg has no such devices (see -init_hw_device list)" \
    -init_hw_device "$absent"
ff -filter_complex testsrc2=s=64x48:d=0.2 -c:v mpeg4 clip.mp4
refused "-hwaccel $absent (not in this build)" \
    "This build of FFmpeg has no $absent devices (see -init_hw_device list)." \
    -hwaccel "$absent" -i clip.mp4 -f null -

if ! "$FFMPEG" -hide_banner -buildconf | grep -q -- '--enable-vaapi'; then
    ok "the hardware paths # SKIP: not the full profile (no --enable-vaapi)"
    exit 0
fi

# the device types, in FFmpeg's order, and nothing left out
check_eq "-hwaccels lists VAAPI, QSV, DRM, CUDA and OpenCL" \
    "$("$FFMPEG" -hide_banner -hwaccels | sed '1d; /^$/d' | tr '\n' ' ')" "cuda vaapi qsv drm opencl "
check_eq "-init_hw_device list: the same" "$(printf '%s\n' "$types" | tr '\n' ' ')" "cuda vaapi qsv drm opencl "
# NVDEC and VAAPI decode through the native decoders
for dec in h264 hevc; do
    check_eq "the $dec decoder takes CUDA (NVDEC) and VAAPI devices" \
        "$("$FFMPEG" -hide_banner -h decoder=$dec | sed -n 's/^ *Supported hardware devices: *//p' | sed 's/ *$//')" "cuda vaapi"
done
# listed COMPONENTS KIND NAME...: ffmpeg -KIND lists each NAME
listed() {
    kind=$1
    shift
    list=$("$FFMPEG" -hide_banner -"$kind")
    for name; do
        check "-$kind has $name" sh -c 'printf "%s\n" "$0" | grep -q " $1 "' "$list" "$name"
    done
}
listed decoders h264_cuvid hevc_cuvid av1_cuvid h264_qsv hevc_qsv
listed encoders h264_nvenc hevc_nvenc h264_vaapi hevc_vaapi h264_qsv hevc_qsv
listed filters hwupload hwdownload hwmap hwupload_cuda scale_vaapi vpp_qsv polaroverture_opencl

# the devices this machine has not got (where it has them, they open)
hint="check that there is one and that its driver is installed (-v verbose tells what was tried)."
if [ -e /dev/dri/renderD128 ]; then
    check "a VAAPI device opens" "$FFMPEG" -hide_banner -init_hw_device vaapi:/dev/dri/renderD128 -f lavfi -i nullsrc=d=0.04 -f null -
else
    refused "-init_hw_device vaapi, no VAAPI device" "Cannot open a vaapi device: $hint" -init_hw_device vaapi
    refused "-init_hw_device vaapi:/dev/dri/renderD128, no such device" \
        "Cannot open the vaapi device /dev/dri/renderD128: check that it exists and that its driver is installed (-v verbose tells what was tried)." \
        -init_hw_device vaapi:/dev/dri/renderD128
    refused "-init_hw_device qsv, no QSV device" "Cannot open a qsv device: $hint" -init_hw_device qsv
    refused "-hwaccel vaapi, no VAAPI device" "Cannot open a vaapi device: $hint" -hwaccel vaapi -i clip.mp4 -f null -
fi
refused "-init_hw_device drm: its path is needed" \
    "A drm device is opened by its path: give one, for example -init_hw_device drm:/dev/dri/card0." \
    -init_hw_device drm
refused "-init_hw_device drm:$WORK/card0, no such device" \
    "Cannot open the drm device $WORK/card0: check that it exists and that its driver is installed (-v verbose tells what was tried)." \
    -init_hw_device "drm:$WORK/card0"
if /sbin/ldconfig -p 2>/dev/null | grep -q 'libcuda\.so\.1 '; then
    ok "-init_hw_device cuda, no NVIDIA driver # SKIP: libcuda.so.1 is installed"
else
    refused "-init_hw_device cuda, no NVIDIA driver" "Cannot open a cuda device: $hint" -init_hw_device cuda
    check "-init_hw_device cuda, no NVIDIA driver: the library it needs is named" \
        sh -c 'printf "%s\n" "$0" | grep -q "Cannot load libcuda.so.1"' "$out"
    refused "-hwaccel cuda, no NVIDIA driver" "Cannot open a cuda device: $hint" -hwaccel cuda -i clip.mp4 -f null -
fi
