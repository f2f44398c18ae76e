# Slice threading: the output does not depend on the number of threads.
. "$TOP/tests/integration/lib.sh"

# md5_of THREADS GRAPH: the frames' md5s; fails unless the filter ran with
# THREADS slice threads (-filter_complex_threads is the setting that reaches
# a -filter_complex graph; the filter logs its count at verbose level)
md5_of() {
    ff -loglevel verbose -filter_complex_threads "$1" -filter_complex "$2" -bitexact \
        -f framemd5 - 2>"$WORK/threads.log" | grep -v '^#'
    grep -q "polaroverture.* $1 slice threads$" "$WORK/threads.log" || echo "ran without $1 threads"
}

# every format family, hard and soft edges, 1, 2, 3 and 8 threads
for fmt in yuv420p yuv422p10 yuv440p yuv411p yuv410p yuvj420p yuva420p10 yuva444p16 gbrp gbrap12 gray gray16; do
    for opts in "curve=rose3:x0=W/3:duration=0.5" "curve=cardioid:softness=0.3:spin=2:duration=0.5"; do
        g="testsrc2=s=643x361:r=25:d=0.6,format=rgb24,format=$fmt[a];smptehdbars=s=643x361:r=25:d=0.6,format=$fmt[b];[a][b]polaroverture=$opts"
        one=$(md5_of 1 "$g")
        same=1
        for n in 2 3 8; do
            [ "$(md5_of $n "$g")" = "$one" ] || same=0
        done
        if [ -n "$one" ] && [ $same -eq 1 ]; then
            ok "$fmt, $opts: 1, 2, 3 and 8 threads give identical frames"
        else
            notok "$fmt, $opts: 1, 2, 3 and 8 threads give identical frames"
        fi
    done
done

# runtime commands rebuild the masks in slices: the same commands at the
# same timestamps give the same frames with any number of threads, and with
# the C kernels
printf '%s\n' "0.12 polaroverture x0 W/4; 0.2 polaroverture spin 2; 0.28 polaroverture curve rose3; 0.36 polaroverture reach 0.8;" > "$WORK/cmds.txt"
for opts in "curve=cos:duration=0.5" "curve=cardioid:timing=area:softness=0.2:duration=0.5"; do
    g="testsrc2=s=642x360:r=25:d=0.6,format=yuv420p,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=642x360:r=25:d=0.6,format=yuv420p[b];[a][b]polaroverture=$opts"
    one=$(md5_of 1 "$g")
    same=1
    for n in 2 3; do
        [ "$(md5_of $n "$g")" = "$one" ] || same=0
    done
    plain=$(ff -loglevel verbose -cpuflags 0 -filter_complex_threads 2 -filter_complex "$g" \
            -bitexact -f framemd5 - 2>"$WORK/cpuflags.log" | grep -v '^#')
    grep -q "polaroverture.* C kernels" "$WORK/cpuflags.log" || plain="ran with SIMD"
    # and the commands did change the output
    [ "$(md5_of 1 "$(echo "$g" | sed 's/,sendcmd=[^[]*//')")" != "$one" ] || same=0
    if [ -n "$one" ] && [ $same -eq 1 ] && [ "$plain" = "$one" ]; then
        ok "$opts, 4 commands: 1, 2 and 3 threads and the C kernels give identical frames"
    else
        notok "$opts, 4 commands: 1, 2 and 3 threads and the C kernels give identical frames"
    fi
done

# SIMD: the output with SIMD disabled (-cpuflags 0) is the same, bit for bit;
# the sources make each format natively, so no conversion (whose SIMD
# differs) comes in between
for fmt in yuv420p yuv444p12 gbrap16; do
    for opts in "curve=rose3:x0=W/3:duration=0.5" "curve=cardioid:softness=0.3:invert=1:duration=0.5" \
                "transition=fade:duration=0.5"; do
        g="testsrc2=s=642x360:r=25:d=0.6,format=$fmt[a];color=c=0x3060a080:s=642x360:r=25:d=0.6,format=$fmt[b];[a][b]polaroverture=$opts"
        simd=$(md5_of 1 "$g")
        plain=$(ff -loglevel verbose -cpuflags 0 -filter_complex_threads 1 -filter_complex "$g" \
                -bitexact -f framemd5 - 2>"$WORK/cpuflags.log" | grep -v '^#')
        grep -q "polaroverture.* C kernels" "$WORK/cpuflags.log" || plain="ran with SIMD"
        grep -q "polaroverture.* SIMD kernels" "$WORK/threads.log" || simd="ran without SIMD"
        if [ -n "$simd" ] && [ "$simd" = "$plain" ]; then
            ok "$fmt, $opts: SIMD and C give identical frames"
        else
            notok "$fmt, $opts: SIMD and C give identical frames"
        fi
    done
done
