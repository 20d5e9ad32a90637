# Figure of `graspq compare-actuation` (docs/formats/schemes.md): reads summary.csv from `dir` and writes
# actuation.png and actuation.svg there: per scheme, box plots (min, q1, median, q3, max over the objects) of
# the best Q_U, the best PGR, the force-closure rate and the time of a run. Called by the CLI as
#   gnuplot -e "dir='OUT';hand='anthropomorphic20';objective='qu'" plot_actuation.gp
# summary.csv columns: 1 scheme, 2 inputs, 3 runs, then for best_q_u (4-9), best_pgr (10-15),
# force_closure_rate (16-21), seconds (22-27): n, min, q1, median, q3, max.
if (!exists("dir")) dir = "."
if (!exists("hand")) hand = ""
if (!exists("objective")) objective = "qu"

set datafile separator ","
set datafile missing "nan"
set grid ytics
set style fill solid 0.35 border -1
set boxwidth 0.5
unset key
set xtics rotate by -30 font ",9" nomirror
png_term = (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) ? "pngcairo" : "png"
f = dir . "/summary.csv"
stats f every ::1 using 3 nooutput
set xrange [-0.6:STATS_records - 0.4]

do for [ext in "png svg"] {
  if (ext eq "png") { eval("set terminal " . png_term . " size 1000,720 font 'sans,11'") } else { set terminal svg size 1000,720 font "sans,11" }
  set output dir . "/actuation." . ext
  set multiplot layout 2,2 title "Actuation schemes of " . hand . " (planner objective " . objective . "; box: quartiles over objects, whiskers: min-max)"
  set title "best Q_U per run"
  set ylabel "Q_U [N]"
  set yrange [0:*]
  plot f every ::1 using 0:6:5:9:8:xtic(1) with candlesticks whiskerbars lc rgb "#3070b0", \
       "" every ::1 using 0:7:7:7:7 with candlesticks lw 2 lc rgb "black"
  set title "best PGR per run"
  set ylabel "PGR [N]"
  plot f every ::1 using 0:12:11:15:14:xtic(1) with candlesticks whiskerbars lc rgb "#30a070", \
       "" every ::1 using 0:13:13:13:13 with candlesticks lw 2 lc rgb "black"
  set title "force-closure rate of the samples"
  set ylabel "fraction"
  set yrange [0:*]
  plot f every ::1 using 0:18:17:21:20:xtic(1) with candlesticks whiskerbars lc rgb "#b07030", \
       "" every ::1 using 0:19:19:19:19 with candlesticks lw 2 lc rgb "black"
  set title "time per run"
  set ylabel "s"
  plot f every ::1 using 0:24:23:27:26:xtic(1) with candlesticks whiskerbars lc rgb "#8050a0", \
       "" every ::1 using 0:25:25:25:25 with candlesticks lw 2 lc rgb "black"
  unset multiplot
  unset output
}
