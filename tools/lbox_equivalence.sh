#!/bin/bash
# Records the fixed L-box runs of the equivalence check (docs/BENCHMARKS.md, "Redesign check"):
# 60C at 16.7 and 12.5 mm, half width and full width with aggregates (seed 7), 1 and 2 threads,
# and a 2D run at 5 mm, each as JSON, CSV and VTK snapshots every 0.5 s.
# usage: tools/lbox_equivalence.sh BIN OUTDIR   (then tools/lbox_equivalence.py BEFORE AFTER)
BIN=$1; OUT=$2; mkdir -p $OUT
for sp in 16.7mm 12.5mm; do
 for w in half full; do
  for t in 1 2; do
   name=${sp}_${w}_t$t
   extra=""; [ $w = full ] && extra="--full-width --aggregates --seed 7"
   s=$(date +%s)
   RAYON_NUM_THREADS=$t $BIN lbox run --mix 60C --spacing $sp $extra --json --csv $OUT/$name.csv --vtk $OUT/vtk_$name --vtk-interval 0.5s > $OUT/$name.json 2>$OUT/$name.err
   echo "$name rc=$? $(( $(date +%s)-s )) s" >> $OUT/times.txt
  done
 done
done
for d in 2; do
  RAYON_NUM_THREADS=2 $BIN lbox run --mix 60C --dim 2 --spacing 5mm --json --csv $OUT/2d_5mm.csv > $OUT/2d_5mm.json 2>/dev/null
done
echo done >> $OUT/times.txt
