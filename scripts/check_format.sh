#!/usr/bin/env bash
# clang-format (the repo's .clang-format) over the project's own C++ sources:
# Core, Filters, Plugin, Testing, Benchmarks and Examples; not Data/ or the build tree.
#   bash scripts/check_format.sh         dry run: lists unformatted files, fails if any
#   bash scripts/check_format.sh --fix   formats them in place
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v clang-format >/dev/null; then
  echo "check_format: clang-format not found (bash scripts/setup.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(find Core Filters Plugin Testing Benchmarks Examples -type f \
  \( -name '*.h' -o -name '*.hpp' -o -name '*.hxx' -o -name '*.c' -o -name '*.cc' \
     -o -name '*.cpp' -o -name '*.cxx' -o -name '*.txx' \) | sort)

if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi

unformatted=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if [ ${#unformatted[@]} -gt 0 ]; then
  printf 'check_format: not formatted: %s\n' "${unformatted[@]}" >&2
  echo "check_format: ${#unformatted[@]} of ${#files[@]} files; see one with" \
    "'clang-format --dry-run FILE', fix all with 'bash scripts/check_format.sh --fix'" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
