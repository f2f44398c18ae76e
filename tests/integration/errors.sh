# Bad options and inputs: a clear error naming the option, a non-zero exit.
. "$TOP/tests/integration/lib.sh"

# expect_error NAME "MESSAGE FRAGMENT" FILTERGRAPH
expect_error() {
    out=$(timeout 60 "$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex "$3" -f null - 2>&1)
    rc=$?
    if failed_cleanly $rc && echo "$out" | grep -qF -- "$2"; then
        ok "$1"
    else
        notok "$1"
        echo "#   exit status $rc, output:"
        echo "$out" | sed 's/^/#   /'
    fi
}

G="testsrc2=s=64x48:d=1[a];smptehdbars=s=64x48:d=1[b];[a][b]"
expect_error "size mismatch names both sizes" \
    "The main input is 64x48 but the second input is 80x48: both must have the same size (insert a scale filter)" \
    "testsrc2=s=64x48:d=1[a];smptehdbars=s=80x48:d=1[b];[a][b]polaroverture"
expect_error "unknown preset or bad expression" \
    "Invalid curve 'spiral': expected a preset (cos, sin2, cos2, cossin, cosec3, circle, cardioid, rose3, rose4, lemniscate) or an expression in theta, W and H" \
    "${G}polaroverture=curve=spiral"
expect_error "unparsable curve" "Invalid curve 'cos(theta'" "${G}polaroverture=curve=cos(theta"
# the limits are the AVOptions': av_opt's message names them
expect_error "duration 0" "Value 0.000000 for parameter 'duration' out of range [1e-06 - " "${G}polaroverture=duration=0"
expect_error "negative duration" "Value -1.000000 for parameter 'duration' out of range [1e-06 - " "${G}polaroverture=duration=-1"
expect_error "NaN centre" "Invalid x0 '0/0': it evaluates to NaN, a finite number of pixels is required" \
    "${G}polaroverture=x0=0/0"
expect_error "centre with an unknown variable" "Invalid y0 'Z/2': expected an expression in W and H" \
    "${G}polaroverture=y0=Z/2"
expect_error "reach 0" "Value 0.000000 for parameter 'reach' out of range [1e-06 - 1e+06]" "${G}polaroverture=reach=0"
expect_error "reach 1e-7" "Value 0.000000 for parameter 'reach' out of range [1e-06 - 1e+06]" \
    "${G}polaroverture=reach=1e-7"
help=$("$FFMPEG" -hide_banner -h filter=polaroverture 2>&1)
check "-h filter=polaroverture: reach from 1e-06" sh -c 'echo "$0" | grep -q "reach .*(from 1e-06 to 1e+06)"' "$help"
expect_error "offset between -1 and 0" \
    "Invalid offset -0.5 s: it must be >= 0, or -1 to wait for the start command" "${G}polaroverture=offset=-0.5"
expect_error "infinite centre" "Invalid x0 '1/0': it evaluates to +inf, a finite number of pixels is required" \
    "${G}polaroverture=x0=1/0"
# named values are AVOption constants: the error names the option and the
# value (in words that differ between FFmpeg versions: 9.0 says 'Unable to
# parse "timing" option value "fast"', 7.1 leaves the name to the graph's
# 'Error applying option', 5.1 says 'Error setting option timing to value
# fast.'), `-h filter=` lists the allowed ones
major=$(ff_major)
for bad in timing=fast easing=cubic angle=quarter transition=wipe; do
    named="Error applying option '${bad%%=*}' to filter 'polaroverture'"
    [ "$major" != 5 ] || named="Error setting option ${bad%%=*} to value ${bad#*=}."
    expect_error "unknown ${bad%%=*}: the option is named" "$named" "${G}polaroverture=$bad"
    expect_error "unknown ${bad%%=*}: AVOption cannot parse the value" \
        "Unable to parse" "${G}polaroverture=$bad"
    expect_error "unknown ${bad%%=*}: the value is shown" \
        "\"${bad#*=}\"" "${G}polaroverture=$bad"
done
expect_error "timing out of range" "Value 2.000000 for parameter 'timing' out of range [0 - 1]" \
    "${G}polaroverture=timing=2"
help=$("$FFMPEG" -hide_banner -h filter=polaroverture 2>&1)
for option in "timing linear area" "easing linear in out inout" "angle full half" \
              "transition polar fade" "align start pts"; do
    set -- $option
    name=$1
    shift
    listed=$(echo "$help" | awk -v o="$name" '
        $1 == o && $2 ~ /^<int>/ { on = 1; next }
        on && $2 ~ /^[0-9]+$/ { printf "%s%s", sep, $1; sep = " "; next }
        { on = 0 }')
    check_eq "-h filter=polaroverture lists the values of $name" "$listed" "$*"
done
expect_error "softness above 1" "Value 1.500000 for parameter 'softness' out of range [0 - 1]" "${G}polaroverture=softness=1.5"
expect_error "negative softness" "Value -0.100000 for parameter 'softness' out of range [0 - 1]" "${G}polaroverture=softness=-0.1"
expect_error "unknown variable in the curve" "Invalid curve 'cos(phi)'" "${G}polaroverture=curve=cos(phi)"

# a mask too big for the memory there is: 16000x16000 (512 MB) under a 512 MiB limit
# (AddressSanitizer reserves more address space than that for itself)
if [ -n "${POLAROVERTURE_SANITIZED:-}" ]; then
    ok "mask too big for memory # SKIP under sanitizers"
    exit 0
fi
out=$( (ulimit -v 524288; "$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex \
       "color=s=16000x16000:d=0.04,format=gray[a];color=s=16000x16000:d=0.04,format=gray[b];[a][b]polaroverture" -f null -) 2>&1)
rc=$?
if failed_cleanly $rc && echo "$out" | grep -q "Cannot allocate the 16000x16000 mask: out of memory"; then
    ok "mask too big for memory"
else
    notok "mask too big for memory"
    echo "$out" | sed 's/^/#   /' | head -5
fi
