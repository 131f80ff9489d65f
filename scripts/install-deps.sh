#!/usr/bin/env bash
# Installs the Debian 12 packages spa-validate builds and runs with, and only those that are
# missing. Idempotent; prints nothing when everything is already there.
set -euo pipefail

packages=(
  build-essential            # g++ with GCC's OpenMP (libgomp), make
  cmake
  libeigen3-dev              # sparse pressure-correction solvers (gas phase)
  libopencv-dev              # bubble contours (analysis)
  libboost-program-options-dev  # command line and scenario files
  libgtest-dev               # unit, regression and validation tests
  libbenchmark-dev           # micro-benchmarks in `bench`
  gnuplot-nox                # plots in the report
  nlohmann-json3-dev         # the run record (meta.json, study.json)
  slurm-wlm slurmctld slurmd slurm-client munge  # the Slurm test's private cluster (scripts/slurm-local.sh)
  chromium                   # the report test renders the page headless (tests/reports/test_report_in_browser.sh)
  libvtk9-dev                # other solvers' voidage files: VTK XML, unstructured (SPA_WITH_VTK, analysis/vtk_foreign.hpp)
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    exec sudo "$0" "$@"
  fi
  echo "install-deps.sh: missing packages (${missing[*]}); run this script as root." >&2
  exit 1
fi

echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
