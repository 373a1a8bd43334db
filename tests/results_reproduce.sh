#!/bin/bash
# Every committed results/<campaign>/tables/ is what `jamfarm export` makes
# of the catalog beside it: the numbers the docs quote are reproducible from
# what is committed. Usage: results_reproduce.sh JAMFARM RESULTS_DIR
set -euo pipefail
jamfarm=$1
results=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
checked=0
for tables in "$results"/*/tables; do
  [ -d "$tables" ] || continue
  dir=$(dirname "$tables")
  name=$(basename "$dir")
  "$jamfarm" export --db "$dir/catalog.db" --out "$work/$name" > /dev/null
  for f in "$tables"/*; do
    if ! diff -q "$f" "$work/$name/$(basename "$f")" > /dev/null; then
      echo "results/$name/tables/$(basename "$f") differs from what jamfarm export makes of results/$name/catalog.db:" >&2
      diff "$f" "$work/$name/$(basename "$f")" | head -20 >&2
      exit 1
    fi
  done
  checked=$((checked + 1))
  echo "results/$name: $(ls "$tables" | wc -l) tables reproduced"
done
[ "$checked" -gt 0 ] || { echo "no results/*/tables to check" >&2; exit 1; }
