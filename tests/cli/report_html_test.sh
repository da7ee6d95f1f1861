#!/bin/sh
# Report.html of a finished run renders in a real browser with no script error, and
# every cell of its phase maps is clickable. Skipped (exit 0, saying so) without chromium.
set -eu
dir="$1"
test -s "$dir/report.html" || { echo "no report.html in $dir"; exit 1; }
if grep -qE 'src="http|href="http|<link|@import' "$dir/report.html"; then echo "report.html refers to the network"; exit 1; fi
browser=""
for b in chromium chromium-browser google-chrome; do command -v "$b" > /dev/null 2>&1 && { browser="$b"; break; }; done
if [ -z "$browser" ]; then echo "SKIPPED: no chromium installed (apt-get install chromium)"; exit 0; fi
# A profile folder of its own: a second chromium on the default profile (another test running at
# the same time) hands its URL to the first one and dumps nothing.
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
probe=$("$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --virtual-time-budget=3000 \
  --user-data-dir="$profile" --dump-dom "file://$(cd "$dir" && pwd)/report.html" 2> /dev/null | sed -n 's/.*<pre id="probe">\([^<]*\)<.*/\1/p')
echo "probe: $probe"
echo "$probe" | grep -q '"errors":\[\]' || { echo "script errors"; exit 1; }
cells=$(echo "$probe" | sed -n 's/.*"cells":\([0-9]*\).*/\1/p')
test "${cells:-0}" -eq 6 || { echo "expected 6 clickable cells, got ${cells:-none}"; exit 1; }
