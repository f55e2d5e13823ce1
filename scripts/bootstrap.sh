#!/usr/bin/env bash
# Installs the Debian 12 packages planecast needs, only those missing. Idempotent.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libdcmtk-dev dcmtk libopenjp2-7-dev     # DICOM (libs/dicom), dcm2pnm peer
  libinsighttoolkit5-dev                  # ITK 5.2 (libs/volume)
  libopenimageio-dev                      # OpenImageIO 2.4 (libs/imageio)
  googletest libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  dicom3tools dcm2niix                    # dciodvfy and the dcm2niix peer, used by tests
  time                                    # /usr/bin/time for peak-memory figures
  clang-format                            # formatting check (hygiene test)
  clang libclang-rt-14-dev                # libFuzzer targets (scripts/fuzz.sh)
  gcovr                                   # per-library line coverage (scripts/coverage.sh)
  gnuplot-nox                             # plots of planecast-bench (libs/bench)
  chromium poppler-utils                  # planecast-report: headless PDF/screenshot, pdftoppm/pdftotext
  slurm-wlm munge                         # planecast-cohort --engine slurm; its test runs a loopback cluster
  pybind11-dev python3-dev python3-numpy  # the planecast Python module (python/, docs/python.md)
  python3-pytest python3-nibabel          # its pytest suite and nibabel interop
  python3-matplotlib python3-pil          # docs/python.md example session; PNG reading in tests
  libcurl4-openssl-dev                    # DICOMweb client (libs/net)
  orthanc orthanc-dicomweb                # the real archive libs/net's tests run on 127.0.0.1
  openssl bc                              # self-signed certificates (TLS test), scripts/bench_net.sh
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "bootstrap: all ${#packages[@]} packages present"
  exit 0
fi

echo "bootstrap: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
