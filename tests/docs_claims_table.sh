#!/usr/bin/env bash
# docs/thesis-claims.md shows the claims table as `oilc claims --format markdown` prints it: the
# table's rows (lines starting with '|') must be the command's, byte for byte.
# Usage: docs_claims_table.sh OILC_BINARY DOCS_FILE
set -euo pipefail
oilc=$1
doc=$2
if ! diff <(grep '^|' "$doc") <("$oilc" claims --format markdown | grep '^|'); then
  echo "the claims table of $doc differs from \`oilc claims --format markdown\` (lines < doc, > command)"
  exit 1
fi
echo "claims table of $doc is the command's output"
