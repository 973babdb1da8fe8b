#!/usr/bin/env bash
# --driver zink (GL on Vulkan over lavapipe, docs/zink.md): refused with OSMesa, naming EGL (exit
# 2, nothing written); accepted with EGL, chosen by default for zink; and the GL child processes'
# timeout, said as such. The zink renders are skipped (exit 77) where lavapipe's Vulkan ICD is
# not installed.
source "$(dirname "$0")/cli_lib.sh"
lit=$SOURCE_DIR/tests/cli/scenes/lit.toml

# Refused before any context (no Vulkan needed): bad usage, exit 2, the message names EGL.
expect 2 "$LIGHTLAB" render "$lit" --driver zink --backend osmesa -o refused.png
expect_err 'render: error: --driver zink: zink runs only through EGL \(--backend egl\)' 'render zink/osmesa'
expect_no_file refused.png
# Every command that chooses a driver knows zink (CLI11 checks the name: a typo is exit 2).
expect 2 "$LIGHTLAB" render "$lit" --driver zinc -o typo.png
expect_err 'zinc' 'render --driver zinc'
for cmd in compare conform gallery trace; do
  run "$LIGHTLAB" "$cmd" --help
  grep -q 'llvmpipe,softpipe,zink' <<<"$out" || fail "$cmd --help does not list zink: $out"
done

# The stability suite judges llvmpipe and softpipe only: zink is refused there, saying where it
# is measured instead.
expect 2 "$LIGHTLAB" stability --drivers zink --filter clamp-edge-one --report stab
expect_err 'stability: error: --drivers zink: the suite judges llvmpipe and softpipe only' 'stability zink'

# A GL child process that runs past its time is killed and said to be (the softpipe probe child;
# exit 1, as for any failed probe child).
expect 1 env LIGHTLAB_GL_CHILD_TIMEOUT=0.001 "$LIGHTLAB" compare "$lit" --level probe \
  --no-stability --out timeout
expect_err 'softpipe child process failed \(no result in 0.001 s: killed; the limit is LIGHTLAB_GL_CHILD_TIMEOUT' 'child timeout'

[ -f /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || {
  echo "SKIP: no lavapipe Vulkan ICD (apt-get install mesa-vulkan-drivers): zink not run"
  [ "$failures" -gt 0 ] && finish
  exit 77
}

# Without the ICD (hidden in a private mount namespace, where that is allowed): exit 3, saying
# what is missing.
mkdir -p empty
if unshare -m sh -c 'mount --bind "$1" /usr/share/vulkan/icd.d' sh "$WORK/empty" 2>/dev/null; then
  expect 3 unshare -m sh -c 'mount --bind "$1" /usr/share/vulkan/icd.d && exec "$2" render "$3" --driver zink -o none.png' \
    sh "$WORK/empty" "$LIGHTLAB" "$lit"
  expect_err "render: error: --driver zink: zink needs lavapipe's Vulkan ICD .* \\(Debian: apt-get install mesa-vulkan-drivers\\)" 'no ICD'
  expect_no_file none.png
fi

# Accepted: EGL by default, or asked for.
expect 0 "$LIGHTLAB" render "$lit" --driver zink -o zink.png
[ -s zink.png ] || fail "render --driver zink wrote no zink.png"
expect 0 "$LIGHTLAB" render "$lit" --driver zink --backend egl -o zink-egl.exr
[ -s zink-egl.exr ] || fail "render --driver zink --backend egl wrote no zink-egl.exr"
# Mesa's "XDG_RUNTIME_DIR is invalid or not set" is kept out of the output.
! grep -q XDG_RUNTIME_DIR <<<"$out$err" || fail "XDG_RUNTIME_DIR noise in the output: $err"
# compare on zink: raster and probe levels, the vertex level skipped with its reason.
expect 0 "$LIGHTLAB" compare "$lit" --driver zink --no-stability --out cmp
grep -q 'vertex level skipped on zink: GL_FEEDBACK' <<<"$out" || fail "no vertex skip line: $out"
grep -q 'probe-zink' cmp/lit/compare.json || fail "no probe-zink level in compare.json"
grep -q '"level": "vertex"' cmp/lit/compare.json && fail "a vertex level on zink in compare.json"
grep -q 'zink (llvmpipe' cmp/lit/compare.json || fail "compare.json does not name zink's renderer"
finish
