#!/usr/bin/env bash
# Determinism across processes: the same scene rendered twice gives identical files, for
# llvmpipe and softpipe, PNG and EXR, the whole gallery (byte for byte, but for the time stamp
# OpenImageIO writes into EXR files); and identical pixels whatever llvmpipe's thread count
# (the metadata records LP_NUM_THREADS, so only pixels are compared there). In one process:
# determinism_test.cpp.
source "$(dirname "$0")/cli_lib.sh"
command -v idiff >/dev/null && command -v oiiotool >/dev/null ||
  skip "idiff, oiiotool not found (openimageio-tools: ./setup.sh --tests)"
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml

# same_pixels A B: every channel of every pixel equal (idiff: no difference above 0 allowed).
same_pixels() { idiff -fail 0 -failpercent 0 -hardfail 0 -warn 0 "$1" "$2" >/dev/null 2>&1; }
# same_file A B: byte-identical, but for the 19 bytes of an EXR file's capDate (the time
# OpenImageIO stamps it with: "capDate\0string\0", a 4-byte size, "YYYY:MM:DD HH:MM:SS").
same_file() {
  cmp -s "$1" "$2" && return 0
  [ "${1##*.}" = exr ] && [ "$(stat -c %s "$1")" = "$(stat -c %s "$2")" ] || return 1
  local at
  at=$(LC_ALL=C grep -abo capDate "$1" | head -1 | cut -d: -f1)
  [ -n "$at" ] || return 1
  # cmp -l numbers bytes from 1: the value is bytes at + 20 to at + 38.
  cmp -l "$1" "$2" | awk -v first=$((at + 20)) -v last=$((at + 38)) \
    '$1 < first || $1 > last { bad = 1 } END { exit bad }'
}

for driver in llvmpipe softpipe; do
  for ext in png exr; do
    expect 0 "$LIGHTLAB" render "$lit" -o "a-$driver.$ext" --driver "$driver"
    expect 0 "$LIGHTLAB" render "$lit" -o "b-$driver.$ext" --driver "$driver"
    same_file "a-$driver.$ext" "b-$driver.$ext" || fail "$driver $ext: two renders differ"
  done
done

for threads in 1 3 8; do
  expect 0 env LP_NUM_THREADS=$threads "$LIGHTLAB" render "$lit" -o "t$threads.exr" --size 301x157
done
same_pixels t1.exr t3.exr || fail "LP_NUM_THREADS 1 and 3 give different pixels"
same_pixels t1.exr t8.exr || fail "LP_NUM_THREADS 1 and 8 give different pixels"
# The comparisons can fail: two different scenes are told apart.
expect 0 "$LIGHTLAB" render ambient -o other.exr --size 301x157
! same_pixels t1.exr other.exr || fail "idiff finds no difference between two scenes"
! same_file t1.exr other.exr || fail "same_file finds no difference between two scenes"

expect 0 "$LIGHTLAB" gallery --out g1 --size 64x64
expect 0 "$LIGHTLAB" gallery --out g2 --size 64x64
n=0
for f in g1/*.png g1/*.exr; do
  same_file "$f" "g2/${f#g1/}" || fail "gallery: ${f#g1/} differs between two runs"
  n=$((n + 1))
done
[ "$n" -ge 50 ] || fail "gallery: only $n images"

# The reference renderer, once `render --renderer reference` exists.
if "$LIGHTLAB" render --help 2>/dev/null | grep -q -- '--renderer.*reference'; then
  for precision in float double long-double; do
    for ext in png exr; do
      expect 0 "$LIGHTLAB" render "$lit" -o "ra-$precision.$ext" --renderer reference --precision "$precision"
      expect 0 "$LIGHTLAB" render "$lit" -o "rb-$precision.$ext" --renderer reference --precision "$precision"
      same_file "ra-$precision.$ext" "rb-$precision.$ext" ||
        fail "reference $precision $ext: two renders differ"
    done
  done
else
  echo "render --renderer reference: not there yet, case left out (determinism_test.cpp covers it)"
fi
finish
