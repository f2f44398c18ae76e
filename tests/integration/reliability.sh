# What a hostile probe found: far start points, held frames made faster
# than the output takes them, command floods, slow curves.
. "$TOP/tests/integration/lib.sh"

S=64x48
G="testsrc2=s=$S:r=25:d=0.6[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]"

# --- a start point of any finite magnitude: 2.1e34 to 3.4e38 crashed (the
# direction of a sample overflowed to +inf and indexed the curve's table at
# INT_MIN); far away, nothing switches before p = 1, which is warned about
main_crcs=$(crc_of "testsrc2=s=$S:r=25:d=0.6" | head -n 5 | cut -d' ' -f2 | tr '\n' ' ')
for x0 in 2.2e34 -1e35 3.3e38 -3.5e38 1e300; do
    out=$(ff -loglevel warning -filter_complex "${G}polaroverture=x0=$x0:duration=0.2" -bitexact -f framecrc - 2>&1)
    rc=$?
    check_eq "x0=$x0: exit status 0, 15 frames" "$rc:$(echo "$out" | grep -c '^0,')" "0:15"
    check "x0=$x0: nothing switches before p = 1, which is warned about" sh -c \
        'echo "$0" | grep -q "Nothing switches before the transition ends"' "$out"
    got=$(echo "$out" | awk -F', *' '/^0,/ { print $6 }' | head -n 5 | tr '\n' ' ')
    check_eq "x0=$x0: the transition's frames before p = 1 are the main input's" "$got" "$main_crcs"
done
for graph in "${G}polaroverture=y0=-1e37:softness=0.5:spin=2" "${G}polaroverture=x0=1e35:transition=fade" \
             "${G}polaroverture=x0=1e35:timing=area:softness=0.3" "polarmask=s=$S:d=0.08:x0=1e35:y0=-2e36:timing=area"; do
    ff -filter_complex "$graph" -f null -
    check_eq "${graph##*]}: exit status 0" $? 0
done
printf '%s\n' "0.2 polaroverture x0 1e35;" "0.3 polaroverture y0 -3e38;" > "$WORK/far.cmd"
n=$(ff -filter_complex "testsrc2=s=$S:r=25:d=0.6,sendcmd=f=$WORK/far.cmd[a];smptehdbars=s=$S:r=25:d=0.6[b];[a][b]polaroverture=duration=0.4" \
       -f framecrc - | grep -c '^0,')
check_eq "x0 1e35 as a runtime command: the stream goes on (exit status, frames)" "$?:$n" "0:15"

