#!/usr/bin/env bash
# The probe level in chunks (lib/verify/comparison.cpp, kProbeChunk): the probes go to GL — this
# process's llvmpipe and the softpipe child — a bounded number at a time, into one buffer that
# no chunk clears, so that every report figure and every image is the same whatever the chunk
# size: one chunk, 1000 probes, 7 probes (hundreds of chunks, every group split across them).
source "$(dirname "$0")/cli_lib.sh"
command -v jq >/dev/null && command -v idiff >/dev/null || skip "jq, idiff not found"

# The report without its timings and without the per-run provenance.
report() { jq -S 'del(.. | .gl_seconds?, .reference_seconds?)' "$1"; }
same_pixels() { idiff -fail 0 -failpercent 0 -hardfail 0 -warn 0 "$1" "$2" >/dev/null 2>&1; }

for scene in two-sided shading-phong eight-lights; do
  expect 0 "$LIGHTLAB" compare "$scene" --size 97x81 --level probe --no-stability --out one \
    --probe-chunk 100000000
  for chunk in 1000 7; do
    expect 0 "$LIGHTLAB" compare "$scene" --size 97x81 --level probe --no-stability \
      --out "c$chunk" --probe-chunk "$chunk"
    [ "$(report "one/$scene/compare.json")" = "$(report "c$chunk/$scene/compare.json")" ] ||
      fail "$scene: the report with $chunk probes a chunk differs from one chunk's"
    n=0
    for f in one/"$scene"/*.png one/"$scene"/*.exr; do
      same_pixels "$f" "c$chunk/${f#one/}" || fail "$scene: ${f#one/} differs with $chunk a chunk"
      n=$((n + 1))
    done
    [ "$n" -eq 12 ] || fail "$scene: $n probe images, expected 12 (two drivers, six each)"
  done
  # Both drivers' levels were there, and the spread between them.
  jq -e '.levels | map(.level) == ["probe-llvmpipe", "probe-softpipe"]' \
    "one/$scene/compare.json" >/dev/null || fail "$scene: not both probe levels"
done
# The comparisons can fail: two scenes' reports and images are told apart.
[ "$(report one/two-sided/compare.json)" != "$(report one/eight-lights/compare.json)" ] ||
  fail "report() finds no difference between two scenes"
! same_pixels one/two-sided/probe-llvmpipe-gl.exr one/eight-lights/probe-llvmpipe-gl.exr ||
  fail "idiff finds no difference between two scenes"
finish
