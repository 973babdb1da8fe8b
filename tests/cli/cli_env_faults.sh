#!/usr/bin/env bash
# Environment faults: no OSMesa context, a context that cannot be made current, a missing GL
# entry point, no EGL display, no window display. Each: exit 3, a message naming what failed,
# no image (never a silent black one), no crash. Faults are injected by fault_shim.c
# (LD_PRELOAD), Mesa's own failures where the environment can cause them.
source "$(dirname "$0")/cli_lib.sh"
: "${FAULT_SHIM:?FAULT_SHIM must name the fault-injection library}"
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml

# with_fault SPEC CMD…: runs CMD with the shim preloaded (ASan must not insist on coming first:
# the shim itself is built with it).
with_fault() {
  local spec=$1
  shift
  LD_PRELOAD=$FAULT_SHIM LLFAULT=$spec,audit ASAN_OPTIONS=${ASAN_OPTIONS:-}:verify_asan_link_order=0 "$@"
}

for ext in png exr; do
  expect 3 with_fault no-context "$LIGHTLAB" render "$lit" -o "out.$ext"
  expect_err 'OSMesaCreateContext' "no context ($ext)"
  expect 3 with_fault no-current "$LIGHTLAB" render "$lit" -o "out.$ext"
  expect_err 'OSMesaMakeCurrent' "no current context ($ext)"
  expect 3 with_fault no-proc=glLightfv "$LIGHTLAB" render "$lit" -o "out.$ext"
  expect_err 'glLightfv' "missing entry point ($ext)"
  expect 3 with_fault no-proc=glGetError "$LIGHTLAB" render "$lit" -o "out.$ext"
  expect_err 'glGetError' "missing glGetError ($ext)"
  expect_no_file "out.$ext"
done
expect 3 with_fault no-context "$LIGHTLAB" render "$lit" -o out.png --driver softpipe
expect_err 'OSMesaCreateContext'
expect 3 with_fault no-context "$LIGHTLAB" gallery --out gallery --size 16x16
expect_err 'OSMesaCreateContext'
expect_no_file gallery/index.html
# info: OSMesa gone, EGL still there: 0, and it says which is missing; both gone: 3.
no_egl=(env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json __EGL_VENDOR_LIBRARY_DIRS=/nonexistent)
expect 0 with_fault no-context "$LIGHTLAB" info
grep -q "osmesa / llvmpipe: unavailable: OSMesaCreateContext" <<<"$out" || fail "info: $out"
expect 3 with_fault no-context "${no_egl[@]}" "$LIGHTLAB" info
grep -q "osmesa / softpipe: unavailable: OSMesaCreateContext" <<<"$out" || fail "info: $out"
grep -q "egl / llvmpipe: unavailable: .*EGL" <<<"$out" || fail "info: $out"

# Mesa 22.3 crashes in OSMesaCreateContextAttribs when GALLIUM_DRIVER names no driver
# (measured: a NULL screen dereferenced). lightlab sets GALLIUM_DRIVER itself from --driver,
# so a stray value in the environment must never reach Mesa.
expect 0 env GALLIUM_DRIVER=nonexistent "$LIGHTLAB" render "$lit" -o stray.png
expect 0 env GALLIUM_DRIVER=nonexistent "$LIGHTLAB" render "$lit" -o stray-egl.png --backend egl
expect 0 env GALLIUM_DRIVER=nonexistent "$LIGHTLAB" info

# No OpenImageIO module: a PNG is encoded in process (lib/image/png.h), so `render -o x.png`
# never loads OpenImageIO; an EXR needs the module and says which file it could not load.
no_module=(env LIGHTLAB_IMAGE_MODULE="$WORK/no-such-module.so")
expect 0 "${no_module[@]}" "$LIGHTLAB" render "$lit" -o no-module.png
[ -s no-module.png ] || fail "render -o no-module.png without the module wrote no image"
expect 3 "${no_module[@]}" "$LIGHTLAB" render "$lit" -o no-module.exr  # the installation's fault
expect_err "no-module.exr: cannot load the image module $WORK/no-such-module.so" "EXR without the module"
expect_no_file no-module.exr
expect 3 "${no_module[@]}" "$LIGHTLAB" gallery --out no-module-gallery --size 16x16
expect_err "cannot load the image module" "gallery without the module"
no_temporaries .

# No EGL display: GLVND finds no vendor library.
expect 3 "${no_egl[@]}" "$LIGHTLAB" render "$lit" -o egl.png --backend egl
expect_err 'EGL' "no EGL display"
expect_no_file egl.png

# No window display: only once `lightlab window` exists.
if "$LIGHTLAB" --help 2>/dev/null | grep -qE "^ +window( |$)"; then
  expect 3 env -u DISPLAY -u WAYLAND_DISPLAY "$LIGHTLAB" window "$lit"
  expect_err "DISPLAY" "window without a display"
  expect 3 env -u WAYLAND_DISPLAY DISPLAY=:987 "$LIGHTLAB" window "$lit"  # no server there
  expect_err "[Dd]isplay" "window with a display that does not answer"
else
  echo "window: not built yet, case left out"
fi
finish
