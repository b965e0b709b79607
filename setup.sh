#!/usr/bin/env bash
# Installs what Gz needs on Debian 12 (run as root; installs only what is missing).
set -euo pipefail
packages=(g++ cmake make pkg-config libgtest-dev libbenchmark-dev libxsimd-dev xtl-dev libglm-dev
          libopenimageio-dev libassimp-dev libtbb-dev
          libpng-dev libjpeg-dev zlib1g-dev # Image::save's own PNG and JPEG encoders
          assimp-testmodels) # real-world models (broken ones too) for the mesh-import tests
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "setup.sh: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
