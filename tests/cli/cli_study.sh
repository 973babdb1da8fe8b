#!/usr/bin/env bash
# lightlab study: error against run time. Every variant that ran has an error against the truth
# (the reference in long double) and a median time; the truth's own error is 0; the Pareto front
# is the set of variants no other beats on both; the shading study's points cover every method
# and tessellation asked for; the report has its log–log chart.
source "$(dirname "$0")/cli_lib.sh"

expect 0 "$LIGHTLAB" study spot two-sided --report s --no-softpipe --runs 2 --size 64x64 \
  --slices 8,16,32 --shading-size 48
[ -s s/index.html ] || fail "no s/index.html"
grep -q '<svg' s/index.html || fail "s/index.html has no chart"
python3 - <<'PY' || fail "study.json does not hold what it should"
import json
j = json.load(open("s/study.json"))
assert [s["scene"] for s in j["scenes"]] == ["spot", "two-sided"], j["scenes"]
for s in j["scenes"]:
    ran = [v for v in s["variants"] if v["ran"]]
    names = [v["name"] for v in ran]
    assert "GL llvmpipe" in names and "reference double" in names, names
    assert not any(v["name"] == "GL softpipe" and v["ran"] for v in s["variants"]), "--no-softpipe"
    for v in ran:
        t = v["timing"]
        assert len(t["runs_s"]) == 2 and t["median_s"] > 0, v
        if v["truth"]:
            assert "error" not in v, v  # the truth is what the others are measured against
            continue
        assert v["error"]["max_abs"] >= 0 and v["error"]["pixels"] > 0, v
    # The Pareto front by (time, error): no front member is beaten on both by another variant.
    measured = [v for v in ran if not v["truth"]]
    front = [v for v in measured if v["pareto"]]
    assert front, "empty Pareto front"
    for f in front:
        for v in measured:
            assert not (v["time_s"] < f["time_s"] and v["error"]["max_abs"] < f["error"]["max_abs"]), (f["name"], v["name"])
    # GL llvmpipe in float agrees with the truth to far better than one 8-bit level.
    gl = next(v for v in ran if v["name"] == "GL llvmpipe")
    assert gl["error"]["max_abs"] < 1.0 / 255, gl["error"]
points = j["shading"]["points"] if isinstance(j["shading"], dict) and "points" in j["shading"] else None
assert points, "no shading study points"
for method in ("flat", "gouraud", "phong"):
    slices = sorted({p["slices"] for p in points if p["method"] == method and p["ran"]})
    assert slices == [8, 16, 32], (method, slices)
# Finer tessellation never makes Gouraud's reference error worse by much: the mean at 32 slices
# is below the mean at 8 (the interpolation error falls as the square of the facet size).
g = {p["slices"]: p["mean_levels"] for p in points
     if p["method"] == "gouraud" and p["renderer"] == "reference float" and p["ran"]}
assert g[32] < g[8], g
PY
expect 2 "$LIGHTLAB" study spot --report s2 --slices 8,x
expect 2 "$LIGHTLAB" study no-such-scene --report s3
finish
