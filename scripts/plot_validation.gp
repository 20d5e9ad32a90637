# Figure of `graspq study validation` (docs/validation.md): reads topk.csv from `dir` and writes topk.png and
# topk.svg there: the simulated success rate of each measure's top-k grasps per object (averaged over the
# objects) against k, with the base rate (a random pick: the mean of the objects' success rates, column
# "all") dashed. Called by the CLI as
#   gnuplot -e "dir='OUT';hand='adaptive_gripper_3f'" plot_validation.gp
# topk.csv columns: 1 k, then one per measure, then all.
if (!exists("dir")) dir = "."
if (!exists("hand")) hand = ""

set datafile separator ","
set datafile missing "nan"
set grid
set key outside right top
set xlabel "k (top-k grasps per object by the measure)"
set ylabel "simulated success rate"
set yrange [0:1.05]
set logscale x 2
set xrange [0.8:*]
png_term = (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) ? "pngcairo" : "png"
f = dir . "/topk.csv"
# Number of columns, from the header line.
header = system("head -1 '" . f . "'")
ncols = words(system("echo '" . header . "' | tr ',' ' '"))

do for [ext in "png svg"] {
  if (ext eq "png") { eval("set terminal " . png_term . " size 900,560 font 'sans,11'") } else { set terminal svg size 900,560 font "sans,11" }
  set termoption noenhanced  # measure names have underscores
  set output dir . "/topk." . ext
  set title "Top-k success by measure, " . hand . " (MuJoCo, all directions held)"
  plot for [i=2:ncols-1] f using 1:i with linespoints lw 2 pt 7 title columnheader(i), \
       f using 1:ncols with lines dt 2 lw 2 lc rgb "black" title "random pick"
  unset output
}
