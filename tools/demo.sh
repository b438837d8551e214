#!/usr/bin/env bash
# The main job on the built-in defaults (run by `tools/setup.sh demo`):
# the shipped default scene (RGB textures: a colour chart and a gradient)
# rendered with the default moment cube under D65 and under FL11.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
for il in D65 FL11; do
  build/bin/prism render scenes/default/default.gltf --illuminant "$il" --spp 64 --res 640x360 \
    --white-balance -o "out/default-$il.exr"
done
echo "Images: out/default-D65.exr, out/default-FL11.exr and their .png previews"
