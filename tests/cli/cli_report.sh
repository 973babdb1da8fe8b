#!/usr/bin/env bash
# lightlab report: the four stages as child processes and the front page built from their JSON.
# The page's conformance counts must be the ones conform.json holds; a skipped or failed stage
# is said so on the page (and in the exit status); bad usage is exit 2 before anything runs.
source "$(dirname "$0")/cli_lib.sh"
command -v python3 >/dev/null || skip "python3 not found (the JSON is read with it)"

# page_has FILE REGEX WHAT: the page matches the extended regex.
page_has() {
  grep -qE -- "$2" "$1" || fail "$1: ${3:-does not match /$2/}"
}

# The whole report, quick.
expect 0 "$LIGHTLAB" report --out r --quick
for stage in gallery conform study stability; do
  expect_err "\[[1-4]/4\] $stage: .* …" "the start line of $stage"
  expect_err "\[[1-4]/4\] $stage: ok.* — [0-9.]+ s" "the end line of $stage"
done
[ -f r/index.html ] || fail "r/index.html was not written"
for stage in gallery conform study stability; do
  [ -f "r/$stage/index.html" ] || fail "r/$stage/index.html was not written"
  page_has r/index.html "href='$stage/index.html'" "no link to $stage/index.html"
done
for json in conform/conform.json study/study.json stability/stability.json; do
  [ -f "r/$json" ] || fail "r/$json was not written"
  python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "r/$json" ||
    fail "r/$json is not valid JSON"
done
page_has r/index.html 'Every stage that ran succeeded' "the headline does not say all passed"
page_has r/index.html "src='gallery/[a-z0-9-]+\.png'" "no gallery thumbnail"

# The conformance verdicts on the page are conform.json's.
counts=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["summary"]
print(s["scenes"], s["pass"], s["fail_expected"], s["fail_unexplained"])' r/conform/conform.json)
read -r scenes pass expected unexplained <<<"$counts"
[ "${scenes:-0}" -gt 0 ] || fail "conform.json has no scenes: '$counts'"
page_has r/index.html "id=conform-scenes>$scenes<" "the page's scene count is not conform.json's ($scenes)"
page_has r/index.html "id=conform-pass>$pass<" "the page's pass count is not conform.json's ($pass)"
page_has r/index.html "id=conform-expected>$expected<" \
  "the page's known-deviation count is not conform.json's ($expected)"
page_has r/index.html "id=conform-unexplained[^>]*>$unexplained<" \
  "the page's unexplained count is not conform.json's ($unexplained)"

# So are stability's counts, and each deviation links to its reproduction.
python3 - r/stability/stability.json r/index.html <<'EOF' || fail "stability counts or reproductions"
import json, re, sys
j = json.load(open(sys.argv[1]))
page = open(sys.argv[2], encoding="utf-8").read()
bad = 0
for verdict in ("ok", "deviation", "undefined", "refused"):
    n = j["summary"].get(verdict, 0)
    if f"id=stability-{verdict}>{n}<" not in page:
        print(f"stability {verdict}: the page does not say {n}", file=sys.stderr)
        bad += 1
for c in j["cases"]:
    if c["verdict"] == "deviation" and "reproduction" in c:
        link = f"stability/{c['reproduction']['dir']}/repro.c"
        if link not in page:
            print(f"no link to {link}", file=sys.stderr)
            bad += 1
sys.exit(1 if bad else 0)
EOF

# Nothing temporary left anywhere below r (.NAME.tmpPID.EXT, or study's .child).
left=$(find r -name '.*.tmp*' -o -name '.child' 2>/dev/null)
[ -z "$left" ] || fail "temporaries left below r: $left"

# Skipped stages are said so, and not run.
expect 0 "$LIGHTLAB" report --out s --quick --skip study --skip stability
[ -f s/index.html ] || fail "s/index.html was not written"
page_has s/index.html 'Skipped \(--skip study\)' "the page does not say study was skipped"
page_has s/index.html 'Skipped \(--skip stability\)' "the page does not say stability was skipped"
expect_no_file s/study s/stability
expect_err '\[3/4\] study: skipped'

# A stage that fails: the page is still written and names it; the status is the child's.
echo '{ not json' >bad.json
expect 2 "$LIGHTLAB" report --out f --skip gallery,study,stability --expected bad.json
[ -f f/index.html ] || fail "f/index.html was not written after a failed stage"
page_has f/index.html 'Something failed' "the page does not say something failed"
page_has f/index.html 'conform: FAILED \(exit 2' "the page does not name the failed stage"
no_temporaries f

# Bad usage: exit 2, nothing run.
expect 2 "$LIGHTLAB" report --out u --no-such-option
expect 2 "$LIGHTLAB" report --out u --skip nothing
expect 2 "$LIGHTLAB" report --out u --expected missing.json
expect_err 'missing\.json'
expect_no_file u/index.html

finish
