#!/usr/bin/env bash
# Tools some tests use beyond Python, installed with apt when run as root where apt exists:
# Chromium, for the screenshot of the study report (tests/workflow/test_pipeline.py), and
# Debian's slurm-wlm and munge, for the sweep through a one-node SLURM
# (tests/workflow/test_slurm.py, scripts/slurm_one_node.sh). Otherwise, or if an install fails
# or takes too long, it says so and exits 0: the tests that need the tool skip with their
# reason. Each install is bounded by TEST_TOOLS_TIMEOUT seconds (default 600).
set -u
limit="${TEST_TOOLS_TIMEOUT:-600}"
here="$(cd "$(dirname "$0")" && pwd)"

if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "install_test_tools: not root or no apt-get; nothing installed (those tests will skip)"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive

if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; then
  echo "install_test_tools: chromium already installed"
else
  start=$(date +%s)
  if timeout "$limit" apt-get update -qq >/dev/null 2>&1 &&
    timeout "$limit" apt-get install -y -qq --no-install-recommends chromium >/dev/null 2>&1; then
    echo "install_test_tools: chromium installed in $(($(date +%s) - start)) s"
  else
    echo "install_test_tools: chromium could not be installed (its test will skip)"
  fi
fi

SLURM_ONE_NODE_TIMEOUT="$limit" bash "$here/slurm_one_node.sh" install ||
  echo "install_test_tools: SLURM could not be installed (its test will skip)"
exit 0
