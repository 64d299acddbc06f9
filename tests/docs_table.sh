#!/usr/bin/env bash
# A table in the docs that a command prints must be the command's, byte for byte: the block of
# '|' lines from the header line that starts with HEADER, in DOCS_FILE and in the output of
# `oilc ARGS...`. Other tables of the page are not compared.
# Usage: docs_table.sh OILC_BINARY DOCS_FILE HEADER ARGS...
# (docs/thesis-claims.md: `oilc claims --format markdown`; docs/configuration.md: `oilc keys --markdown`)
set -euo pipefail
oilc=$1 doc=$2 header=$3
shift 3
table() { awk -v h="$header" 'index($0, h) == 1 {on=1} on && !/^\|/{exit} on' "$@"; }
rows=$(table "$doc" | wc -l)
[ "$rows" -ge 3 ] || { echo "no table starting '$header' in $doc"; exit 1; }
if ! diff <(table "$doc") <("$oilc" "$@" | table); then
  echo "the table '$header' of $doc differs from \`oilc $*\` (lines < doc, > command)"
  exit 1
fi
echo "the table '$header' of $doc is the output of \`oilc $*\`"
