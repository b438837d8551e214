#!/usr/bin/env bash
# Regenerates the README gallery (scenes/gallery/*.png) with `prism compare`.
# Run after building: tools/make_gallery.sh  (a few minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/bin/prism
OUT=out/gallery
mkdir -p "$OUT" scenes/gallery
SPP=${SPP:-64}
RES=${RES:-180x120}

$P compare scenes/colorchecker-booth/texture.gltf --truth scenes/colorchecker-booth/materials.gltf \
  --illuminant D65,FL11,HP2 --channels truth,moment,sigmoid --spp "$SPP" --res "$RES" -o "$OUT/booth"
$P compare scenes/cornell-box/cornell-box.gltf --illuminant cornell_box_light,D65,FL11 \
  --channels truth,moment,sigmoid --spp "$SPP" --res 150x150 -o "$OUT/cornell"
$P compare scenes/rainbow/rainbow-srgb.gltf --illuminant D65,FL11,HP2 --channels moment,sigmoid \
  --reference moment --de-scale 2 --spp 16 --res 240x120 -o "$OUT/rainbow-srgb"
# No built-in wRGB moment cube: fit the ColorChecker-seeded one (cached).
[ -f "$OUT/cc-wrgb.cube" ] || $P fit --model moment --space wrgb \
  --constraints uplift/data/reflectances/colorchecker_n_ohta.csv --res 32 -o "$OUT/cc-wrgb.cube"
$P compare scenes/rainbow/rainbow-wrgb.gltf --space wrgb --illuminant D65,FL11,HP2 \
  --channels "$OUT/cc-wrgb.cube,sigmoid" --de-scale 2 --spp 16 --res 240x120 -o "$OUT/rainbow-wrgb"
$P compare tests/data/models/DamagedHelmet/DamagedHelmet.gltf --illuminant D65,FL11,HP2 \
  --channels moment,sigmoid --spp 16 --res 160x160 -o "$OUT/helmet"
for s in booth cornell rainbow-srgb rainbow-wrgb helmet; do cp "$OUT/$s/sheet.png" "scenes/gallery/$s.png"; done
echo "gallery: scenes/gallery/*.png"
