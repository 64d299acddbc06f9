#!/usr/bin/env bash
# docs/thesis-claims.md shows the claims table as `oilc claims --format markdown` prints it: the
# table (the block of '|' lines from its header '| claim | thesis ...') must be the command's, byte
# for byte. Other tables of the page are not compared.
# Usage: docs_claims_table.sh OILC_BINARY DOCS_FILE
set -euo pipefail
oilc=$1
doc=$2
table() { awk '/^\| claim \| thesis /{on=1} on && !/^\|/{exit} on' "$@"; }
rows=$(table "$doc" | wc -l)
[ "$rows" -ge 3 ] || { echo "no claims table in $doc"; exit 1; }
if ! diff <(table "$doc") <("$oilc" claims --format markdown | table); then
  echo "the claims table of $doc differs from \`oilc claims --format markdown\` (lines < doc, > command)"
  exit 1
fi
echo "claims table of $doc is the command's output"
