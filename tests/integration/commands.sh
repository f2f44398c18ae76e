# Runtime commands (sendcmd): the masks are rebuilt before the next frame, a
# refused value keeps the old one and the stream goes on, "start" begins the
# transition at the next main frame.
. "$TOP/tests/integration/lib.sh"

S=64x48
# transition from frame 12 (0.48 s) for 20 frames (0.8 s); commands at 0.6 s = frame 15
run() {   # COMMANDS OPTIONS OUT
    send=
    if [ -n "$1" ]; then
        printf '%s\n' "$1" > "$WORK/cmds.txt"
        send=",sendcmd=f=$WORK/cmds.txt"
    fi
    crc_of "testsrc2=s=$S:r=25:d=2$send[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.8:$2" > "$WORK/$3.crc"
}
frames_of() { sed -n "$(($2 + 1)),$(($3 + 1))p" "$WORK/$1.crc" | cut -d' ' -f2 | tr '\n' ' '; }

run "" "curve=cos" base
for cmd in "curve rose3" "x0 0" "y0 H" "reach 0.5" "softness 0.2" "easing in" "invert 1" "spin 2"; do
    name=${cmd%% *}
    value=${cmd#* }
    run "0.6 polaroverture $cmd;" "curve=cos" cmd
    run "" "curve=cos:$name=$value" direct
    check_eq "command '$cmd': frames before it unchanged" "$(frames_of cmd 0 14)" "$(frames_of base 0 14)"
    check_eq "command '$cmd': frames from it on as if set from the start" \
        "$(frames_of cmd 15 31)" "$(frames_of direct 15 31)"
    check "command '$cmd': it changed the output" test "$(frames_of cmd 15 31)" != "$(frames_of base 15 31)"
done

# commands in a row: each build starts from the curve in use, which is
# sampled again only when the curve changes (frames 15 and 18 on)
for seq in "curve rose3|x0 0|curve=rose3:x0=0" "spin 2|reach 0.5|curve=cos:spin=2:reach=0.5" \
           "curve cos(|x0 0|curve=cos:x0=0" "x0 0|curve cardioid|curve=cardioid:x0=0"; do
    first=${seq%%|*} rest=${seq#*|}
    second=${rest%%|*} direct=${rest#*|}
    run "0.6 polaroverture $first; 0.72 polaroverture $second;" "curve=cos" cmd
    run "" "$direct" direct
    check_eq "commands '$first', then '$second': frames after both as if set from the start" \
        "$(frames_of cmd 18 31)" "$(frames_of direct 18 31)"
done

# area timing: a hard edge cuts the codes as built, a soft edge ranks them
# first, when it is set or the masks are built with it
run "" "curve=cos:timing=area" area_base
for cmd in "softness 0.2" "invert 1" "x0 0"; do
    name=${cmd%% *}
    value=${cmd#* }
    run "0.6 polaroverture $cmd;" "curve=cos:timing=area" cmd
    run "" "curve=cos:timing=area:$name=$value" direct
    check_eq "timing=area, command '$cmd': frames from it on as if set from the start" \
        "$(frames_of cmd 15 31)" "$(frames_of direct 15 31)"
    check "timing=area, command '$cmd': it changed the output" test "$(frames_of cmd 15 31)" != "$(frames_of area_base 15 31)"
done
for seq in "softness 0.2|softness 0|timing=area" "softness 0.2|x0 0|timing=area:softness=0.2:x0=0" \
           "x0 0|softness 0.2|timing=area:softness=0.2:x0=0"; do
    first=${seq%%|*} rest=${seq#*|}
    second=${rest%%|*} direct=${rest#*|}
    run "0.6 polaroverture $first; 0.72 polaroverture $second;" "curve=cos:timing=area" cmd
    run "" "curve=cos:$direct" direct
    check_eq "timing=area, commands '$first', then '$second': frames after both as if set from the start" \
        "$(frames_of cmd 18 31)" "$(frames_of direct 18 31)"
done

# geometry commands build new masks; softness, easing and invert only move
# the edge, which every frame sets up, and build nothing
for cmd in "curve rose3" "x0 0" "reach 0.5" "spin 2" "softness 0.2" "easing in" "invert 1"; do
    printf '%s\n' "0.6 polaroverture $cmd;" > "$WORK/cmds.txt"
    builds=$("$FFMPEG" -nostdin -hide_banner -loglevel debug -filter_complex \
             "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.8" \
             -f null - 2>&1 | grep -c "Masks built: ")
    case ${cmd%% *} in softness|easing|invert) want=1 ;; *) want=2 ;; esac
    check_eq "command '$cmd': masks built $want times in all" "$builds" "$want"
done

# refused values: an error, the old value kept, the stream goes on
for cmd in "curve cos(" "softness 2" "easing fast" "x0 0/0" "curve nothing"; do
    printf '%s\n' "0.6 polaroverture $cmd;" > "$WORK/cmds.txt"
    log=$("$FFMPEG" -nostdin -y -hide_banner -loglevel error -filter_complex \
          "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.8" \
          -bitexact -f framecrc "$WORK/refused.txt" 2>&1)
    rc=$?
    awk -F', *' '/^[0-9]/ { print $2, $6 }' "$WORK/refused.txt" > "$WORK/refused.crc"
    check_eq "refused '$cmd': exit status 0, the stream goes on" $rc 0
    check "refused '$cmd': an error says why" sh -c 'echo "$0" | grep -q "Command '"'"'$1'"'"' refused (.*); the previous value is kept"' "$log" "$cmd"
    check_eq "refused '$cmd': output as without it" "$(frames_of refused 0 61)" "$(frames_of base 0 61)"
done

# commands that are not live options: refused, saying why and what is
for cmd in "duration 2" "timing area" "angle half" "transition fade" "align pts" "speed 2"; do
    name=${cmd%% *}
    printf '%s\n' "0.6 polaroverture $cmd;" > "$WORK/cmds.txt"
    log=$("$FFMPEG" -nostdin -y -hide_banner -loglevel error -filter_complex \
          "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.8" \
          -bitexact -f framecrc "$WORK/refused.txt" 2>&1 | sed 's/^\[[^]]*\] //' | head -n 1)
    awk -F', *' '/^[0-9]/ { print $2, $6 }' "$WORK/refused.txt" > "$WORK/refused.crc"
    if [ "$name" = speed ]; then why="no such command"; else why="this option cannot change at run time"; fi
    check_eq "refused '$cmd': the error says why" "$log" \
        "Command '$cmd' refused: $why; the commands are start, curve, x0, y0, reach, softness, easing, invert, spin"
    check_eq "refused '$cmd': output as without it" "$(frames_of refused 0 61)" "$(frames_of base 0 61)"
done

# a value out of the option's range is refused by av_opt, naming the range
printf '%s\n' "0.6 polaroverture reach 1e-7;" > "$WORK/cmds.txt"
log=$("$FFMPEG" -nostdin -y -hide_banner -loglevel error -filter_complex \
      "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=0.48:duration=0.8" \
      -f null - 2>&1)
check "refused 'reach 1e-7': the error names the range" sh -c 'echo "$0" | grep -qF "for parameter '"'"'reach'"'"' out of range [1e-06 - 1e+06]"' "$log"
check "refused 'reach 1e-7': the command is refused, the value kept" sh -c 'echo "$0" | grep -qF "Command '"'"'reach 1e-7'"'"' refused (Numerical result out of range); the previous value is kept"' "$log"

# a start point so far away that nothing switches before the end is a cut: warned
log=$("$FFMPEG" -nostdin -y -hide_banner -loglevel warning -filter_complex \
      "testsrc2=s=$S:r=25:d=1[a];smptehdbars=s=$S:r=25:d=1[b];[a][b]polaroverture=x0=1e300:duration=0.4" -f null - 2>&1)
check "x0=1e300: the cut is warned about" sh -c 'echo "$0" | grep -qF "Nothing switches before the transition ends, which is a cut: the start point (x0 1e+300, y0 23.5) is too far from the frame for reach 1"' "$log"

# a start point beyond float range: the C and the SIMD thresholds agree
# (nothing switches) and neither reads outside its tables
for opt in "x0=1e300" "y0=-1e300:spin=1" "x0=-1e39:timing=area"; do
    g="testsrc2=s=$S:r=25:d=1[a];smptehdbars=s=$S:r=25:d=1[b];[a][b]polaroverture=$opt:duration=0.4"
    simd=$(crc_of "$g")
    plain=$(ff -cpuflags 0 -filter_complex "$g" -bitexact -f framecrc - | awk -F', *' '/^[0-9]/ { print $2, $6 }')
    check_eq "$opt: 25 frames with the C kernels, as with SIMD" "$(echo "$plain" | wc -l) $plain" "25 $simd"
done

# start: offset=-1 waits for the command; it starts at the next main frame (20)
printf '%s\n' "0.8 polaroverture start;" > "$WORK/cmds.txt"
crc_of "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=-1:duration=0.4" > "$WORK/start.crc"
crc_of "testsrc2=s=$S:r=25:d=2" > "$WORK/main.crc"
check_eq "start: 20 main frames, 10 blended, 40 second" "$(wc -l < "$WORK/start.crc" | tr -d ' ')" 70
check_eq "start: main passes until the command" "$(frames_of start 0 20)" "$(frames_of main 0 20)"
check "start: blending from frame 21" test "$(frames_of start 21 21)" != "$(frames_of main 21 21)"
check_eq "start: timestamps 0..69" "$(cut -d' ' -f1 "$WORK/start.crc" | tr '\n' ' ')" "$(seq 0 69 | tr '\n' ' ')"

# a second start, once the transition runs: refused, saying so; the output
# is as with the first one alone
printf '%s\n' "0.8 polaroverture start;" "1.0 polaroverture start;" > "$WORK/cmds.txt"
log=$("$FFMPEG" -nostdin -y -hide_banner -loglevel error -filter_complex \
      "testsrc2=s=$S:r=25:d=2,sendcmd=f=$WORK/cmds.txt[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=-1:duration=0.4" \
      -bitexact -f framecrc "$WORK/start2.txt" 2>&1 | sed 's/^\[[^]]*\] //')
awk -F', *' '/^[0-9]/ { print $2, $6 }' "$WORK/start2.txt" > "$WORK/start2.crc"
check_eq "second start: refused" "$log" "Command 'start' refused: the transition has already begun"
check_eq "second start: output as with one" "$(frames_of start2 0 69)" "$(frames_of start 0 69)"

# offset=-1 and no command: main plays out, then the transition at its end
crc_of "testsrc2=s=$S:r=25:d=1[a];smptehdbars=s=$S:r=25:d=2[b];[a][b]polaroverture=offset=-1:duration=0.4" > "$WORK/nostart.crc"
check_eq "offset=-1 without start: 25 main, 10 blended, 40 second" "$(wc -l < "$WORK/nostart.crc" | tr -d ' ')" 75
