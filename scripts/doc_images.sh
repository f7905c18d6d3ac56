#!/usr/bin/env bash
# Regenerates the images in docs/img/ from the scenes (PNG previews of the EXRs, made with
# OpenImageIO's oiiotool):  scripts/doc_images.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
texsim="$build/sim/texsim"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs/img
for s in plane_checker plane_mips plane_contour plane_chain two_ellipsoids cylinder heightnet; do
  "$texsim" render "scenes/$s.json" -o "$tmp/$s.exr" --quiet > /dev/null
  oiiotool "$tmp/$s.exr" --ch R,G,B -d uint8 -o "docs/img/$s.png"
done
# λ over the frame of plane_checker: viridis over −1 … 15 levels.
oiiotool "$tmp/plane_checker.exr" --ch lod.lambda --addc 1 --mulc 0.0625 --clamp:min=0:max=1 \
  --colormap viridis -d uint8 -o docs/img/plane_checker_lambda.png
# The LOD study: how far the paper's exact-D diameter and the exact ellipse lie above the
# D ≈ Z approximation the hardware uses, viridis over 0 … 0.5 level.
for d in exact_d ellipse; do
  oiiotool "$tmp/plane_checker.exr" --ch "study.$d" "$tmp/plane_checker.exr" --ch study.z --sub \
    --mulc 2 --clamp:min=0:max=1 --colormap viridis -d uint8 -o "docs/img/plane_checker_${d}_minus_z.png"
  echo "study.$d - study.z over plane_checker:"
  oiiotool "$tmp/plane_checker.exr" --ch "study.$d" "$tmp/plane_checker.exr" --ch study.z --sub \
    --printstats | grep -E 'Min|Max|Avg'
done
# Free forms: λ over the frame (viridis over −1 … 15 levels, as above), and the curved-surface
# LOD study: |the paper's 2δD²/d · max(s_U, s_V) − the ray-differential ellipse| in levels,
# viridis over 0 … 2 (docs/stage_volume.md, "LOD on curved surfaces").
for s in two_ellipsoids cylinder heightnet; do
  oiiotool "$tmp/$s.exr" --ch lod.lambda --addc 1 --mulc 0.0625 --clamp:min=0:max=1 \
    --colormap viridis -d uint8 -o "docs/img/${s}_lambda.png"
  oiiotool "$tmp/$s.exr" --ch study.exact_d "$tmp/$s.exr" --ch study.ellipse --absdiff \
    --mulc 0.5 --clamp:min=0:max=1 --colormap viridis -d uint8 -o "docs/img/${s}_paper_minus_ellipse.png"
done
# Volumes (docs/stage_volume.md, "In the pipeline"): the three scenes, and the ray march's
# samples taken per pixel (viridis over 0 … 200: early termination made visible).
for s in solid_cube tomography chained; do
  "$texsim" render "scenes/$s.json" -o "$tmp/$s.exr" --quiet > /dev/null
  oiiotool "$tmp/$s.exr" --ch R,G,B -d uint8 -o "docs/img/$s.png"
done
oiiotool "$tmp/tomography.exr" --ch march.samples --mulc 0.005 --clamp:min=0:max=1 \
  --colormap viridis -d uint8 -o docs/img/tomography_samples.png
