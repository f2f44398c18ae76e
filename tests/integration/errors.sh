# Bad options and inputs: a clear error naming the option, a non-zero exit.
. "$TOP/tests/integration/lib.sh"

# expect_error NAME "MESSAGE FRAGMENT" FILTERGRAPH
expect_error() {
    out=$(timeout 60 "$FFMPEG" -nostdin -hide_banner -loglevel error -filter_complex "$3" -f null - 2>&1)
    rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && echo "$out" | grep -qF -- "$2"; then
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
expect_error "duration 0" "Invalid duration 0 us: it must be > 0" "${G}polaroverture=duration=0"
expect_error "negative duration" "for parameter 'duration' out of range" "${G}polaroverture=duration=-1"
expect_error "NaN centre" "Invalid x0 '0/0': it evaluates to NaN, a finite number of pixels is required" \
    "${G}polaroverture=x0=0/0"
expect_error "centre with an unknown variable" "Invalid y0 'Z/2': expected an expression in W and H" \
    "${G}polaroverture=y0=Z/2"
expect_error "reach 0" "for parameter 'reach' out of range" "${G}polaroverture=reach=0"
expect_error "infinite centre" "Invalid x0 '1/0': it evaluates to +inf, a finite number of pixels is required" \
    "${G}polaroverture=x0=1/0"
