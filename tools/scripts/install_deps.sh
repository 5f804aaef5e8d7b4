#!/usr/bin/env bash
# Installs the Debian 12 packages pagc needs, only those missing. Run as root.
#   install_deps.sh          build + run (the main job)
#   install_deps.sh --test   also what the test suite needs (validation layer, fuzzing toolchain)
set -euo pipefail
pkgs=(cmake g++ make pkg-config mesa-vulkan-drivers libvulkan-dev libvulkan-volk-dev glslang-tools
      spirv-tools vulkan-tools vulkan-validationlayers libeigen3-dev libopencv-dev nlohmann-json3-dev
      libcli11-dev libgtest-dev)
if [[ "${1:-}" == "--test" ]]; then
  # python3-torch + OpenBLAS: the converter round-trip test runs the Python converter/reference.
  pkgs+=(libbenchmark-dev clang-14 libfuzzer-14-dev libclang-rt-14-dev python3-torch libopenblas0-pthread)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
