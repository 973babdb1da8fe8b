#!/usr/bin/env bash
# compare and conform write only where they are told: the current directory is left as it was
# (the probe level's softpipe child used to create an empty ./compare there, its --out default).
source "$(dirname "$0")/cli_lib.sh"

mkdir here && cd here || exit 1
expect 0 "$LIGHTLAB" compare ambient --out "$WORK/cmp" --size 32x32 --no-stability
[ -s "$WORK/cmp/ambient/compare.json" ] || fail "compare wrote no $WORK/cmp/ambient/compare.json"
expect 0 "$LIGHTLAB" conform ambient --report "$WORK/cf" --size 32x32 --no-stability
[ -s "$WORK/cf/index.html" ] || fail "conform wrote no $WORK/cf/index.html"
left=$(ls -A)
[ -z "$left" ] || fail "compare and conform left in the current directory: $left"
cd "$WORK" || exit 1
finish
