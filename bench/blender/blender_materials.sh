#!/bin/sh
# Peers prism (D65) against Blender Cycles (uniform white world) on the
# material scenes of issue 13 and prints one line per scene: mean, p95, max
# CIEDE2000 over 4x4-pixel block means (`prism diff`). Not a CI test.
#
#   bench/blender/blender_materials.sh [OUT_DIR] [SPP] [RES]
#   (defaults /tmp/prism-materials-peer, 256, 320x180; PRISM=build/bin/prism,
#    BLENDER=blender, ONLY="name ..." to run only those rows, THREADS=2 for
#    each renderer)
#
# Every render writes OUT_DIR/<scene>-cycles.{exr,png} and
# OUT_DIR/<scene>-prism.{exr,png}; both renderers get the same look-at
# camera, `depth` bounces of every kind and no clamping
# (bench/blender/blender_materials.py). Both run under nice.
set -eu
cd "$(dirname "$0")/../.."
out=${1:-/tmp/prism-materials-peer}
spp=${2:-256}
res=${3:-320x180}
prism=${PRISM:-build/bin/prism}
blender=${BLENDER:-blender}
depth=16
threads=${THREADS:-2}
mkdir -p "$out"

# name | glTF | from | at | yfov | extra keys for blender_materials.py [| prism render options]
scenes="\
blender-glass|scenes/materials/blender-glass/blender-glass.gltf|0,1.3,3.8|0,0.45,0|0.55|
blender-glass-solid|scenes/materials/blender-glass/blender-glass.gltf|0,1.3,3.8|0,0.45,0|0.55||--closed-transmission solid
blender-glass-solid-microfacet-vndf|scenes/materials/blender-glass/blender-glass.gltf|0,1.3,3.8|0,0.45,0|0.55|opaque=microfacet coat=spec diffuse_weight=vndf|--closed-transmission solid
blender-glass-volume|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|
blender-glass-volume-lambert|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|opaque=spec
blender-glass-volume-spec|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|opaque=spec coat=spec
blender-glass-volume-mggx|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|distribution=MULTI_GGX
blender-glass-volume-microfacet|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|opaque=microfacet coat=spec
blender-glass-volume-microfacet-vndf|scenes/materials/blender-glass/blender-glass-volume.gltf|0,1.3,3.8|0,0.45,0|0.55|opaque=microfacet coat=spec diffuse_weight=vndf
liquid-column|scenes/materials/liquid-column.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec
liquid-column-lambert|scenes/materials/liquid-column.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=spec
liquid-column-microfacet|scenes/materials/liquid-column.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet
liquid-column-microfacet-vndf|scenes/materials/liquid-column.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet diffuse_weight=vndf
liquid-glass-lambert|scenes/materials/liquid-glass.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=spec
liquid-glass|scenes/materials/liquid-glass.gltf|0.0,0.8,1.6|0,0.3,0|0.6|
liquid-glass-spec-volume|scenes/materials/liquid-glass.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec
liquid-glass-microfacet|scenes/materials/liquid-glass.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet
liquid-glass-microfacet-vndf|scenes/materials/liquid-glass.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet diffuse_weight=vndf
liquid-glass-gap-lambert|scenes/materials/liquid-glass-gap.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=spec
liquid-glass-gap-microfacet-vndf|scenes/materials/liquid-glass-gap.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet diffuse_weight=vndf
liquid-glass-grey-microfacet-vndf|scenes/materials/liquid-glass-grey.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet diffuse_weight=vndf
liquid-glass-gap-grey-microfacet-vndf|scenes/materials/liquid-glass-gap-grey.gltf|0.0,0.8,1.6|0,0.3,0|0.6|volume=spec opaque=microfacet diffuse_weight=vndf
car-paint|scenes/materials/car-paint.gltf|0,0.6,2.2|0,0.35,0|0.6|
car-paint-lambert|scenes/materials/car-paint.gltf|0,0.6,2.2|0,0.35,0|0.6|opaque=spec
car-paint-spec|scenes/materials/car-paint.gltf|0,0.6,2.2|0,0.35,0|0.6|opaque=spec coat=spec
car-paint-microfacet|scenes/materials/car-paint.gltf|0,0.6,2.2|0,0.35,0|0.6|opaque=microfacet coat=spec
car-paint-microfacet-vndf|scenes/materials/car-paint.gltf|0,0.6,2.2|0,0.35,0|0.6|opaque=microfacet coat=spec diffuse_weight=vndf
velvet|scenes/materials/velvet.gltf|0,0.7,2.0|0,0.2,0|0.6|
velvet-no-velvet|scenes/materials/velvet.gltf|0,0.7,2.0|0,0.2,0|0.6|sheen=off
velvet-lambert|scenes/materials/velvet.gltf|0,0.7,2.0|0,0.2,0|0.6|opaque=spec
velvet-microfacet|scenes/materials/velvet.gltf|0,0.7,2.0|0,0.2,0|0.6|opaque=microfacet
velvet-microfacet-vndf|scenes/materials/velvet.gltf|0,0.7,2.0|0,0.2,0|0.6|opaque=microfacet diffuse_weight=vndf
"

printf '| scene | Cycles keys | mean ΔE00 | p95 | max | Cycles s | prism s |\n| --- | --- | --- | --- | --- | --- | --- |\n'
echo "$scenes" | while IFS='|' read -r name gltf from at yfov keys popts; do
  [ -n "$name" ] || continue
  if [ -n "${ONLY:-}" ]; then case " $ONLY " in *" $name "*) ;; *) continue ;; esac; fi
  t0=$(date +%s.%N)
  # shellcheck disable=SC2086
  nice "$blender" -b --factory-startup -noaudio -P bench/blender/blender_materials.py -- "$gltf" \
    "$out/$name-cycles.exr" res="$res" spp="$spp" depth="$depth" from="$from" at="$at" yfov="$yfov" threads="$threads" \
    $keys > "$out/$name-cycles.log" 2>&1
  t1=$(date +%s.%N)
  prism_exr="$out/$(echo "$gltf$popts" | tr '/ ' '__')-prism.exr"
  if [ ! -f "$prism_exr" ]; then  # one prism render per glTF and options (the Cycles variants share it)
    # shellcheck disable=SC2086
    nice "$prism" render "$gltf" -o "$prism_exr" --look-from "$from" --look-at "$at" --yfov "$yfov" \
      --res "$res" --spp "$spp" --max-depth "$depth" --threads "$threads" --exposure-fixed $popts > "$out/$name-prism.log" 2>&1
  fi
  t2=$(date +%s.%N)
  d=$("$prism" diff "$prism_exr" "$out/$name-cycles.exr")
  mean=$(echo "$d" | sed -n 's/.*mean \([0-9.]*\).*/\1/p')
  p95=$(echo "$d" | sed -n 's/.*p95 \([0-9.]*\).*/\1/p')
  max=$(echo "$d" | sed -n 's/.*max \([0-9.]*\).*/\1/p')
  printf '| %s | %s | %s | %s | %s | %.0f | %.0f |\n' "$name" "${keys:--}${popts:+ (prism $popts)}" "$mean" "$p95" "$max" \
    "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)"
done
