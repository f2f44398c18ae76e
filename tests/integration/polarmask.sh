# polarmask: the threshold map as gray16 frames, a 16-bit PGM luma wipe that
# agrees with polaroverture's own switching order and drives maskedmerge.
. "$TOP/tests/integration/lib.sh"

cd "$WORK" || exit 1
ff -f lavfi -i polarmask=s=320x240:curve=rose3:timing=area -frames:v 1 rose3.pgm
check_eq "the PGM header: P5, 320 240, maxval 65535" "$(head -c 17 rose3.pgm | tr '\n' ' ')" "P5 320 240 65535 "
check_eq "the PGM holds 320x240 16-bit samples" "$(stat -c %s rose3.pgm)" $((17 + 320 * 240 * 2))

# gray16 little-endian raw maps
map() { ff -f lavfi -i "polarmask=s=160x90:$1" -frames:v 1 -f rawvideo -pix_fmt gray16le "$2"; }
map "curve=circle" circle.raw
map "curve=cos:x0=20:y0=70" cos.raw
# samples along the row through the centre of the circle, rightwards
along() { od -An -v -tu2 -w2 -j $(($2 * 160 * 2 + $3 * 2)) -N $(($4 * 2)) "$1" | tr -d ' '; }
check "circle: the map grows along the ray from the centre" sh -c \
    'along() { od -An -v -tu2 -w2 -j $(($2 * 160 * 2 + $3 * 2)) -N $(($4 * 2)) "$1" | tr -d " "; }
     along "$0" 44 80 80 | awk "NR > 1 && \$1 < prev { exit 1 } { prev = \$1 }"' circle.raw
# the pixel nearest the centre (79.5, 44.5) is 0.707 px away: T = 0.707 / 160
v=$(along circle.raw 44 80 1)
check "circle: the pixel by the centre is 65535 * 0.707 / 160 = 290 (got $v)" test "$v" -ge 288 -a "$v" -le 292
check "cos: the map grows along the +x ray from (20, 70)" sh -c \
    'od -An -v -tu2 -w2 -j $((70 * 160 * 2 + 20 * 2)) -N $((140 * 2)) "$0" | tr -d " " |
     awk "NR > 1 && \$1 < prev { exit 1 } { prev = \$1 }"' cos.raw
map "curve=rose3:timing=area" area.raw
range=$(od -An -v -tu2 -w2 area.raw | tr -d ' ' | sort -n | sed -n '1p;$p' | tr '\n' ' ')
check "timing=area spans the whole range, 0 .. 65535 (got $range)" sh -c 'set -- $0; [ "$1" -lt 100 ] && [ "$2" -eq 65535 ]' "$range"

# agreement with the filter: at p = k/10 a pixel shows B exactly when its
# map value is at most about p * 65535 (one code of rounding either way)
ff -filter_complex "color=c=black:s=160x90:r=25:d=1,format=gray[a];color=c=white:s=160x90:r=25:d=1,format=gray[b];[a][b]polaroverture=curve=cos:x0=20:y0=70:duration=0.4" \
   -frames:v 10 -f rawvideo wipe.gray
agree=$(rawstat order cos.raw wipe.gray 14400 10)
check_eq "polaroverture switches each pixel when the map says (pixels off, frames 0..9)" "$agree" 0

# the map drives maskedmerge (the polarmask doc's example, in 16 bits): the
# same wipe as polaroverture's, but for rounding ties at the cut
S="s=320x240:r=25:d=4"
frame_bytes=$((320 * 240 * 2))
ff -filter_complex "testsrc2=$S,format=gray16[a];smptehdbars=$S,format=gray16[b];[a][b]polaroverture=curve=rose3:timing=area:offset=1:duration=2" \
   -frames:v 100 -f rawvideo -pix_fmt gray16le wipe-filter.raw
ff -filter_complex "testsrc2=$S,format=gray16[a];smptehdbars=$S,format=gray16[b];polarmask=$S:curve=rose3:timing=area,geq=lum='if(lte(lum(X,Y),65535*(T-1)/2),65535,0)',format=gray16[m];[a][b][m]maskedmerge" \
   -f rawvideo -pix_fmt gray16le wipe-mask.raw
rawstat diff16 wipe-filter.raw wipe-mask.raw $frame_bytes > wipe-diff.txt
check_eq "maskedmerge by the map has polaroverture's 100 frames" "$(wc -l < wipe-diff.txt | tr -d ' ')" 100
check_eq "maskedmerge by the map: before and after the wipe the same frames" \
    "$(awk 'NR <= 25 || NR > 75 { n += $1 } END { print n + 0 }' wipe-diff.txt)" 0
worst=$(sort -n wipe-diff.txt | tail -n 1)
check "maskedmerge by the map: during the wipe at most 1/1000 of the samples differ (got $worst of 76800)" \
    test "$worst" -le 76
# and the frames compared are a mix: at 2 s, half-way, far from A and from B
ff -filter_complex "testsrc2=$S,format=gray16" -f rawvideo -pix_fmt gray16le only-a.raw
ff -filter_complex "smptehdbars=$S,format=gray16" -f rawvideo -pix_fmt gray16le only-b.raw
from_a=$(rawstat diff16 wipe-mask.raw only-a.raw $frame_bytes | sed -n 51p)
from_b=$(rawstat diff16 wipe-mask.raw only-b.raw $frame_bytes | sed -n 51p)
check "maskedmerge by the map: half-way, a mix of A and B (samples not A: $from_a, not B: $from_b)" \
    test "$from_a" -ge 15000 -a "$from_b" -ge 15000

# duration: any negative one is no end, as the help says (d=-1 was "out of
# range", the range starting at -1 us); a positive one ends the output
help=$("$FFMPEG" -hide_banner -h filter=polarmask 2>&1 | sed -n 's/^ *d  *<duration>  *[^ ]* //p')
check_eq "the help of d: any negative is no end" "$help" "length of the output; negative (the default): no end (default -0.000001)"
for d in -1 -0.5 -3600; do
    n=$(ff -f lavfi -i "polarmask=s=32x24:d=$d" -frames:v 30 -f framecrc - 2>&1 | grep -c '^0,')
    check_eq "d=$d: no end (30 frames of 30 asked for)" "$n" 30
done
check_eq "d=0.2: 5 frames at 25 fps" "$(ff -f lavfi -i polarmask=s=32x24:d=0.2 -f framecrc - | grep -c '^0,')" 5
