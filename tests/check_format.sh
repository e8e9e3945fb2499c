#!/usr/bin/env bash
# Every C++ source of the project is formatted as .clang-format says (clang-format 14).
#   tests/check_format.sh SOURCE_DIR     lists the files that are not, exits 1 if any
set -euo pipefail
cd "$1"
bad=0
while IFS= read -r -d '' f; do
    if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
        echo "not formatted: $f (clang-format -i $f)"
        bad=1
    fi
done < <(find app core sim widgets tests -name '*.cpp' -print0 -o -name '*.h' -print0)
exit $bad
