#!/usr/bin/env bash
# Browser check of a study's `study.html` (called by .ci/run after the
# report check).
#
# Runs two small studies into a temporary folder and renders each page in
# headless Chromium with the steps of tools/browser-check.sh:
#   - a Latin-hypercube study: examples/studies/front-dampers.toml cut to 30
#     variants and 8 s on the class D road (Pareto front of 2 objectives, a
#     constraint, SRRC bars);
#   - the Sobol' study examples/studies/pitch-sobol.toml as committed
#     (three objectives, so three fronts of pairs, one of them maximised;
#     first-order and total indices with interval whiskers).
# Each page must hold the sections and charts its --require list names.
# Set CHECK_REPORT_KEEP=DIR to keep the screenshots and logs there.
set -euo pipefail
cd "$(dirname "$0")/.."

source tools/browser-check.sh
browser_check_setup

sections=setup,best,pareto,scatter,parallel,sensitivity,failed

echo "== trackride study: Latin hypercube, 30 variants"
sed -e 's/^samples = 200$/samples = 30/' -e 's/^duration_s = 60$/duration_s = 8/' \
  examples/studies/front-dampers.toml > "$work/lhs.toml"
grep -q '^samples = 30$' "$work/lhs.toml" || { echo "the example study changed: cannot cut it to 30 variants"; exit 1; }
"$trackride" study "$work/lhs.toml" --out "$work/lhs" > "$work/lhs.out"
check_page lhs "$work/lhs/study.html" \
  "$sections,plot-pareto-1-2,plot-scatter-c1-p1,plot-scatter-c3-p2,plot-parallel,plot-sensitivity-1"

echo "== trackride study: Sobol' (examples/studies/pitch-sobol.toml)"
"$trackride" study examples/studies/pitch-sobol.toml --out "$work/sobol" > "$work/sobol.out"
check_page sobol "$work/sobol/study.html" \
  "$sections,plot-pareto-1-2,plot-pareto-1-3,plot-pareto-2-3,plot-scatter-c4-p3,plot-parallel,plot-sensitivity-1,plot-sensitivity-4"

keep_artifacts
echo "study browser check: $passed passed, 0 failed"
