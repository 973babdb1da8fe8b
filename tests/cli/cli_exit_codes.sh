#!/usr/bin/env bash
# Exit codes and messages of bad usage and bad input (exit status 2), never a crash; every bad
# scene of tests/scenes/bad gives its expected file:line:col message through the binary.
source "$(dirname "$0")/cli_lib.sh"
bad_dir=$SOURCE_DIR/tests/scenes/bad
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml

# Usage
expect 0 "$LIGHTLAB" --version
grep -qE '^lightlab [0-9]' <<<"$out" || fail "--version prints '$out'"
expect 0 "$LIGHTLAB" --help
expect 2 "$LIGHTLAB"
expect 2 "$LIGHTLAB" no-such-command
expect 2 "$LIGHTLAB" render
expect 2 "$LIGHTLAB" render ambient
expect 2 "$LIGHTLAB" render ambient -o x.png --no-such-option
expect 2 "$LIGHTLAB" render ambient -o x.png --driver nonexistent
expect_err 'driver'
expect 2 "$LIGHTLAB" render ambient -o x.png --backend nonexistent
expect 2 "$LIGHTLAB" render ambient -o x.jpg
expect_err 'x\.jpg.*\.png.*\.exr'
expect 2 "$LIGHTLAB" render ambient -o noextension
for size in 0x10 10x0 -5x10 10x 10 axb 10x10x10 16385x1 1x16385 16384x8193 99999999999x1; do
  expect 2 "$LIGHTLAB" render ambient -o x.png --size "$size"
  expect_err -- '--size' "--size $size"
done
expect_no_file x.png x.jpg noextension

# Scenes that are not there or not scenes
expect 2 "$LIGHTLAB" render no-such-scene -o x.png
expect_err "'no-such-scene' is neither a scene file nor a built-in scene \\(lightlab gallery --list\\)"
# A near miss of a built-in name is suggested (the loader's rule for keys).
expect 2 "$LIGHTLAB" render spott -o x.png
expect_err "'spott' is neither a scene file nor a built-in scene \\(did you mean 'spot'\\?\\)"
expect 2 "$LIGHTLAB" render missing.toml -o x.png
expect_err 'missing\.toml'
expect 2 "$LIGHTLAB" check missing.toml
expect_err 'missing\.toml'
mkdir -p adir.toml
expect 2 "$LIGHTLAB" check adir.toml
expect_err 'adir\.toml'
head -c 4096 /dev/urandom >garbage.toml
expect 2 "$LIGHTLAB" check garbage.toml
expect_err '^garbage\.toml:[0-9]+:[0-9]+: error: '
printf '[image]\nwidth = 64\n\0\0\0' >nul.toml
expect 2 "$LIGHTLAB" check nul.toml
printf '\xef\xbb\xbf[image]\nwidth = "\xff\xfe"\n' >badutf8.toml
expect 2 "$LIGHTLAB" check badutf8.toml
expect_err '^badutf8\.toml:2:'
: >empty.toml  # every key is optional: an empty scene is GL's defaults
expect 0 "$LIGHTLAB" check empty.toml
# Over the loader's file size limit (16 MiB): refused before it is read.
head -c $((17 << 20)) /dev/zero | tr '\0' '#' >huge.toml
expect 2 "$LIGHTLAB" check huge.toml
expect_err 'huge\.toml'
expect_no_file x.png

# Every bad scene, in one run of check (each start of lightlab costs about 0.5 s of CPU in the
# dynamic loader): exit 2, each file's "# expect:" message at its line:col, none said ok.
bad=("$bad_dir"/*.toml)
[ ${#bad[@]} -ge 40 ] || fail "only ${#bad[@]} bad scenes found in $bad_dir"
expect 2 "$LIGHTLAB" check "${bad[@]}"
for f in "${bad[@]}"; do
  want=$(sed -n 's/^# expect: //p' "$f" | head -1)
  if [ -n "$want" ]; then
    grep -qF -- "$f:${want%%: *}: error: ${want#*: }" <<<"$err" ||
      fail "$(basename "$f"): no message '$f:$want' from check"
  else
    grep -qF -- "$f:" <<<"$err" || fail "$(basename "$f"): check says nothing about it"
  fi
  ! grep -qF -- "$f: ok" <<<"$out" || fail "$(basename "$f"): check says ok"
done
# render refuses them too (exit 2, no file): some of each kind, among them scenes that GL
# refuses but the reference accepts (target = "reference"; check says ok to those).
for name in syntax_duplicate_key unknown_key_shinyness camera_far_le_near triangles_over_limit \
  wrong_length_colour grid_lists_disagree; do
  expect 2 "$LIGHTLAB" render "$bad_dir/$name.toml" -o "bad-$name.png"
  expect_err "$name\.toml:[0-9]+:[0-9]+: error: "
  expect_no_file "bad-$name.png"
done
printf '[render]\ntarget = "reference"\n[[objects]]\n[objects.material]\nshininess = 810.0\n' \
  >reference-only.toml  # the lecture's shininess 810: the reference renders it, GL may not
expect 0 "$LIGHTLAB" check reference-only.toml
expect 2 "$LIGHTLAB" render reference-only.toml -o reference-only.png
expect_err 'GL cannot render'
expect_err 'shininess = 810 is outside GL.s range'
expect_no_file reference-only.png

# The good ones pass, and check prints what it found.
expect 0 "$LIGHTLAB" check "$lit" "$SOURCE_DIR"/app/scenes/*.toml
grep -qF "$lit: ok (2 lights, 2 objects" <<<"$out" || fail "check output: $out"
# One of each is said in the singular.
printf '[[lights]]\n[[objects]]\nmesh = "plane"\ndivisions = 1\n' >one.toml
expect 0 "$LIGHTLAB" check one.toml
grep -qF "one.toml: ok (1 light, 1 object, 2 triangles)" <<<"$out" || fail "check output: $out"
# One bad file among good ones: 2, and the good ones are still reported.
expect 2 "$LIGHTLAB" check "$lit" "$bad_dir/enum_mesh.toml"
grep -qF "$lit: ok" <<<"$out" || fail "check stopped at the bad file: $out"
no_temporaries .
finish
