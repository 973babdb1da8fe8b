#!/usr/bin/env bash
# Determinism across processes: the same scene rendered twice gives byte-identical files
# (images and their metadata; EXR: but for the time stamp OpenImageIO adds), for llvmpipe and softpipe, PNG and EXR, the whole gallery; and
# identical pixels whatever llvmpipe's thread count (the metadata records LP_NUM_THREADS, so
# only the pixels are compared there). In one process: determinism_test.cpp.
source "$(dirname "$0")/cli_lib.sh"
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml
# same_pixels A B: every channel of every pixel equal (idiff: no difference above 0 allowed).
same_pixels() { idiff -fail 0 -failpercent 0 -hardfail 0 -warn 0 "$1" "$2" >/dev/null 2>&1; }
# same_file A B: byte-identical, except that OpenImageIO stamps EXR files with the time they
# were written (DateTime): for those, the same pixels and the same metadata otherwise.
meta() { oiiotool --info -v "$1" | sed 1,2d | grep -v "^ *DateTime: "; }
same_file() {
  cmp -s "$1" "$2" && return 0
  [ "${1##*.}" = exr ] && same_pixels "$1" "$2" && [ "$(meta "$1")" = "$(meta "$2")" ]
}

for driver in llvmpipe softpipe; do
  for ext in png exr; do
    expect 0 "$LIGHTLAB" render "$lit" -o "a-$driver.$ext" --driver "$driver"
    expect 0 "$LIGHTLAB" render "$lit" -o "b-$driver.$ext" --driver "$driver"
    same_file "a-$driver.$ext" "b-$driver.$ext" || fail "$driver $ext: two renders differ"
  done
done

command -v idiff >/dev/null && command -v oiiotool >/dev/null || skip "idiff, oiiotool not found (openimageio-tools: ./setup.sh --tests)"
if true; then
  for threads in 1 3 8; do
    expect 0 env LP_NUM_THREADS=$threads "$LIGHTLAB" render "$lit" -o "t$threads.exr" --size 301x157
  done
  same_pixels t1.exr t3.exr || fail "LP_NUM_THREADS 1 and 3 give different pixels"
  same_pixels t1.exr t8.exr || fail "LP_NUM_THREADS 1 and 8 give different pixels"
  # The comparison itself can fail: two different scenes are told apart.
  expect 0 "$LIGHTLAB" render ambient -o other.exr --size 301x157
  ! same_pixels t1.exr other.exr || fail "idiff finds no difference between two scenes"
else
  echo "idiff not found (openimageio-tools): thread-count case left out"
fi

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
      same_file "ra-$precision.$ext" "rb-$precision.$ext" || fail "reference $precision $ext: two renders differ"
    done
  done
else
  echo "render --renderer reference: not there yet, case left out (determinism_test.cpp covers it)"
fi
finish
