#!/usr/bin/env bash
# format_check: every C++ file of the repository is formatted as .clang-format says
# (Debian 12's clang-format 14; another version may format differently, and says so).
# Fix with `make format`.
set -u
cd "$(dirname "$0")/.." || exit 2
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (make deps)"; exit 1; }
version=$(clang-format --version)
if [ -d .git ] || git rev-parse --git-dir >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cpp')
else
    mapfile -t files < <(find CMakeLists.txt runtime instruments adapters layouts models tests \
                             -name '*.h' -o -name '*.cpp' 2>/dev/null)
fi
bad=0
for f in "${files[@]}"; do
    [ -f "$f" ] || continue
    if ! out=$(clang-format --dry-run -Werror "$f" 2>&1); then
        echo "$out" | head -n 4
        bad=$((bad + 1))
    fi
done
if [ "$bad" -gt 0 ]; then
    echo "format_check: $bad of ${#files[@]} files are not formatted ($version); run 'make format'"
    exit 1
fi
echo "format_check: ${#files[@]} files formatted ($version)"
