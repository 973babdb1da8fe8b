#!/usr/bin/env bash
# compare and conform include the stability cases that concern each scene's LightingKey, and
# only those: a spot scene gets spot cases, a scene without spot lights none; a deviation GL
# makes in the scene's regime is marked known or unexpected from the known-deviations list.
source "$(dirname "$0")/cli_lib.sh"

# cases_of JSON [SCENE_INDEX]: the case names of a compare.json (or of conform.json's scene).
cases_of() {
  python3 - "$@" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
s = j["scenes"][int(sys.argv[2])] if len(sys.argv) > 2 else j
st = s["stability"]
assert st is not None, "no stability section"
for c in st["cases"]:
    assert c["verdict"] in ("ok", "deviation", "undefined", "refused"), c
    print(c["case"], c["verdict"], "known" if c["known_deviation"] else "-", sep="\t")
PY
}

expect 0 "$LIGHTLAB" compare spot --out c --level raster-float --no-softpipe
spot=$(cases_of c/spot/compare.json) || fail "spot: compare.json has no stability section"
[ "$(grep -c spot <<<"$spot")" -ge 3 ] || fail "spot: fewer than 3 spot cases: $spot"
grep -q two-sided <<<"$spot" && fail "spot is one-sided, yet got two-sided cases: $spot"
grep -qE '^  stability +[0-9]+ cases concern this scene \(positional, spot' <<<"$out" ||
  fail "compare's summary has no stability line: $out"

expect 0 "$LIGHTLAB" compare lambert-kd --out c --level raster-float --no-softpipe
lambert=$(cases_of c/lambert-kd/compare.json) || fail "lambert: no stability section"
[ -n "$lambert" ] || fail "lambert: no case at all"
grep -qE 'spot|attenuat|local-viewer|two-sided' <<<"$lambert" &&
  fail "lambert (one directional light, no spot, no attenuation): got cases it lacks: $lambert"

# A scene in the regime of a known Mesa deviation: shininess 0 with an attenuated light.
cat >shin0.toml <<'T'
[[lights]]
position = [0.0, 0.0, 4.0, 1.0]
specular = [1.0, 1.0, 1.0]
attenuation = [2.0, 0.0, 0.0]
[[objects]]
mesh = "sphere"
[objects.material]
specular = [1.0, 1.0, 1.0]
shininess = 0.0
T
run "$LIGHTLAB" compare shin0.toml --out c --level raster-float --no-softpipe
grep -qP '^shininess-0-attenuated\tdeviation\tknown$' <<<"$(cases_of c/shin0/compare.json)" ||
  fail "shin0: shininess-0-attenuated is not a known deviation: $(cases_of c/shin0/compare.json)"
# The known deviations travel with the binary: a copy of it elsewhere, run from a folder with
# no tests/ beside it, still knows them (it once looked in ./tests and in ../../tests).
mkdir -p elsewhere/a/b empty && cp "$LIGHTLAB" elsewhere/a/b/lightlab
cd empty || exit 1
run ../elsewhere/a/b/lightlab compare ../shin0.toml --out ../c2 --level raster-float --no-softpipe
[ "$rc" -le 1 ] || fail "a copy of the binary elsewhere: exit $rc: $err"
cd "$WORK" || exit 1
grep -qP '^shininess-0-attenuated\tdeviation\tknown$' <<<"$(cases_of c2/shin0/compare.json)" ||
  fail "a copy elsewhere: shininess-0-attenuated is not known: $(cases_of c2/shin0/compare.json)"
echo '{"deviations": []}' >none.json
expect 1 "$LIGHTLAB" compare shin0.toml --out c --level raster-float --no-softpipe \
  --stability-expected none.json
grep -q 'UNEXPECTED deviation shininess-0-attenuated' <<<"$out" ||
  fail "shin0 with no known deviations: not reported as unexpected: $out"
expect 0 "$LIGHTLAB" compare lambert-kd --out c --level raster-float --no-softpipe --no-stability
python3 -c 'import json,sys; sys.exit(json.load(open("c/lambert-kd/compare.json"))["stability"] is not None)' ||
  fail "--no-stability: compare.json still has a stability section"

# conform: the same per-scene selection, in conform.json and on each scene's page.
expect 0 "$LIGHTLAB" conform spot lambert-kd --report r --level raster-float --no-softpipe
[ "$(cases_of r/conform.json 0)" = "$spot" ] || fail "conform's spot cases differ from compare's"
[ "$(cases_of r/conform.json 1)" = "$lambert" ] || fail "conform's lambert cases differ"
grep -q 'Stability cases for this scene' r/spot/index.html || fail "r/spot/index.html: no stability table"
finish
