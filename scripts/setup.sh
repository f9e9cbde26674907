#!/usr/bin/env bash
# Installs the Debian 12 packages Marionette needs. Idempotent: installs only what is missing.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config clang libclang-rt-14-dev ccache clang-format
  # libraries
  libeigen3-dev libcli11-dev libfmt-dev nlohmann-json3-dev libassimp-dev
  # glTF: tinygltf's header (its implementation is compiled in src/marionette/gltf/gltf_tinygltf.cpp) and draco
  libtinygltf-dev libdraco-dev
  # skinning: Highway (SIMD with run-time dispatch) and oneTBB (threads)
  libhwy-dev libtbb-dev
  # motion-matching databases (.mmdb): FlatBuffers' headers and flatc, which generates the payload's code
  libflatbuffers-dev flatbuffers-compiler
  # L-BFGS(-B) for learning the pose prior (header-only, Eigen)
  liblbfgspp-dev
  # markerless capture: XNNPACK runs the pose estimator's networks (read from .tflite files with FlatBuffers);
  # FFmpeg's libraries decode video; opencv-doc has real test media (messi5.jpg, vtest.avi); npm fetches the
  # models (fetch_models.sh, below; Debian's npm where the machine has no node of its own)
  libxnnpack-dev libpthreadpool-dev libavformat-dev libavcodec-dev libavutil-dev libswscale-dev opencv-doc
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the window and rendering: GLFW, OpenGL through libepoxy, EGL, Dear ImGui (with its GLFW and OpenGL 3
  # backends), stb_image_write; Mesa's llvmpipe for machines without a GPU
  libglfw3-dev libepoxy-dev libegl-dev libgl-dev libimgui-dev libstb-dev libx11-dev
  libgl1-mesa-dri libegl-mesa0 libglx-mesa0
  # the app's tests: a virtual display, input events, screenshots; glxinfo and eglinfo to look at drivers
  xvfb xdotool imagemagick mesa-utils
)

missing=()
command -v npm >/dev/null || packages+=(npm)
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

"$(dirname "$0")/fetch_models.sh"
