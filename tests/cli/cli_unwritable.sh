#!/usr/bin/env bash
# Output paths that cannot be written: exit 2, a message naming the path, no file and no
# temporary left, and the previous file (where there is one) intact. Also a write that fails
# part-way (the file size limit, as a full disk or a quota would).
source "$(dirname "$0")/cli_lib.sh"
touch afile
mkdir -p adir.png adir.exr
long=$(printf 'n%.0s' {1..300})

for ext in png exr; do
  for o in "nodir/x.$ext" "afile/x.$ext" "adir.$ext" "/proc/x.$ext" "$long.$ext" "/x.$ext/"; do
    expect 2 "$LIGHTLAB" render ambient -o "$o" --size 32x32
    expect_err "error: .*${o:0:40}" "render -o $o"
  done
  expect_no_file "adir.$ext"/* "$long.$ext"
done
[ -d adir.png ] || fail "adir.png (a directory) was replaced"
# A PNG's message says why: the folder is missing, or is a file.
expect 2 "$LIGHTLAB" render ambient -o nodir/x.png --size 32x32
expect_err 'nodir/x\.png: cannot open for writing \(the folder nodir does not exist\)'
expect 2 "$LIGHTLAB" render ambient -o afile/x.png --size 32x32
expect_err 'afile/x\.png: cannot open for writing \(afile is not a folder\)'
if [ "$(id -u)" != 0 ]; then  # root writes anywhere: a read-only directory only binds others
  mkdir -p ro && chmod 555 ro
  expect 2 "$LIGHTLAB" render ambient -o ro/x.png --size 32x32
  expect_err 'ro/x\.png'
  chmod 755 ro
fi

# A write that fails part-way: a 8 KiB file size limit. With SIGXFSZ ignored the write
# returns EFBIG; with its default action the kernel would kill the process, which lightlab
# must not let happen to a file it writes (it should ignore SIGXFSZ and report the error).
expect 0 "$LIGHTLAB" render ambient -o prev.exr --size 32x32
before=$(sha256sum prev.exr)
expect 2 bash -c "trap '' XFSZ; ulimit -f 8; exec \"\$0\" render ambient -o prev.exr --size 512x512" \
  "$LIGHTLAB"
expect_err 'prev\.exr: write failed'
[ "$(sha256sum prev.exr)" = "$before" ] || fail "prev.exr changed after a failed write"
no_temporaries .
expect 2 bash -c "ulimit -f 8; exec \"\$0\" render ambient -o prev.exr --size 512x512" "$LIGHTLAB"
expect_err 'prev\.exr' "SIGXFSZ at its default action"
[ "$(sha256sum prev.exr)" = "$before" ] || fail "prev.exr changed after a failed write"
rm -f .prev.tmp*  # what a killed run leaves; cleaned so the gallery checks below start clean

# The gallery's directory, and its index.html
expect 2 "$LIGHTLAB" gallery --out /proc/gallery --size 16x16
expect_err '/proc/gallery'
expect 2 "$LIGHTLAB" gallery --out afile --size 16x16
expect_err 'afile'
mkdir -p g/index.html
expect 2 "$LIGHTLAB" gallery --out g --size 16x16 --only ambient
expect_err 'g/index\.html'
[ -d g/index.html ] || fail "g/index.html (a directory) was replaced"
no_temporaries g

# trace -o
expect 2 "$LIGHTLAB" trace ambient -o nodir/x.c
expect_err 'nodir/x\.c'
expect 2 "$LIGHTLAB" trace ambient -o adir.png
expect_err 'adir\.png'
no_temporaries .
finish
