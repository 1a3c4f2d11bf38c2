#!/usr/bin/env bash
# make deps: install every system and Python dependency, idempotently.
#   - Debian packages (apt-get, needs root; skipped when already installed)
#   - project venv .venv with the PyPI packages (requirements.txt)
#   - ONNX Runtime C API header from Debian trixie's libonnxruntime-dev, unpacked with
#     dpkg -x into build/deps/ort (system apt state untouched), linked against the
#     libonnxruntime.so.1.x shipped in the PyPI onnxruntime wheel.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

APT_PKGS=(build-essential pkg-config libmujoco-dev libmujoco-samples liblcm-dev liblcm-bin liblcm-java
          libeigen3-dev libcmocka-dev valgrind gcc-arm-none-eabi libnewlib-arm-none-eabi
          qemu-system-arm iproute2 util-linux python3-venv clang-format-19 cppcheck
          clang-15 libclang-common-15-dev
          libegl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg default-jdk-headless libjchart2d-java
          xvfb xdotool)

missing=()
for p in "${APT_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[deps] apt-get install ${missing[*]}"
  SUDO=; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
else
  echo "[deps] Debian packages present"
fi

if [[ ! -x .venv/bin/python ]]; then
  echo "[deps] creating .venv"
  python3 -m venv .venv
fi
if ! .venv/bin/python -c "import numpy, lcm, onnx, onnxruntime, torch, matplotlib, tqdm, tensorboard, ruff, ray" 2>/dev/null; then
  echo "[deps] pip install -r requirements.txt (torch from PyPI is large)"
  .venv/bin/pip install -q --upgrade pip
  .venv/bin/pip install -q -r requirements.txt
else
  echo "[deps] Python packages present"
fi

# ONNX Runtime C API: header from trixie, library from the wheel.
ORT=build/deps/ort
if [[ ! -f $ORT/include/onnxruntime_c_api.h ]]; then
  echo "[deps] fetching onnxruntime_c_api.h from Debian trixie (libonnxruntime-dev)"
  tmp=$(mktemp -d)
  src=$(ls /etc/apt/sources.list.d/*.sources 2>/dev/null | head -1 || true)
  uri=$(awk '/^URIs:/{print $2; exit}' "$src" 2>/dev/null || true)
  key=$(awk '/^Signed-By:/{print $2; exit}' "$src" 2>/dev/null || true)
  [[ -n $uri ]] || uri=http://deb.debian.org/debian
  [[ -n $key ]] || key=/usr/share/keyrings/debian-archive-keyring.gpg
  echo "deb [signed-by=$key] $uri trixie main" > "$tmp/list"
  mkdir -p "$tmp/lists/partial" "$tmp/cache/archives/partial"
  opts=(-o Dir::Etc::SourceList="$tmp/list" -o Dir::Etc::SourceParts=/dev/null
        -o Dir::State::Lists="$tmp/lists" -o Dir::Cache="$tmp/cache" -o Debug::NoLocking=1)
  apt-get "${opts[@]}" update -q >/dev/null
  (cd "$tmp" && apt-get "${opts[@]}" download libonnxruntime-dev >/dev/null)
  mkdir -p "$ORT/x"
  dpkg -x "$tmp"/libonnxruntime-dev_*.deb "$ORT/x"
  mkdir -p "$ORT/include"
  cp "$ORT"/x/usr/include/onnxruntime/*.h "$ORT/include/"
  rm -rf "$tmp" "$ORT/x"
fi
lib=$(ls .venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.1.* 2>/dev/null | head -1 || true)
if [[ -n $lib ]]; then
  mkdir -p "$ORT/lib"
  ln -sf "$ROOT/$lib" "$ORT/lib/libonnxruntime.so.1"
  ln -sf "$ROOT/$lib" "$ORT/lib/libonnxruntime.so"
fi
echo "[deps] ok"
