#!/usr/bin/env bash
# Atomic outputs: a run killed while it writes leaves the previous file intact (byte for
# byte), never a truncated one; the next run replaces it whole. Images (PNG, EXR) and the
# gallery (images and index.html) are killed mid-write with SIGKILL, which nothing can catch.
source "$(dirname "$0")/cli_lib.sh"
command -v oiiotool >/dev/null || skip "oiiotool not found (openimageio-tools: ./setup.sh --tests)"

# valid FILE…: every image reads back whole (oiiotool --stats reads every pixel).
valid() { oiiotool --stats "$@" >/dev/null 2>&1; }
digest() { sha256sum "$1" | cut -d' ' -f1; }

for ext in exr png; do
  expect 0 "$LIGHTLAB" render "$SOURCE_DIR/tests/cli/scenes/lit.toml" -o "out.$ext"
  before=$(digest "out.$ext")
  valid "out.$ext" || fail "out.$ext: the first render is not a valid image"
  caught=0
  for size in 2048x2048 4096x4096; do  # bigger when the machine is too fast to catch
    if kill_mid_write KILL "$ext" "$size"; then
      rm -f ".out.tmp$killed_pid.$ext"  # SIGKILL leaves it (nothing can run); never the target
      caught=1
      break
    fi
  done
  [ $caught = 1 ] || fail "$ext: no run could be killed while writing"
  [ "$(digest "out.$ext")" = "$before" ] || fail "out.$ext changed after a run killed mid-write"
  valid "out.$ext" || fail "out.$ext is not a valid image after a run killed mid-write"
  # The next run completes and replaces the file whole.
  expect 0 "$LIGHTLAB" render watt-kd-ks -o "out.$ext" --size 512x512
  [ "$(digest "out.$ext")" != "$before" ] || fail "out.$ext was not replaced by a complete run"
  valid "out.$ext" || fail "out.$ext: the complete run wrote an invalid image"
  no_temporaries .
done

# The gallery: killed at several moments, every file it shows is whole (old or new, never
# cut), index.html included.
expect 0 "$LIGHTLAB" gallery --out gallery --size 48x48
old_index=$(digest gallery/index.html)
for delay in 0.4 1.0 1.8; do
  "$LIGHTLAB" gallery --out gallery --size 320x320 >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  find gallery -maxdepth 1 -name '.*.tmp*' -delete  # the killed run's, see above
  valid gallery/*.png gallery/*.exr || fail "gallery killed after ${delay} s: an image is not whole: $(
    for f in gallery/*.png gallery/*.exr; do valid "$f" || echo "$f"; done)"
  # index.html is the old one, or (on a machine fast enough to get there) a whole new one.
  [ "$(digest gallery/index.html)" = "$old_index" ] || [ "$(tail -c 8 gallery/index.html)" = "</html>" ] ||
    fail "gallery killed after ${delay} s: index.html is cut"
done
finish
