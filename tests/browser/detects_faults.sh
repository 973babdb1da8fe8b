#!/usr/bin/env bash
# html_check finds every fault of fixtures/broken.html (exit 1, each one named) and passes
# fixtures/clean.html (exit 0): the browser tests can fail, and do not fail for nothing.
set -u
check=$1 chromium=$2 fixtures=$3
[ -x "$chromium" ] || { echo "SKIP: no Chromium at $chromium"; exit 77; }
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

out=$("$check" --chromium "$chromium" "$fixtures/broken.html" 2>&1)
rc=$?
echo "$out"
[ $rc = 1 ] || fail "broken.html: exit $rc, expected 1"
for want in 'image not loaded: .*/missing\.png' 'image not loaded: .*/not-an-image\.png' \
  'request failed: .*/missing\.png' 'console\.error: deliberate console error' \
  'uncaught exception: .*deliberate exception' 'broken link: .*/nowhere\.html'; do
  grep -qE "$want" <<<"$out" || fail "broken.html: no line matches /$want/"
done
! grep -q 'broken link: .*broken\.html' <<<"$out" || fail "a link to the page itself is not broken"

out=$("$check" --chromium "$chromium" "$fixtures/clean.html" 2>&1)
rc=$?
echo "$out"
[ $rc = 0 ] || fail "clean.html: exit $rc, expected 0"

# Usage and a missing file are errors of their own, not a pass.
"$check" --chromium "$chromium" "$fixtures/no-such-page.html" >/dev/null 2>&1
rc=$?
[ $rc = 2 ] || fail "a missing page: exit $rc, expected 2"
[ $failures = 0 ] || exit 1
echo "ok"
