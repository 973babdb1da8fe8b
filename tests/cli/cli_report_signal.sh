#!/usr/bin/env bash
# lightlab report: a SIGTERM sent to the report process alone (a CI runner or `timeout` killing
# the PID it started) ends the stage it is waiting for at once, instead of leaving that child
# running on its own. Without the forwarding the stage lives on until its next message meets
# the closed pipe (SIGPIPE): measured 3.2 s into the gallery stage, against 0.03 s with it.
source "$(dirname "$0")/cli_lib.sh"

# Whether process $1 has ended: gone, or a zombie its new parent has not reaped yet.
ended() {
  local state
  state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null)
  [ -z "$state" ] || [ "$state" = Z ]
}

# The gallery stage alone, at the scenes' own sizes: seconds between its messages.
"$LIGHTLAB" report --out r --skip conform,study,stability >/dev/null 2>&1 &
parent=$!
child=""
for _ in $(seq 1 400); do
  child=$(pgrep -P "$parent" | head -1)
  [ -n "$child" ] && break
  sleep 0.05
done
if [ -z "$child" ]; then
  fail "report started no stage within 20 s"
  kill -KILL "$parent" 2>/dev/null
  finish
fi
sleep 1
kill -TERM "$parent"
wait "$parent"
status=$?
[ "$status" = 143 ] || fail "report: exit status $status, expected 143 (SIGTERM's, as a shell reports it)"
# 1.5 s: the handler's clean-up takes milliseconds (0.03 s measured), the stage's next message
# comes seconds later.
for _ in $(seq 1 30); do
  ended "$child" && break
  sleep 0.05
done
if ! ended "$child"; then
  fail "the stage (pid $child) still runs 1.5 s after the report was terminated"
  kill -KILL "$child" 2>/dev/null
fi
finish
