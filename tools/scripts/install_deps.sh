#!/usr/bin/env bash
# Installs the Debian 12 packages pagc needs, only those missing. Run as root.
#   install_deps.sh          build + run (the main job)
#   install_deps.sh --test   also what the test suite needs (validation layer, fuzzing toolchain,
#                            headless Chromium for the `pagc view` page test)
set -euo pipefail
pkgs=(cmake g++ make pkg-config mesa-vulkan-drivers libvulkan-dev libvulkan-volk-dev glslang-tools
      spirv-tools vulkan-tools vulkan-validationlayers libeigen3-dev libopencv-dev nlohmann-json3-dev
      libcli11-dev libgtest-dev)
if [[ "${1:-}" == "--test" ]]; then
  # python3-torch + OpenBLAS: the converter round-trip test runs the Python converter/reference;
  # python3-pil (with numpy): test_calibrate_fusion_tool runs tools/results/calibrate_fusion.py.
  # chromium: test_view_page opens the `pagc view` page headless (SwiftShader WebGL).
  # clang-14: the ASan build and the fuzzers; lld-14 and ninja-build: the ASan build (tools/scripts/test.sh).
  pkgs+=(libbenchmark-dev clang-14 lld-14 libfuzzer-14-dev libclang-rt-14-dev ninja-build python3-torch libopenblas0-pthread python3-pil chromium)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm: the build fetches three.js for `pagc view` from the npm registry. Checked as a command,
# since a NodeSource nodejs (which bundles npm) conflicts with Debian's npm package.
command -v npm >/dev/null 2>&1 || missing+=(npm)
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
