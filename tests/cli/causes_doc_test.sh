#!/bin/sh
# docs/compare.md holds the table `selfright explain --causes` prints (from the code's vocabulary):
# the lines from its "| cause | when |" header to the next blank line must equal the output.
set -eu
sr="$1"
doc="$2"
sed -n '/^| cause | when |$/,/^$/p' "$doc" | sed '/^$/d' > "${TMPDIR:-/tmp}/causes_doc.$$"
"$sr" explain --causes | diff -u "${TMPDIR:-/tmp}/causes_doc.$$" -
rm -f "${TMPDIR:-/tmp}/causes_doc.$$"
