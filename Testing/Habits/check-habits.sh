#!/usr/bin/env bash
# The project's habits on its own sources: `format` checks every C++ file against .clang-format,
# `tidy` runs .clang-tidy on the non-test sources (compile_commands.json of BUILD_DIR). Exits 1
# on any finding, naming it; 125 (skipped) when the tool is missing.
set -uo pipefail
mode=$1 source_dir=$2 build_dir=${3:-}
cd "$source_dir"
case "$mode" in
  format)
    command -v clang-format >/dev/null || { echo "SKIPPED: no clang-format (scripts/setup.sh installs it)"; exit 125; }
    files=$(find Rendering Reference Filters Plugins Examples Testing -name '*.cxx' -o -name '*.h' | sort)
    bad=0
    for f in $files; do
      if ! clang-format --dry-run --Werror "$f" 2>/dev/null; then
        echo "not formatted: $f (clang-format -i $f)"
        bad=1
      fi
    done
    echo "$(echo "$files" | wc -w) files checked"
    exit $bad ;;
  tidy)
    command -v clang-tidy >/dev/null || { echo "SKIPPED: no clang-tidy (scripts/setup.sh installs it)"; exit 125; }
    [ -f "$build_dir/compile_commands.json" ] || { echo "no $build_dir/compile_commands.json"; exit 1; }
    # The plugin's sources only where this build compiles them: without ParaView there are no
    # flags (nor headers) to check them with.
    built=$(/usr/bin/python3 -c 'import json, sys
print("\n".join(sorted({e["file"] for e in json.load(open(sys.argv[1]))})))' "$build_dir/compile_commands.json")
    files=$( (find Rendering Reference Filters Examples -name '*.cxx'
      find Plugins -name '*.cxx' | while read -r f; do grep -qxF "$PWD/$f" <<< "$built" && echo "$f"; done) | sort)
    findings=$(echo "$files" | xargs -P "$(nproc)" -n 1 clang-tidy -p "$build_dir" --quiet 2>/dev/null | grep -E "(warning|error):" | sort -u)
    echo "$(echo "$files" | wc -w) files checked"
    if [ -n "$findings" ]; then
      echo "$findings"
      exit 1
    fi
    exit 0 ;;
esac
echo "usage: check-habits.sh format|tidy SOURCE_DIR [BUILD_DIR]"
exit 2
