#!/usr/bin/env bash
# One name for the output folder everywhere (-o/--out; --report and --output kept as aliases),
# an unknown option answered with the nearest known one, and --help that lists every exit code.
source "$(dirname "$0")/cli_lib.sh"

# Unknown options: the nearest known option of that command, exit 2.
expect 2 "$LIGHTLAB" conform spot --outt r
expect_err "conform: error: unknown option '--outt' \(did you mean '--out'\?\)" "conform --outt"
expect_err "lightlab conform --help lists its options" "conform --outt"
expect 2 "$LIGHTLAB" render spot --ouput x.png
expect_err "render: error: unknown option '--ouput' \(did you mean '--output'\?\)" "render --ouput"
expect 2 "$LIGHTLAB" compare spot --levels raster
expect_err "unknown option '--levels' \(did you mean '--level'\?\)" "compare --levels"
expect 2 "$LIGHTLAB" stability --sed 3
expect_err "unknown option '--sed' \(did you mean '--seed'\?\)" "stability --sed"
# Nothing near: no guess, still the pointer to --help.
expect 2 "$LIGHTLAB" check --zzzzzzzz
expect_err "check: error: unknown option '--zzzzzzzz'$" "check --zzzzzzzz"
grep -q 'did you mean' <<<"$err" && fail "check --zzzzzzzz: a guess for nothing near: $err"
expect_no_file r x.png

# -o/--out on every command that writes a folder or a file, the old names kept.
for c in report compare gallery conform study stability render trace; do
  expect 0 "$LIGHTLAB" "$c" --help
  grep -qE -- '^ +-o,([-a-z]+,)*--out[ ,]' <<<"$out" || fail "$c --help: no -o,--out: ${out:0:600}"
done
for c in conform study; do
  expect 0 "$LIGHTLAB" "$c" --help
  grep -qE -- '^ +-o,-r,--out,--report ' <<<"$out" || fail "$c --help: the alias -r,--report is gone"
done
expect 0 "$LIGHTLAB" conform lambert-kd --out viaout --level raster-float --no-softpipe --no-stability
[ -f viaout/conform.json ] || fail "conform --out viaout: no viaout/conform.json"
expect 0 "$LIGHTLAB" conform lambert-kd --report viareport --level raster-float --no-softpipe \
  --no-stability
[ -f viareport/conform.json ] || fail "conform --report viareport: no viareport/conform.json"
expect 0 "$LIGHTLAB" render lambert-kd --size 16x16 --out r.png --renderer reference
[ -s r.png ] || fail "render --out r.png wrote nothing"

# --help lists every exit status the command can give.
expect 0 "$LIGHTLAB" conform --help
for code in 0 1 2 3; do
  grep -qE "(status: |; )$code " <<<"$out" || fail "conform --help: exit status $code not listed"
done
expect 0 "$LIGHTLAB" render --help
for code in 0 1 2 3; do
  grep -qE "(status: |; )$code " <<<"$out" || fail "render --help: exit status $code not listed"
done
finish
