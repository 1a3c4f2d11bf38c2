#!/usr/bin/env bash
# mk/lcm_spy.sh - LCM's lcm-spy on pronk's traffic, decoding it with the generated Java types.
#
#   bash mk/lcm_spy.sh [--log FILE.lcmlog] [--shot OUT.png] [--channel CH]
#
# The spy runs in a private network namespace (udpm ttl=0 on its own loopback, as the HIL
# runs), with the generated types (build/lib/pronk_lcmtypes.jar, `make lcm-types-java`) on its
# class path, and lcm-logplayer replays an event log into it (default: a fresh HIL jump of the
# hand-set action, written by `train hil-demo --handset --log-dir`).
#   on a display:  the spy's window opens; close it to stop (the log is replayed in a loop)
#   --shot OUT:    a virtual X server (Xvfb), the spy with CH's decoded message open
#                  (default PRONK_LOW_STATE), a screenshot to OUT after a few seconds
# Debian's /usr/bin/lcm-spy cannot be used as it is on Java 17: it passes -Xincgc, an option
# removed from the JVM; the same class (lcm.spy.Spy) is started here with the same jars.
set -euo pipefail
cd "$(dirname "$0")/.."
LOG= SHOT= CHANNEL=PRONK_LOW_STATE
while (($#)); do
  case $1 in
    --log) LOG=$2; shift 2 ;;
    --shot) SHOT=$2; shift 2 ;;
    --channel) CHANNEL=$2; shift 2 ;;
    *) echo "usage: $0 [--log FILE] [--shot OUT.png] [--channel CH]" >&2; exit 2 ;;
  esac
done
JAR=build/lib/pronk_lcmtypes.jar
[[ -f $JAR ]] || { echo "$JAR missing: make lcm-types-java" >&2; exit 1; }
URL='udpm://239.255.76.67:7667?ttl=0'
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
if [[ -z $LOG ]]; then
  .venv/bin/python -m train hil-demo --handset --log-dir "$TMP" > /dev/null
  LOG=$TMP/jump00.lcmlog
fi
CP=/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$PWD/$JAR
SPY="java -Djava.net.preferIPv4Stack=true -Xmx256m -cp $CP lcm.spy.Spy --lcm-url=$URL"

if [[ -z $SHOT ]]; then
  [[ -n ${DISPLAY:-} ]] || { echo "no DISPLAY: use --shot OUT.png for a screenshot under Xvfb" >&2; exit 1; }
  exec unshare --net bash -c "ip link set lo up && ip route add 224.0.0.0/4 dev lo
    $SPY & SPY=\$!
    while kill -0 \$SPY 2>/dev/null; do lcm-logplayer --lcm-url='$URL' '$LOG'; done"
fi

# Screenshot: Xvfb display :77 inside the namespace; the spy lists the channels, a
# double-click on CHANNEL's row opens its decoded message; ffmpeg grabs the screen.
unshare --net bash -c "set -e; ip link set lo up && ip route add 224.0.0.0/4 dev lo
  Xvfb :77 -screen 0 1280x800x24 -nolisten tcp > '$TMP/xvfb.log' 2>&1 & XV=\$!
  export DISPLAY=:77; sleep 1
  $SPY > '$TMP/spy.log' 2>&1 & SPY=\$!
  (for i in 1 2 3 4 5 6; do lcm-logplayer --lcm-url='$URL' '$LOG'; done) & PL=\$!
  sleep 6
  W=\$(xdotool search --sync --name 'LCM Spy' | head -1)
  xdotool windowmove \$W 0 0 windowsize \$W 620 420
  sleep 1
  # the spy's table is sorted by channel name, 16 px a row below its header; a double-click
  # on a row opens that channel's decoded message in a window of its own
  ROW=\$(printf '%s\n' PRONK_GROUND_TRUTH PRONK_JUMP_STATUS PRONK_LOW_CMD PRONK_LOW_STATE | grep -n -x '$CHANNEL' | cut -d: -f1)
  V=
  for TRY in 1 2 3 4 5; do     # a loaded machine: the first clicks may only focus the window
    xdotool mousemove --window \$W 120 \$((11 + 16 * ROW)) click 1; sleep 0.5
    xdotool click --repeat 2 --delay 120 1
    V=\$(timeout 4 xdotool search --sync --name '$CHANNEL' | head -1 || true)
    [[ -n \$V ]] && break
  done
  [[ -n \$V ]] || { echo 'no viewer window for $CHANNEL' >&2; kill \$PL \$SPY \$XV; exit 1; }
  xdotool windowmove \$V 630 0 windowsize \$V 650 800
  sleep 3
  ffmpeg -loglevel error -y -f x11grab -video_size 1280x800 -i :77 -frames:v 1 '$SHOT'
  kill \$PL \$SPY 2>/dev/null || true; kill \$XV; wait 2>/dev/null || true
  grep -m2 -A4 Exception '$TMP/spy.log' >&2 || true"
echo "wrote $SHOT"
