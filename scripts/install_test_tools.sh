#!/usr/bin/env bash
# Tools some tests use beyond Python: Chromium, for the screenshot of the study report
# (tests/workflow/test_pipeline.py). Installed with apt when run as root where apt exists;
# otherwise, or if the install fails or takes too long, it says so and exits 0: the tests that
# need the tool skip with their reason. Bounded by TEST_TOOLS_TIMEOUT seconds (default 600).
set -u
limit="${TEST_TOOLS_TIMEOUT:-600}"

if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; then
  echo "install_test_tools: chromium already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "install_test_tools: not root or no apt-get; chromium not installed (its test will skip)"
  exit 0
fi
start=$(date +%s)
export DEBIAN_FRONTEND=noninteractive
if timeout "$limit" apt-get update -qq >/dev/null 2>&1 &&
  timeout "$limit" apt-get install -y -qq --no-install-recommends chromium >/dev/null 2>&1; then
  echo "install_test_tools: chromium installed in $(($(date +%s) - start)) s"
else
  echo "install_test_tools: chromium could not be installed (its test will skip)"
fi
exit 0
