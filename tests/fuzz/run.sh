#!/bin/sh
# Builds the fuzz preset's config_fuzz and fuzzes the config loader and --set parser for
# SECONDS (default 60), seeded with every TOML file under configs/ and tests/cli/. New inputs
# go to build/fuzz/corpus; a crash is written as build/fuzz/crash-* and fails the script.
#   tests/fuzz/run.sh        # 60 s, as CI runs it
#   tests/fuzz/run.sh 600    # 10 minutes
set -eu
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz --target config_fuzz
mkdir -p build/fuzz/corpus build/fuzz/seeds
cp configs/*.toml tests/cli/*.toml build/fuzz/seeds/
exec ./build/fuzz/tests/fuzz/config_fuzz build/fuzz/corpus build/fuzz/seeds -max_total_time="$seconds" \
  -max_len=65536 -timeout=10 -rss_limit_mb=2048 -artifact_prefix=build/fuzz/ -print_final_stats=1
