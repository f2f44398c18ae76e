# Each option changes the output as SPEC 3 says, measured on black (A) to
# white (B) gray frames of 160x90: 10 transition frames, p = k/10.
. "$TOP/tests/integration/lib.sh"

N=14400
# lut: black and white are 16 and 235 in the gray of FFmpeg 5.1's color source
SRC="color=c=black:s=160x90:r=25:d=1,format=gray,lut=c0=0[a];color=c=white:s=160x90:r=25:d=1,format=gray,lut=c0=255[b];[a][b]"
render() { ff -filter_complex "${SRC}polaroverture=duration=0.4:$1" -frames:v 11 -f rawvideo "$WORK/$2.gray"; }
counts() { rawstat count "$WORK/$1.gray" $N 0 255; }
# the number of B samples of frame K (0-based)
hi_at() { counts "$1" | sed -n "$(($2 + 1))p" | awk '{ print $4 }'; }
mid_total() { counts "$1" | awk '{ s += $6 } END { print s }'; }
centre() { rawstat at "$WORK/$1.gray" $N $((45 * 160 + 80)) | sed -n "$(($2 + 1))p"; }

render "curve=circle" hard
render "curve=circle:softness=0.3" soft
check_eq "hard edge: only A or B samples" "$(mid_total hard)" 0
check "softness 0.3: blended samples on the edge" test "$(mid_total soft)" -gt 1000
check_eq "softness 0.3: all A at p = 0" "$(hi_at soft 0)" 0
check_eq "softness 0.3: all B after the transition" "$(hi_at soft 10)" $N

# area timing: the replaced fraction is p at every frame, even for cos
render "curve=cos:timing=area" area
render "curve=cos" linear
ok_area=1
for k in 1 2 3 4 5 6 7 8 9; do
    got=$(hi_at area $k)
    awk -v g="$got" -v k="$k" -v n=$N 'BEGIN { d = g / n - k / 10; exit !(d < 0.02 && d > -0.02) }' ||
        { ok_area=0; echo "# area: frame $k has $got of $N"; }
done
check_eq "timing=area: replaced fraction within 2% of p at p = 0.1 .. 0.9" $ok_area 1
far=0
for k in 1 2 3 4 5 6 7 8 9; do
    awk -v g="$(hi_at linear $k)" -v k="$k" -v n=$N 'BEGIN { d = g / n - k / 10; exit !(d > 0.05 || d < -0.05) }' && far=1
done
check_eq "timing=linear, cos: the replaced fraction departs from p by over 5% (what area evens out)" $far 1

# easing=in: p^3 is 0.125 at p = 0.5, so less is replaced than linearly
render "curve=circle:easing=in" eased
check "easing=in replaces less than linear at p = 0.5" test "$(hi_at eased 5)" -lt "$(hi_at hard 5)"
render "curve=circle:easing=out" easedout
check "easing=out replaces more than linear at p = 0.5" test "$(hi_at easedout 5)" -gt "$(hi_at hard 5)"

# invert: the closing wipe, B from the outside in
render "curve=circle:invert=1" inverted
check_eq "invert: the centre is still A at p = 0.9" "$(centre inverted 9)" 0
check_eq "no invert: the centre is B at p = 0.1" "$(centre hard 1)" 255
check "invert: B from the corners at p = 0.5" test "$(hi_at inverted 5)" -gt 0
check_eq "invert: all B after the transition" "$(hi_at inverted 10)" $N

# spin: the turning curve only ever adds B, and it differs from no spin
render "curve=rose3:spin=3" spun
render "curve=rose3" unspun
check "spin: B never shrinks" sh -c "$(cat <<'CHECK'
counts() { "$1" count "$2" 14400 0 255; }
counts "$0" "$1" | awk '{ if ($4 < prev) exit 1; prev = $4 }'
CHECK
)" "$WORK/rawstat" "$WORK/spun.gray"
check "spin: differs from spin=0" test "$(hi_at spun 5)" != "$(hi_at unspun 5)"
check_eq "spin: all B after the transition" "$(hi_at spun 10)" $N

# transition=fade with a black second input: the paper's fade to black,
# levels r, (fr-2)r/(fr-1), ..., 0, here fr = 9
F=$((160 * 90 * 3))
ff -filter_complex "testsrc2=s=160x90:r=25:d=0.04,format=gbrp" -frames:v 1 -f rawvideo "$WORK/a.gbrp"
ff -filter_complex "color=c=black:s=160x90:r=25:d=0.04,format=gbrp" -frames:v 1 -f rawvideo "$WORK/black.gbrp"
ff -filter_complex "testsrc2=s=160x90:r=25:d=0.04,format=gbrp,loop=loop=9:size=1[a];color=c=black:s=160x90:r=25:d=1,format=gbrp[b];[a][b]polaroverture=transition=fade:duration=0.32" \
   -frames:v 9 -f rawvideo "$WORK/fade.gbrp"
worst=$(rawstat fade "$WORK/a.gbrp" "$WORK/black.gbrp" "$WORK/fade.gbrp" $F 9)
check "fade to black: every level within 0.5 of r(fr-1-j)/(fr-1) (worst $worst)" \
    awk -v w="$worst" 'BEGIN { exit !(w <= 0.5) }'
