#!/usr/bin/env bash
# An interrupted run (Ctrl-C: SIGINT; a CI job cancelled or timed out: SIGTERM, SIGHUP) leaves
# the previous file intact and no temporary behind, and ends with the signal's status. Unlike
# SIGKILL (cli_atomic.sh) these signals can be caught, so the temporary must go.
source "$(dirname "$0")/cli_lib.sh"
digest() { sha256sum "$1" | cut -d' ' -f1; }

for signal in TERM INT HUP; do
  for ext in exr png; do
    rm -f out.* .out.tmp*
    expect 0 "$LIGHTLAB" render "$SOURCE_DIR/tests/cli/scenes/lit.toml" -o "out.$ext"
    before=$(digest "out.$ext")
    caught=0
    for size in 2048x2048 4096x4096; do
      if kill_mid_write "$signal" "$ext" "$size"; then
        caught=1
        break
      fi
    done
    [ $caught = 1 ] || {
      fail "SIG$signal $ext: no run could be interrupted while writing"
      continue
    }
    [ "$(digest "out.$ext")" = "$before" ] || fail "SIG$signal: out.$ext changed"
    [ ! -e ".out.tmp$killed_pid.$ext" ] ||
      fail "SIG$signal: the temporary .out.tmp$killed_pid.$ext was left behind"
    want=$((128 + $(kill -l "$signal")))
    [ "$killed_status" = "$want" ] ||
      fail "SIG$signal: exit status $killed_status, expected $want (the signal's, as a shell reports it)"
  done
done
finish
