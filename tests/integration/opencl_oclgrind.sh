# polaroverture_opencl on Oclgrind, an OpenCL simulator that checks each
# API call and memory access of the kernels and looks for data races:
# opencl.sh's comparisons with the CPU filter, nv12 and p010 included
# (Oclgrind has two-channel images, Debian 12's pocl has not), and nothing
# reported. (Not the doc's lines: simulated, their 100 frames take a minute.)
. "$TOP/tests/integration/lib.sh"
cd "$WORK" || exit 1

if ! "$FFMPEG" -hide_banner -buildconf 2>/dev/null | grep -q -- '--enable-opencl'; then
    ok "polaroverture_opencl on Oclgrind # SKIP: this build has no OpenCL"
    exit 0
fi
if ! command -v oclgrind >/dev/null 2>&1; then
    notok "oclgrind is installed (tools/install-deps installs it)"
    exit 0
fi
# ASan finds a new/delete mismatch in Oclgrind's own runtime (and runs
# opencl.sh's same comparisons on pocl)
if [ -n "${POLAROVERTURE_SANITIZED-}" ]; then
    ok "polaroverture_opencl on Oclgrind # SKIP: with ASan, which reports Oclgrind's own new-delete-type-mismatch"
    exit 0
fi
mkdir -p oclgrind-logs
cat > ffmpeg-oclgrind <<EOS
#!/bin/sh
exec oclgrind --check-api --data-races --log "$WORK/oclgrind-logs/\$\$.log" "$FFMPEG" "\$@"
EOS
chmod +x ffmpeg-oclgrind
oclgrind_runs() { ls oclgrind-logs | wc -l | tr -d ' '; }
oclgrind_end() {
    check "the device was Oclgrind's" grep -q 'Oclgrind Simulator' device.log
    reports=$(cat oclgrind-logs/*.log)
    if [ "$(oclgrind_runs)" -ge 20 ] && [ -z "$reports" ]; then
        ok "Oclgrind ran ffmpeg $(oclgrind_runs) times and reported nothing"
    else
        notok "Oclgrind ran ffmpeg $(oclgrind_runs) times (at least 20) and reported nothing"
        printf '%s\n' "$reports" | head -n 12 | sed 's/^/#   /'
    fi
}
FFMPEG=$WORK/ffmpeg-oclgrind OPENCL_TWO_CHANNEL=required OPENCL_DOC_LINES=no
. "$TOP/tests/integration/opencl.sh"
oclgrind_end
