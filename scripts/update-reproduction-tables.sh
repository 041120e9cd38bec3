#!/usr/bin/env bash
# Splices the generated reproduction table of a profile into the report.
#
#   scripts/update-reproduction-tables.sh PROFILE [DOC]
#
# Replaces everything between the lines
#   <!-- numbers:PROFILE:begin -->
#   <!-- numbers:PROFILE:end -->
# of DOC (default docs/reproduction.md) with out/PROFILE/reproduction.md, as
# `granudrag report` (`make report PROFILE=...`) wrote it from the cache. The
# markers stay; nothing else in DOC changes. Exit 2 on a usage error, a
# missing table or missing markers (DOC is then left as it was).
set -euo pipefail

usage() {
  echo "usage: $0 PROFILE [DOC]   (PROFILE: full, quick or ci; DOC default docs/reproduction.md)" >&2
  exit 2
}

[[ $# -ge 1 && $# -le 2 ]] || usage
profile=$1
case "$profile" in full | quick | ci) ;; *) usage ;; esac

root=$(cd "$(dirname "$0")/.." && pwd)
doc=${2:-$root/docs/reproduction.md}
table=$root/out/$profile/reproduction.md
begin="<!-- numbers:$profile:begin -->"
end="<!-- numbers:$profile:end -->"

if [[ ! -f $table ]]; then
  echo "$0: $table is missing: run 'make report PROFILE=$profile' first" >&2
  exit 2
fi
if [[ $(grep -cxF -- "$begin" "$doc") -ne 1 || $(grep -cxF -- "$end" "$doc") -ne 1 ]]; then
  echo "$0: $doc needs exactly one line '$begin' and one line '$end'" >&2
  exit 2
fi
if [[ $(grep -nxF -- "$begin" "$doc" | cut -d: -f1) -gt $(grep -nxF -- "$end" "$doc" | cut -d: -f1) ]]; then
  echo "$0: in $doc '$end' comes before '$begin'" >&2
  exit 2
fi

tmp=$(mktemp "$doc.XXXXXX")
trap 'rm -f "$tmp"' EXIT
awk -v begin="$begin" -v end="$end" -v table="$table" '
  $0 == begin { print; print ""; while ((getline line < table) > 0) print line; print ""; skipping = 1; next }
  $0 == end   { skipping = 0 }
  !skipping   { print }
' "$doc" >"$tmp"
chmod --reference="$doc" "$tmp"
mv "$tmp" "$doc"
trap - EXIT
echo "$doc: numbers of profile $profile updated from $table"
