#!/usr/bin/env bash
# The accuracy study (docs/accuracy.md): `texsim sweep` of every accuracy knob alone around the
# default (one at a time), and two small 2-knob products with their Pareto fronts, on each scene
# of ACCURACY_SCENES; the area by knob value and a three-axis front (scripts/area_study.sh, on
# plane_checker) and the conformance study. Writes docs/accuracy.md and docs/img/accuracy_*.svg.
#   scripts/accuracy_study.sh [BUILD_DIR]
# Environment: ACCURACY_SCENES (scene files, space-separated), ACCURACY_DIVIDE (resolution
# divided by this; 1 = full), ACCURACY_JOBS (points simulated at once).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
texsim="$build/sim/texsim"
# two_ellipsoids is the free-form scene (spherical mapping: CORDIC and square root); the
# volume.* knobs only matter there.
scenes=${ACCURACY_SCENES:-"scenes/plane_checker.json scenes/plane_contour.json scenes/two_ellipsoids.json"}
divide=${ACCURACY_DIVIDE:-1}
jobs=${ACCURACY_JOBS:-1}
doc=docs/accuracy.md
img=docs/img

# One knob at a time (scripts/accuracy_knobs.sh, shared with scripts/area_study.sh).
# shellcheck source=scripts/accuracy_knobs.sh
source scripts/accuracy_knobs.sh
# The products: NAME|--cost|--error|the --vary options.
products=(
  "recip|latency|final_colour_e2e_mean|--vary persp.newton_steps=0,1,2,3 --vary persp.seed_index_bits=3,5,7,10"
  "lod|cycles_per_pixel|final_colour_e2e_mean|--vary lod.lambda_frac_bits=2,3,4,6,8 --vary lod.log2_table_bits=2,4,6"
)
# Products on the free-form scene only (its mapping unit): what the CORDIC's precision costs in
# cycles, at three CORDIC speeds (docs/timing.md "Free forms").
freeform_products=(
  "cordic|cycles_per_pixel|final_colour_e2e_mean|--vary volume.cordic_iterations=4,8,12,16,24 --vary timing.cordic_per_cycle=1,2,4"
)
# Columns of the one-at-a-time tables: CSV column|heading|printf format.
columns=(
  "persp.u_e2e_max|u e2e max|%.2f"
  "lod.lambda_e2e_max|λ e2e max|%.3f"
  "trilinear_e2e_max|tri e2e max|%.3f"
  "trilinear_e2e_mean|tri e2e mean|%.4f"
  "final_colour_e2e_max|final max|%.3f"
  "final_colour_e2e_mean|final mean|%.4f"
  "psnr_db|PSNR dB|%.2f"
  "vulkan_conform|vk in|%.4f"
  "d3d11_conform|d3d in|%.4f"
  "cycles_per_pixel|cycles/px|%.4f"
  "latency_cycles|latency|%d"
  "table_bits|ROM bits|%d"
  "sim_seconds|sim s|%.2f"
)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

sweep() { # DIR SCENE ARGS…
  local dir=$1 scene=$2
  shift 2
  "$texsim" sweep "$scene" -o "$dir" --divide "$divide" --jobs "$jobs" --wall-clock "$@" >/dev/null
}

# A Markdown table of CSV's rows: the knob KNOB's value (the default marked), then `columns`.
table() { # CSV KNOB
  local spec
  spec=$(printf '%s;' "${columns[@]}")
  awk -F, -v knob="$2" -v spec="$spec" '
    function cell(v, f) {
      if (v == "") return "—"
      if (v == "inf") return "∞"
      return sprintf(f, v)
    }
    NR == 1 {
      for (i = 1; i <= NF; i++) at[$i] = i
      n = split(spec, s, ";") - 1
      line = "| " knob " |"; rule = "|---|"
      for (k = 1; k <= n; k++) {
        split(s[k], f, "|"); col[k] = f[1]; fmt[k] = f[3]
        line = line " " f[2] " |"; rule = rule "---:|"
      }
      print line; print rule; next
    }
    {
      line = "| " $at[knob] ($at["default"] == 1 ? " (default)" : "") " |"
      for (k = 1; k <= n; k++) line = line " " cell($at[col[k]], fmt[k]) " |"
      print line
    }' "$1"
}

