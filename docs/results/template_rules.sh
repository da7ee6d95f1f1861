#!/bin/sh
# Prints the numbers of docs/results.md, section 8, from a finished run of
# configs/template_rules.toml (needs jq). Usage, from the repository root:
#   selfright run configs/template_rules.toml --out results/template_rules   # ~5 min on 2 cores
#   sh docs/results/template_rules.sh [results/template_rules]
set -eu
dir="${1:-results/template_rules}"
a="$dir/agreement.json"
[ -f "$a" ] || { echo "template_rules.sh: $a not found (run the config first)" >&2; exit 2; }

echo "== Successes of 40 per map (setting: template rule; a = template, b = anchor)"
jq -r '.maps[] | select(.a.engine == "template") | select(.phase == 0.25 or .phase == 0.5)
       | "phase \(.phase)  rule \(.setting | sub("template.pivot_impulse_rule=";""))  \(.pairing)  vs \(.b.engine): template \(.a_successes), \(.b.engine) \(.b_successes)"' "$a" | sort

# On a certain cell both anchors (and their variants) give one outcome, so agreement on the certain
# cells is the same against either anchor; it is printed against Bullet's maps.
echo "== Agreement on the certain cells, all phases summed (report.md, Settings against the anchors)"
jq -r '.settings_against_anchors[] | select(.anchor == "bullet")
       | "\(.setting)  \(.pairing): \(.certain_agree) of \(.certain_cells) certain cells"' "$a"

echo "== Per phase: cells of the template agreeing with the anchors / certain cells"
jq -r '.maps[] | select(.a.engine == "template" and .b.engine == "bullet")
       | "phase \(.phase)  \(.pairing)  rule \(.setting | sub("template.pivot_impulse_rule=";"")): \(.certain.agree)/\(.certain.cells)"' "$a" | sort
