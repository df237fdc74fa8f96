#!/usr/bin/env bash
# LIGGGHTS 3.8 (Debian's liggghts package), the established DEM code this engine is checked
# against: `snakemake --cores 2 crosscheck` (attrition crosscheck-liggghts) and
# tests/dem/test_liggghts.py. Installed with apt as root where apt exists (without the
# recommended packages, which would bring ParaView); otherwise, or if the install fails or takes
# too long, it says so and exits 0: the test skips with its reason, the cross-check stops saying
# liggghts is missing. Bounded by LIGGGHTS_INSTALL_TIMEOUT seconds (default 600).
# With --run it then runs the cross-check (snakemake crosscheck) from the project root.
set -u
limit="${LIGGGHTS_INSTALL_TIMEOUT:-600}"

install() {
  if command -v liggghts >/dev/null 2>&1; then
    echo "install_liggghts: liggghts already installed ($(command -v liggghts))"
    return 0
  fi
  if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "install_liggghts: not root or no apt-get; liggghts not installed (its test will skip)"
    return 1
  fi
  start=$(date +%s)
  export DEBIAN_FRONTEND=noninteractive
  if timeout "$limit" apt-get update -qq >/dev/null 2>&1 &&
    timeout "$limit" apt-get install -y -qq --no-install-recommends liggghts >/dev/null 2>&1; then
    echo "install_liggghts: liggghts installed in $(($(date +%s) - start)) s"
    return 0
  fi
  echo "install_liggghts: liggghts could not be installed (its test will skip)"
  return 1
}

if install && [ "${1:-}" = "--run" ]; then
  cd "$(dirname "$0")/.." && exec snakemake --cores 2 crosscheck
fi
exit 0
