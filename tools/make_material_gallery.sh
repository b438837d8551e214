#!/usr/bin/env bash
# Renders the issue-13 material gallery (scenes/materials/*.gltf, written by
# scenes/make_material_scenes.py) under D65 and under FL11 (white-balanced
# to the output white, so the spectral difference is the material's, not
# the lamp's colour) into scenes/gallery/<scene>-d65.png / -fl11.png.
# Run after building: tools/make_material_gallery.sh  (~45 min on 2 shared
# cores; SCALE=0.5 halves the samples, ONLY=scene renders one scene)
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/bin/prism
OUT=out/material-gallery
mkdir -p "$OUT" scenes/gallery
SCALE=${SCALE:-1}

# scene | spp | extra options. What each scene needs to render as intended
# (depth, environment, exposure) is in the scene itself (asset extras
# "prism:render", docs/scene-settings.md); here only the gallery's size and
# sample count.
while IFS='|' read -r scene spp opts; do
  [ -n "$scene" ] || continue
  if [ -n "${ONLY:-}" ] && [ "$ONLY" != "$scene" ]; then continue; fi
  n=$(awk -v s="$spp" -v k="$SCALE" 'BEGIN { printf "%d", s * k }')
  for il in D65 FL11; do
    wb=""
    [ "$il" = D65 ] || wb=--white-balance
    lc=$(echo "$il" | tr 'A-Z' 'a-z')
    # shellcheck disable=SC2086
    $P render "scenes/materials/$scene.gltf" -o "$OUT/$scene-$lc.exr" -i "$il" $wb --spp "$n" --threads 2 $opts
    cp "$OUT/$scene-$lc.png" "scenes/gallery/$scene-$lc.png"
  done
done <<'SCENES'
soap-bubble|1024|--res 320x180
car-paint|256|--res 320x180
velvet|256|--res 320x180
liquid-glass|512|--res 320x180
prism-spectrum|6144|--res 240x135
SCENES
echo "material gallery: scenes/gallery/{soap-bubble,car-paint,velvet,liquid-glass,prism-spectrum}-{d65,fl11}.png"
