#!/usr/bin/env bash
# Browser check of `trackride report` (called by .ci/run).
#
# Writes the report on the defaults (with the SYNTHETIC example measurement
# set, for section 11) into a temporary folder and renders it in headless
# Chromium with the steps of tools/browser-check.sh (static checks, layout
# probe, full-page screenshot, verification of every plot's pixels and of the
# browser's log). Set CHECK_REPORT_KEEP=DIR to keep the screenshot and logs.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/browser-check.sh
browser_check_setup

echo "== trackride report"
start=$(date +%s%N)
# With the SYNTHETIC example set, so the "Experiment vs simulation" section is checked too.
"$trackride" report --measured examples/measured-bmp2-synthetic --out "$work/report"
end=$(date +%s%N)
echo "report written in $(( (end - start) / 1000000 )) ms"

check_page report "$work/report/report.html"
keep_artifacts
echo "report browser check: $passed passed, 0 failed"
