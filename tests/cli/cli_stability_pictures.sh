#!/usr/bin/env bash
# The stability page shows each deviation as a picture: the reproduction's scene rendered by GL
# on the driver that deviated and by the reference. A known Mesa deviation (shininess 0 with an
# attenuated light, tests/expected_stability.json) must show pictures that differ.
source "$(dirname "$0")/cli_lib.sh"
command -v oiiotool >/dev/null || skip "oiiotool not found (openimageio-tools: ./setup.sh --tests)"

expect 0 "$LIGHTLAB" stability --filter shininess-0-attenuated --out s
d=s/repro/shininess-0-attenuated
for f in gl.png reference.png; do
  [ -s "$d/$f" ] || fail "$d/$f: no picture"
  grep -q "src=\"repro/shininess-0-attenuated/$f\"" s/index.html || fail "index.html does not show $f"
done
# GL's picture is not the reference's: the deviation is visible (mean error > 1e-3; measured
# 7.2e-3 on llvmpipe, Mesa 22.3.6), and oiiotool --diff fails on it.
oiiotool "$d/gl.png" "$d/reference.png" --diff >diff.txt 2>&1 && fail "GL's and the reference's pictures are identical"
mean=$(sed -n 's/.*Mean error = \([0-9.e+-]*\).*/\1/p' diff.txt)
python3 -c "import sys; sys.exit(0 if float('${mean:-0}') > 1e-3 else 1)" ||
  fail "the deviation is not visible: mean error ${mean:-?} (diff: $(cat diff.txt))"
python3 - <<'PY' || fail "stability.json: no pictures in the reproduction"
import json
j = json.load(open("s/stability.json"))
c = [c for c in j["cases"] if c["name"] == "shininess-0-attenuated"][0]
assert c["reproduction"]["gl_picture"] == "gl.png", c["reproduction"]
assert c["reproduction"]["reference_picture"] == "reference.png", c["reproduction"]
PY
finish