# One summary row per knob: the range of error, PSNR, cycles, latency and ROM bits over its
# values, and whether anything but the simulation time and the ROM bits moved at all.
summary_row() { # CSV KNOB
  awk -F, -v knob="$2" '
    NR == 1 { for (i = 1; i <= NF; i++) at[$i] = i; next }
    {
      rows++
      # Everything measured: the stage columns and the timing, not the knob or sim time.
      sig = ""
      for (i = 1; i <= NF; i++) if (i > 1 && i != at["sim_seconds"] && i != at["table_bits"] && i != at["default"] && i != at["pareto"]) sig = sig "," $i
      if (rows > 1 && sig != first) moved = 1
      if (rows == 1) first = sig
      e = $at["final_colour_e2e_mean"]; p = $at["psnr_db"]; c = $at["cycles_per_pixel"]
      l = $at["latency_cycles"]; t = $at["table_bits"]
      if (rows == 1 || e < emin) emin = e; if (rows == 1 || e > emax) emax = e
      if (rows == 1 || p < pmin) pmin = p; if (rows == 1 || p > pmax) pmax = p
      if (rows == 1 || c < cmin) cmin = c; if (rows == 1 || c > cmax) cmax = c
      if (rows == 1 || l < lmin) lmin = l; if (rows == 1 || l > lmax) lmax = l
      if (rows == 1 || t < tmin) tmin = t; if (rows == 1 || t > tmax) tmax = t
    }
    END {
      printf "| %s | %.4f … %.4f | %.2f … %.2f | %.4f … %.4f | %d … %d | %d … %d | %s |\n", knob,
        emin, emax, pmin, pmax, cmin, cmax, lmin, lmax, tmin, tmax,
        moved ? "" : "**no effect**"
    }' "$1"
}

# The default point of a product CSV: on the front or not, and the front's points.
front_note() { # CSV KNOB1 KNOB2 COST ERROR
  local costcol=$4
  [ "$costcol" = latency ] && costcol=latency_cycles
  awk -F, -v a="$2" -v b="$3" -v cost="$costcol" -v err="$5" '
    NR == 1 { for (i = 1; i <= NF; i++) at[$i] = i; next }
    $at["default"] == 1 { d = a "=" $at[a] ", " b "=" $at[b]; on = $at["pareto"]; de = $at[err]; dc = $at[cost] }
    $at["pareto"] == 1 { front = front (front ? "; " : "") a "=" $at[a] ", " b "=" $at[b] " (" sprintf("%.4f", $at[err]) ", " sprintf("%.6g", $at[cost]) ")" }
    END {
      printf "The default (%s: %s %.4f, %s %.6g) is %s the front.\n\n", d, err, de, cost, dc, on == 1 ? "**on**" : "**not on**"
      printf "Front, by ascending %s (%s, %s): %s.\n", cost, err, cost, front
    }' "$1"
}

