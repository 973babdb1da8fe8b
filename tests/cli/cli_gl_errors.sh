#!/usr/bin/env bash
# GL errors: each is provoked in Mesa itself (fault_shim.c passes one bad argument to the real
# entry point) and must be reported with the call's name and the error (exit 1, no image).
# No GL error may be left unread: the shim's audit reports any still pending when lightlab
# releases its context.
source "$(dirname "$0")/cli_lib.sh"
: "${FAULT_SHIM:?FAULT_SHIM must name the fault-injection library}"
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml

with_fault() {
  local spec=$1
  shift
  LD_PRELOAD=$FAULT_SHIM LLFAULT=$spec,audit ASAN_OPTIONS=${ASAN_OPTIONS:-}:verify_asan_link_order=0 "$@"
}
# unread: the audit's report, if any.
expect_all_read() {
  ! grep -q 'llfault:' <<<"$err" || fail "${1:-}: $(grep 'llfault:' <<<"$err")"
}

# CALL ERROR [occurrences to try]
while read -r call error occurrences; do
  for k in $(seq 1 "$occurrences"); do
    exts="png exr"
    [ "$k" = 1 ] || exts=png  # the buffer format matters to the first call only
    for ext in $exts; do
      expect 1 with_fault "gl=$call,call=$k" "$LIGHTLAB" render "$lit" -o "out.$ext"
      expect_err "$call\(.*\): $error" "$call (call $k, $ext)"
      expect_all_read "$call (call $k, $ext)"
      expect_no_file "out.$ext"
    done
  done
done <<'CALLS'
glLightfv GL_INVALID_ENUM 2
glMaterialfv GL_INVALID_ENUM 2
glMaterialf GL_INVALID_VALUE 2
glLightModelfv GL_INVALID_ENUM 1
glShadeModel GL_INVALID_ENUM 1
glEnable GL_INVALID_ENUM 3
glClear GL_INVALID_VALUE 1
glDrawElements GL_INVALID_VALUE 2
CALLS

# glFinish: the driver's own at the end of the draw, then the read-back's (render reads an
# 8-bit buffer's bytes only, a float buffer's floats only). An error pending after either is
# lightlab's to report.
for k in 1 2; do
  expect 1 with_fault "gl=glFinish,call=$k" "$LIGHTLAB" render "$lit" -o out.png
  expect_err 'glFinish.*GL_INVALID_ENUM' "glFinish (call $k)"
  expect_all_read "glFinish (call $k)"
  expect_no_file out.png
done

# The gallery: a GL error in one scene is reported, with the scene, and the command fails.
expect 1 with_fault gl=glDrawElements,call=1 "$LIGHTLAB" gallery --out gallery --size 16x16 --only ambient
expect_err 'ambient.*glDrawElements\(.*\): GL_INVALID_VALUE'
expect_all_read "gallery"

# Without a fault nothing is left unread either, and every context is destroyed.
for ext in png exr; do
  expect 0 with_fault none "$LIGHTLAB" render "$lit" -o "ok.$ext"
  expect_all_read "clean render ($ext)"
done
expect 0 with_fault none "$LIGHTLAB" gallery --out clean --size 16x16
expect_all_read "clean gallery"
finish
