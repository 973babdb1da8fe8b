#!/usr/bin/env bash
# Limits with clear errors: image size, tessellation, lights, objects, triangles, file size and
# the memory a render needs. A scene over a limit exits 2 with a message that names the limit,
# quickly (before the work), and writes nothing.
source "$(dirname "$0")/cli_lib.sh"
bad_dir=$SOURCE_DIR/tests/scenes/bad
# A refusal comes before any tessellation or allocation: seconds, not the minutes the work
# would take (a 4096 x 4096 sphere tessellates in about 10 s here, 8192² RGBA32F buffers take
# seconds to fill); the bound leaves room for a loaded CI machine and for ASan's slowdown.
max_seconds=10
sanitized && max_seconds=30

# refused WHAT REGEX CMD…: exit 2, stderr matches REGEX, within max_seconds, no output file.
refused() {
  local what=$1 regex=$2
  shift 2
  local start=$SECONDS
  expect 2 "$@"
  expect_err "$regex" "$what"
  [ $((SECONDS - start)) -le $max_seconds ] ||
    fail "$what: the refusal took $((SECONDS - start)) s (after doing the work?)"
  expect_no_file out.png out.exr
  echo "refused: $what: $(grep -m1 'error' <<<"$err")"
}

refused "image 16384 x 16384 (scene)" 'over the limit of 67108864' \
  "$LIGHTLAB" render "$bad_dir/image_too_many_pixels.toml" -o out.exr
printf '[image]\nwidth = 16385\n' >wide.toml
refused "image width 16385 (scene)" 'image\.width.*16384' "$LIGHTLAB" render wide.toml -o out.png
refused "--size 16384x4097" '--size.*64 Mpixels' "$LIGHTLAB" render ambient -o out.exr --size 16384x4097
refused "--size 16385x1" '--size.*16384' "$LIGHTLAB" render ambient -o out.exr --size 16385x1
refused "tessellation divisions 5000" 'divisions 5000 is outside \[1, 4096\]' \
  "$LIGHTLAB" render "$bad_dir/tessellation_divisions.toml" -o out.png
printf '[[objects]]\nmesh = "torus"\nsides = 4097\n' >sides.toml
refused "tessellation torus sides 4097" 'sides 4097 is outside \[3, 4096\]' \
  "$LIGHTLAB" render sides.toml -o out.png
refused "sphere 4096 x 4096 (33.5 M triangles)" 'over the limit of 16000000' \
  "$LIGHTLAB" render "$bad_dir/triangles_over_limit.toml" -o out.png
refused "9 lights" 'more than 8 lights' "$LIGHTLAB" render "$bad_dir/too_many_lights.toml" -o out.png

# 65537 objects: one [[objects]] and a 256 × 256 grid (the most one grid may have).
cat >objects.toml <<'TOML'
[[objects]]
mesh = "plane"
[[grids]]
mesh = "plane"
rows = 256
columns = 256
TOML
refused "65537 objects" 'over 65536 objects|more than 65536 objects' "$LIGHTLAB" render objects.toml -o out.png
# Exactly at the limits is accepted (check only: no render).
sed -i '1,2d' objects.toml
expect 0 "$LIGHTLAB" check objects.toml
grep -qF '65536 objects' <<<"$out" || fail "a 256 x 256 grid: $out"

# Memory: an 8192 x 8192 RGBA32F render needs about 2.5 GiB (colour buffer 1 GiB, depth
# 256 MiB, the read-back copy 1 GiB, the writer's). Under a 1.5 GiB address-space limit,
# lightlab must say so from its estimate and exit 2, not die of std::bad_alloc. ASan reserves
# terabytes of address space, so ulimit -v cannot run under it.
if sanitized; then
  echo "memory limit case left out under ASan (ulimit -v)"
else
  refused "8192 x 8192 RGBA32F under ulimit -v 1.5 GiB" '[Mm]emory' \
    bash -c "ulimit -v 1572864 && exec \"\$0\" render ambient -o out.exr --size 8192x8192" \
    "$LIGHTLAB"
  # The same limit leaves room for an ordinary render.
  expect 0 bash -c "ulimit -v 1572864 && exec \"\$0\" render ambient -o small.png --size 256x96" \
    "$LIGHTLAB"
fi
no_temporaries .
finish
