# Shared by the cli_*.sh tests (sourced). The test runs in a fresh directory, $WORK; $LIGHTLAB
# is the binary under test. Every command goes through `run`, which also fails the test on a
# crash (a signal, exit > 128) or a sanitizer report, whatever exit code was expected.
set -u
: "${LIGHTLAB:?LIGHTLAB must name the lightlab binary}"
: "${WORK:?WORK must name a scratch directory}"
: "${SOURCE_DIR:?SOURCE_DIR must name the source tree}"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
failures=0
checks=0
rc=0
out=
err=

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# run CMD…: runs it with its output in $out and $err and its exit status in $rc.
run() {
  "$@" >"$WORK/.out" 2>"$WORK/.err"
  rc=$?
  out=$(tr -d '\0' <"$WORK/.out")
  err=$(tr -d '\0' <"$WORK/.err")
  checks=$((checks + 1))
  if [ "$rc" -gt 128 ]; then
    fail "$* crashed (exit $rc, signal $((rc - 128))); stderr: $err"
  elif grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:|terminate called' "$WORK/.err"; then
    fail "$*: sanitizer report or uncaught exception (exit $rc): $err"
  fi
}

# expect CODE CMD…: runs CMD and requires its exit status.
expect() {
  local want=$1
  shift
  run "$@"
  [ "$rc" = "$want" ] || fail "$* → exit $rc, expected $want; stderr: ${err:0:2000}"
}

# expect_err REGEX [WHAT]: the last command's stderr matches the extended regex.
expect_err() {
  grep -qE -- "$1" <<<"$err" || fail "${2:-the last command}: stderr does not match /$1/: ${err:0:2000}"
}

# expect_no_file PATH…: nothing was left there (no output, no temporary).
expect_no_file() {
  local p
  for p in "$@"; do [ ! -e "$p" ] || fail "$p exists, it should not"; done
}

# no_temporaries DIR: no lightlab temporary (.NAME.tmpPID.EXT) is left in DIR.
no_temporaries() {
  local left
  left=$(find "$1" -maxdepth 1 -name '.*.tmp*' 2>/dev/null)
  [ -z "$left" ] || fail "temporary files left in $1: $left"
}

skip() {
  echo "SKIP: $*"
  exit 77
}

finish() {
  if [ "$failures" -gt 0 ]; then
    echo "$failures failure(s), $checks commands run" >&2
    exit 1
  fi
  echo "ok: $checks commands run"
  exit 0
}

# sanitized: true when the binary was built with AddressSanitizer.
sanitized() { [ "${SANITIZED:-0}" = 1 ]; }

# kill_mid_write SIGNAL EXT SIZE: renders a big image over out.EXT and sends SIGNAL while its
# temporary (.out.tmpPID.EXT) is being written; $killed_pid, $killed_status say what happened.
# Returns 1 when the run ended before it could be caught. An EXR is written as OpenImageIO
# goes; a PNG is encoded in memory and written in one call (4 ms at 4096²), so for a PNG the
# fault shim holds the finished temporary 2 s before its rename (slow-rename, fault_shim.c).
kill_mid_write() {
  local signal=$1 ext=$2 size=$3
  local stall=()
  if [ "$ext" = png ]; then
    : "${FAULT_SHIM:?FAULT_SHIM must name the fault-injection library}"
    stall=(LD_PRELOAD="$FAULT_SHIM" LLFAULT=slow-rename
      ASAN_OPTIONS="${ASAN_OPTIONS:-}:verify_asan_link_order=0")
  fi
  # A background job of a script starts with SIGINT ignored: give it the default back.
  env --default-signal=INT,TERM,HUP "${stall[@]}" "$LIGHTLAB" render watt-kd-ks -o "out.$ext" --size "$size" 2>/dev/null &
  killed_pid=$!
  local tmp=".out.tmp$killed_pid.$ext"
  while kill -0 "$killed_pid" 2>/dev/null; do
    if [ -s "$tmp" ]; then
      local bytes
      bytes=$(stat -c %s "$tmp" 2>/dev/null)
      kill -"$signal" "$killed_pid"
      wait "$killed_pid" 2>/dev/null
      killed_status=$?
      echo "SIG$signal to pid $killed_pid with ${bytes:-?} bytes of $tmp written: exit $killed_status"
      return 0
    fi
    sleep 0.002
  done
  wait "$killed_pid"
  return 1
}