{
  cat <<EOF
# Accuracy against cost

Generated by \`scripts/accuracy_study.sh\` (\`texsim sweep\`, sim/sweep); do not edit by hand.
Regenerate every table and plot with

\`\`\`
scripts/accuracy_study.sh build
\`\`\`

Scenes: plane_checker and plane_contour (the planar pipeline) and two_ellipsoids, the
free-form scene (the paper's two ellipsoids, spherical mapping: CORDIC and digit-recurrence
square root, the curved-surface LOD, over a checker floor). Free-form stage errors are in the
final colour's and the λ columns (λ e2e covers the planar and the curved-surface LOD; \`u e2e\`
columns are the planar floor's).

## What is measured

\`texsim sweep SCENE --vary KNOB=V1,V2,… [--vary …] -o DIR\` renders the scene once per point of
the cartesian product of the varied knobs (every other knob at the scene's value, or
\`--set\`'s), through the bit-exact model and the timing model in one pass, and writes
\`DIR/sweep.csv\` (one row per point, the knob columns first) and \`DIR/sweep.svg\`. Per point:

- **Per-stage error** (\`STAGE_count\`, \`STAGE_max\`, \`STAGE_mean\`): the testbench's
  ErrorStats (docs/pipeline.md, SPEC §6) in LSB of each stage's output: \`persp.u\`/\`v\` in
  1/256 texel, \`lod.lambda\` in 1/256 level, \`trilinear\` and \`final_colour\` in 8-bit LSB
  (the largest channel difference of a pixel), \`contour.T\` in 2^-contour.frac_bits (so it is
  not comparable across values of \`contour.frac_bits\`: compare the final colour instead).
  \`local\` compares a stage with its golden on the same inputs, \`e2e\` with the end-to-end
  golden chain from the exact plane. A stage no pixel reached has empty cells.
- **PSNR** (\`psnr_db\`): the final image against the end-to-end golden colour, over R, G and B
  of every pixel (background included), peak 255: PSNR = 20·log10(255) − 10·log10(MSE), MSE =
  Σ(c − g)² / (3·pixels), g the golden in double; ∞ when the two are equal.
- **Cycles per pixel** (\`cycles_per_pixel\`): the timing model's cycles for the frame (last
  retire + 1) over the pixels, at the scene's timing knobs (memory.latency 200 by default).
- **Pipeline latency** (\`latency_cycles\`): the sum of the stage latencies a pixel crosses when
  nothing stalls (\`TimingModel::unloaded_latency\`: perspective, LOD, address, tag, read,
  filter, contour), the largest over the frame's pixels. \`latency_mean_cycles\` is the measured
  mean of retire − issue, with every stall and cache miss.
- **ROM bits** (\`table_bits\`): a storage cost the timing model does not see, the fraction bits
  of the two look-up tables: 2^persp.seed_index_bits × persp.seed_bits (reciprocal seeds) +
  (2^lod.log2_table_bits + 1) × lod.log2_frac_bits (log2 mantissa).
- **Conformance** (\`vulkan_conform\`, \`d3d11_conform\`; "vk in", "d3d in" below): the
  fraction of the checked pixels inside the precision rules of Vulkan and D3D11 on every stage
  (\`texsim verify\`, docs/verifier.md); 1 = the point conforms. The smallest conforming value
  of each knob is in the last section, "Conformance to the Vulkan and D3D11 precision rules".
- **Area** (the section "Area", plane_checker; \`scripts/area_study.sh\`): Yosys generic cells of
  the RTL stages (rtl/, docs/rtl.md) that have a parameter for the knob, each synthesized at the
  point's configuration; knobs no RTL stage has get no area (never a formula). The same section
  has a Pareto front on three axes (error, latency, area), by \`texsim pareto\`.
- **Simulation time** (\`sim_seconds\`, only with \`--wall-clock\`: without it the same command
  writes the same bytes): wall clock of the point (machine-dependent; with \`--jobs\` above 1
  the points share the cores).
- \`default\` is 1 on the point whose configuration equals the scene's (with \`--set\` applied),
  \`pareto\` is 1 on the front.

The error axis of the plots and of the summaries is \`final_colour_e2e_mean\` (on a scene with
one texture per pixel, such as plane_checker, it equals \`trilinear_e2e_mean\`; with contours it
includes the contour blend): the maxima, the SPEC §7 targets (\`trilinear_e2e_max\` ≤ 2 LSB), are
set by a few pixels and barely move with most knobs; the mean (and PSNR) shows the trend. \`--error\` and \`--cost\` select other axes. The Pareto front is the
set of points no other point beats in both error and cost (ties stay on it); on three axes
(section "Area") the points no other point is at least as good as on all three and better on one.

Two knobs change the definition the golden follows, not only the datapath: \`lod.distance\`
(D ≈ Z or exact D) and \`lod.footprint\` (filter diameter 1× or 2×). Their e2e error compares
each variant with its own definition; how far D ≈ Z is from exact D is in docs/stage_lod.md
(the LOD study). The \`timing.*\`, \`cache.*\` and \`memory.*\` knobs never change a value (the
timing model carries the functional results unchanged, docs/timing.md), so they are not here;
docs/timing_study.md covers them.

## Findings

Written by hand against the tables below as committed (plane_checker and plane_contour at full
resolution); the tables are regenerated by the script, this section is not: re-read it after a
change that moves them.

- **Throughput barely depends on precision.** Every front-end stage of the planar pipeline
  has an initiation interval of 1 (docs/timing.md), so bits, table sizes and Newton–Raphson
  steps cost latency or area, never cycles per pixel (a longer pipeline only delays the last
  retire: a few cycles per frame); the free forms' mapping unit is the exception (its CORDIC's
  iterations, below). What moves cycles per pixel is how many pixels need two mip levels
  (two bilinear passes on the one filter unit, timing.bilinear_units = 1) and which texels they
  touch: \`lod.lambda_frac_bits\` (coarser γ rounds more γ to 0: 1.338 cycles/pixel at 2 bits
  against 1.451 at 8 on plane_checker), \`lod.footprint\` (vulkan: 1.323, a level finer, more
  pixels magnified), \`lod.distance = exact\` (1.488, +2.6 %), and the coarsest
  \`lod.log2_*\` values.
- **Latency: Newton–Raphson steps are the most expensive knob.** Each step adds two dependent
  multiplies, 2 × timing.mul_latency = 6 cycles (pipeline latency 22, 28, 34, 40 for 0 … 3 steps
  on plane_checker); \`lod.log2_interpolate\` adds one multiply (3 cycles). No other knob of the
  planar pipeline enters a stage's latency formula (on the free forms \`volume.cordic_iterations\`
  does, below); the frame's latency (a maximum over its pixels) still moves by a few
  cycles with \`lod.footprint\` and \`lod.distance\` on plane_contour, which change how many filter
  passes and cache lines its worst pixel has. Note a gap in the model: \`lod.distance = exact\`
  adds a per-pixel term to the LOD datapath, but the LOD stage's latency formula
  (docs/timing.md) does not charge for it, so its latency cost shows as 0 here.
- **Storage:** \`persp.seed_index_bits\` and \`lod.log2_table_bits\` cost ROM bits
  exponentially; \`persp.seed_bits\` linearly.
- **The largest error levers** at the low end of their ranges: \`address.subtexel_bits\`
  (plane_checker final mean 7.43 LSB at 2 bits, 0.126 at 8), \`persp.newton_steps\` (0 steps:
  mean 2.44, max 52 LSB), \`persp.coef_bits\` (≤ 24 bits), \`persp.recip_frac_bits\` (12
  bits), \`lod.lambda_frac_bits\` and \`lod.log2_frac_bits\` (≤ 4 bits), \`trilinear.guard_bits\`
  (0 bits: mean 0.290 against 0.126). Above the defaults nothing improves measurably (3 Newton
  steps, 8 guard bits, 48 coefficient bits: the final mean moves by less than 0.001 LSB).
- **The free-form mapping (two_ellipsoids).** \`volume.cordic_iterations\`: 4 / 8 / 12 / 16 / 24
  iterations give a final max of 195 / 67.6 / 5.40 / 1.71 / 1.71 LSB (mean 17.5 / 1.01 / 0.150 /
  0.113 / 0.1125): the default 16 (= \`volume.angle_frac_bits\`, the rule of docs/stage_volume.md)
  is the knee, 24 buys nothing. \`volume.angle_frac_bits\` 8 / 12 / 16: max 98 / 8.5 / 1.71, no
  gain above 16. \`volume.coord_frac_bits\` 8 / 12 / 16: max 25.2 / 2.13 / 1.71 (λ e2e max
  23.4 / 1.81 / 0.68 LSB of λ: the curved-surface LOD is the most sensitive). Since issue 14
  the timing model charges the mapping unit (docs/timing.md "Free forms"): its iterative
  CORDIC is busy ⌈\`volume.cordic_iterations\` / \`timing.cordic_per_cycle\`⌉ cycles, its
  square root ⌈30 / \`timing.sqrt_per_cycle\`⌉ = 8, and a spherical pixel's II is the larger.
  At the default 2 micro-rotations a cycle 4 / 8 / 12 / 16 iterations cost the same cycles per
  pixel (the root's 8 cycles bound the II; only the latency grows, 2 + 8 + ⌈n/2⌉) and 24 costs
  more: the product "volume.cordic_iterations × timing.cordic_per_cycle" below is what the
  CORDIC's precision costs in cycles at three CORDIC speeds (the final-colour error depends on
  the iterations alone): 2.596 cycles per pixel for 4 … 16 iterations at 2 a cycle, 3.354 at
  24; at one micro-rotation a cycle 2.596 / 2.596 / 3.354 / 4.114 / 5.636 for 4 / 8 / 12 / 16 /
  24, at four 2.596 throughout. The default (16 at 2 a cycle) is on that front; 24 at 4 a cycle
  buys the last 4e-4 LSB of the mean for 4e-4 cycles per pixel. The other two \`volume.*\` knobs
  move no cycle. On the planar scenes the \`volume.*\` knobs have no effect (no free form).
- **Knobs without effect.** \`contour.frac_bits\` on
  plane_checker (no contour object). \`persp.seed_bits\` from 8 bits up changes no column at all
  on plane_checker (two Newton–Raphson steps absorb the seed's error); 6 bits moves only the
  perspective stage's own error, 4 bits the final mean by 1e-5 LSB: at the default 2 steps a
  6-bit seed ROM would do. Likewise \`persp.seed_index_bits\` from 7 up changes nothing; 5 and 6
  move the final mean by less than 1e-5 LSB.
- **Where the default sits.** Newton steps × seed index bits against latency: on
  plane_checker the default (2 steps, 7 index bits) is on the front; one step with a 10-bit
  index reaches the same maximum (1.625 LSB) and a mean within 3e-5 LSB 6 cycles sooner, for a
  seed ROM 8× larger (10240 against 1280 bits) — the trade the front shows, since latency is
  its only cost axis. On plane_contour that point is even slightly better in the mean (0.1506
  against 0.1507), so there the default is not on the front (plane_contour's means rose from
  0.1266 to 0.1507 with issue 14's \`contour.rule = paper\`: its edges are twice as wide, so more
  pixels carry a blended T). λ fraction bits × log2 table bits
  against cycles per pixel: the default (8, 6) is **not** on the front, (8, 4) has the same
  cycles and a mean lower by 2e-4 LSB with a quarter of the log2 table, though a larger λ e2e
  maximum (0.857 against 0.542 LSB of λ); the rest of the front buys cycles with coarser γ at a
  visibly higher error.
- **Area** (section "Area": Yosys cells of the RTL stages, plane_checker). Newton–Raphson steps
  are the largest area lever as well: 26 558 / 41 790 / 57 642 / 72 157 perspective cells for
  0 … 3 steps (about 15 000 a step); then \`persp.recip_frac_bits\` (31 819 cells at 12 bits,
  57 642 at 32) and \`persp.coef_bits\` (42 963 at 20, 75 574 at 48), where everything above
  20 reciprocal or 28 coefficient bits buys no measurable error. The seed table's size barely
  moves the cells (56 767 … 57 766 for 2 … 10 index bits). \`lod.distance = exact\` costs 6×
  the LOD's cells (34 711 against 5 631), \`lod.log2_interpolate = 0\` saves 59 % of them at
  2.3× the final mean; \`address.subtexel_bits\` 6 saves 18 % of the trilinear stage at 3.6×
  the mean. On three axes (error, latency, area) the default (2 steps, 7 index bits) is on the
  front, and so is one step with a 10-bit index: 15 326 fewer cells and 6 cycles less latency for
  a final mean 2.3e-5 LSB higher, the trade a two-axis front with latency alone cannot show.
- **Conformance to the APIs' rules** (the last section, \`texsim verify\`): at the defaults no
  scene is wholly inside. plane_checker's horizon rows (0.4 % of its pixels under vulkan,
  2.8 % under d3d11) break the coordinate rule at 32 coefficient bits: 36 bits suffice for
  vulkan, 40 for d3d11. plane_contour's bottom corners (4.2 % / 9.0 %) break the λ rule: the
  paper's isotropic λ (D ≈ Z) lies below log2 of the larger derivative there; no knob listed
  repairs it (\`lod.distance = exact\` moves the violation to the top corners). Beyond those,
  the smallest values that add no pixel outside: Vulkan's minimum limits (subTexelPrecisionBits
  4, mipmapPrecisionBits 4) take \`address.subtexel_bits\` 4, \`lod.lambda_frac_bits\` 4 (3 on
  plane_contour), \`persp.uv_frac_bits\` 4, \`lod.log2_frac_bits\` 6, \`persp.recip_frac_bits\`
  20 and 2 Newton–Raphson steps (1 with 40 coefficient bits); D3D11's 16.8 and 8.8 take 8
  sub-texel bits, 8 λ bits, 8 u, v bits, 10 log2 bits and 1 guard bit: the defaults are
  D3D11's minimum for those knobs, 4 bits above Vulkan's.

EOF
  for scene in $scenes; do
    name=$(basename "$scene" .json)
    mkdir -p "$work/$name"
    echo "$name: one at a time" >&2
    for spec in "${knobs[@]}"; do
      knob=${spec%%=*}
      sweep "$work/$name/$knob" "$scene" --vary "$spec"
    done
    res=$(awk -F, 'NR == 2 { for (i = 1; i <= NF; i++) if (h[i] == "pixels") print $i } NR == 1 { for (i = 1; i <= NF; i++) h[i] = $i }' "$work/$name/${knobs[0]%%=*}/sweep.csv")
    echo "## $name"
    echo
    echo "\`$scene\`, resolution divided by $divide ($res pixels)."
    echo
    echo "### What each knob costs and buys"
    echo
    echo "Each knob alone over the values of its table below, the others at their defaults:"
    echo "the range of the final colour's e2e mean error, PSNR, cycles per pixel, latency and ROM"
    echo "bits over those values. **no effect**: no error, count, cycle or latency column moved."
    echo
    echo "| knob | final e2e mean (LSB) | PSNR (dB) | cycles/pixel | latency | ROM bits | |"
    echo "|---|---:|---:|---:|---:|---:|---|"
    for spec in "${knobs[@]}"; do
      knob=${spec%%=*}
      summary_row "$work/$name/$knob/sweep.csv" "$knob"
    done
    echo
    echo "### One knob at a time"
    echo
    echo "u e2e: persp.u e2e max (1/256 texel); λ e2e: lod.lambda e2e max (1/256 level); tri:"
    echo "trilinear e2e (8-bit LSB); final: final colour e2e (8-bit LSB); ROM bits: see above."
    echo
    for spec in "${knobs[@]}"; do
      knob=${spec%%=*}
      echo "#### $knob"
      echo
      table "$work/$name/$knob/sweep.csv" "$knob"
      echo
    done
    echo "### Pareto fronts of two knobs"
    echo
    scene_products=("${products[@]}")
    [ "$name" = two_ellipsoids ] && scene_products+=("${freeform_products[@]}")
    for p in "${scene_products[@]}"; do
      IFS='|' read -r pname cost err vary <<<"$p"
      echo "$name: product $pname" >&2
      # shellcheck disable=SC2086 # $vary is a list of options
      sweep "$work/$name/product_$pname" "$scene" --cost "$cost" --error "$err" $vary
      svg="accuracy_${name}_${pname}.svg"
      cp "$work/$name/product_$pname/sweep.svg" "$img/$svg"
      k1=$(echo "$vary" | awk '{ split($2, a, "="); print a[1] }')
      k2=$(echo "$vary" | awk '{ split($4, a, "="); print a[1] }')
      echo "#### $k1 × $k2 ($err against $cost)"
      echo
      echo "\`texsim sweep $scene $vary --cost $cost --error $err\`"
      echo
      front_note "$work/$name/product_$pname/sweep.csv" "$k1" "$k2" "$cost" "$err"
      echo
      echo "![$name $k1 × $k2](img/$svg)"
      echo
      columns_saved=("${columns[@]}")
      columns=("$k2|$k2|%s" "${columns[@]}" "pareto|front|%d")
      table "$work/$name/product_$pname/sweep.csv" "$k1"
      columns=("${columns_saved[@]}")
      echo
    done
  done
  echo "area" >&2
  AREA_DIVIDE=$divide AREA_JOBS=$jobs scripts/area_study.sh "$build"
  echo
  echo "conformance" >&2
  CONFORMANCE_DIVIDE=$divide CONFORMANCE_JOBS=$jobs scripts/conformance_study.sh "$build"
} >"$work/accuracy.md"
mv "$work/accuracy.md" "$doc"
echo "wrote $doc and $img/accuracy_*.svg" >&2
