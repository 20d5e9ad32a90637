# Figures of `graspq study paper` (docs/paper-study.md): reads fig4.csv … fig7.csv from `dir` and writes
# fig4.png/.svg … fig7.png/.svg there. Called by the CLI as
#   gnuplot -e "dir='OUT';setup='graspq';mu_grid='0.3 0.5 0.8 1';fmax_grid='10 20 30 40';pgr_unit='N^2';nz7='3'" plot_study.gp
# Columns: see docs/paper-study.md ("Output files").
if (!exists("dir")) dir = "."
if (!exists("mu_grid")) mu_grid = "0.3 0.5 0.8 1"
if (!exists("fmax_grid")) fmax_grid = "10 20 30 40"
if (!exists("pgr_unit")) pgr_unit = "N^2"
if (!exists("nz7")) nz7 = "3"
if (!exists("mu0")) mu0 = "0.8"
if (!exists("fmax0")) fmax0 = "30"
if (!exists("setup")) setup = "graspq"  # column 1 of every CSV: the set-up that is plotted

set datafile separator ","
set grid
set key left top
png_term = (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) ? "pngcairo" : "png"
eq(a, b) = abs(a - b) <= 1e-9 * (abs(a) + abs(b) + 1e-300)

do for [ext in "png svg"] {
  if (ext eq "png") { eval("set terminal " . png_term . " size 800,560 font 'sans,11'") } else { set terminal svg size 800,560 font "sans,11" }

  # ---- Fig. 4: PCR and PGR vs number of synergies, 5-contact precision grasp ----
  set output dir . "/fig4." . ext
  set title "Fig. 4: 5-contact precision grasp (μ = " . mu0 . ", f_{max} = " . fmax0 . " N)"
  set xlabel "number of activated synergies n_z"
  set ylabel "PCR, PGR [" . pgr_unit . "]"
  set xtics 1
  plot dir . "/fig4.csv" every ::1 using 2:(strcol(1) eq setup ? $3 : 1/0) with linespoints lw 2 pt 7 title "PCR", \
       ""               every ::1 using 2:(strcol(1) eq setup ? $5 : 1/0) with linespoints lw 2 pt 5 title "PGR"
  unset output

  # ---- Fig. 5: PGR vs number of synergies, 3/4/5/6-contact grasps ----
  set output dir . "/fig5." . ext
  set title "Fig. 5: PGR vs n_z (μ = " . mu0 . ", f_{max} = " . fmax0 . " N)"
  set ylabel "PGR [" . pgr_unit . "]"
  plot for [g in "precision3 precision4 precision5 power6"] dir . "/fig5.csv" every ::1 \
       using 4:(strcol(1) eq setup && strcol(2) eq g ? $5 : 1/0) with linespoints lw 2 title g
  unset output

  # ---- Fig. 6: PGR and Q_F vs number of contacts, fully actuated ----
  set output dir . "/fig6." . ext
  set multiplot layout 2,2 title "Fig. 6: fully actuated, contacts 2-5 = precision grasps, 6 = power grasp"
  set xlabel "number of contacts"
  set xtics 1
  set key left top font ",9"
  set title "PGR, f_{max} = " . fmax0 . " N"
  set ylabel "PGR [" . pgr_unit . "]"
  plot for [i=1:words(mu_grid)] dir . "/fig6.csv" every ::1 \
       using 5:((strcol(1) eq setup && strcol(2) eq "friction" && eq($3, word(mu_grid, i) + 0)) ? $7 : 1/0) with linespoints lw 2 title "μ = " . word(mu_grid, i)
  set title "Q_F, f_{max} = " . fmax0 . " N"
  set ylabel "Q_F [N]"
  plot for [i=1:words(mu_grid)] dir . "/fig6.csv" every ::1 \
       using 5:((strcol(1) eq setup && strcol(2) eq "friction" && eq($3, word(mu_grid, i) + 0)) ? $10 : 1/0) with linespoints lw 2 title "μ = " . word(mu_grid, i)
  set title "PGR, μ = " . mu0
  set ylabel "PGR [" . pgr_unit . "]"
  plot for [i=1:words(fmax_grid)] dir . "/fig6.csv" every ::1 \
       using 5:((strcol(1) eq setup && strcol(2) eq "max_force" && eq($4, word(fmax_grid, i) + 0)) ? $7 : 1/0) with linespoints lw 2 title "f_{max} = " . word(fmax_grid, i) . " N"
  set title "Q_F, μ = " . mu0
  set ylabel "Q_F [N]"
  plot for [i=1:words(fmax_grid)] dir . "/fig6.csv" every ::1 \
       using 5:((strcol(1) eq setup && strcol(2) eq "max_force" && eq($4, word(fmax_grid, i) + 0)) ? $10 : 1/0) with linespoints lw 2 title "f_{max} = " . word(fmax_grid, i) . " N"
  unset multiplot
  unset output
  set key left top font ",11"

  # ---- Fig. 7: power grasp, fully actuated vs underactuated ----
  set output dir . "/fig7." . ext
  set multiplot layout 2,2 title "Fig. 7: 6-contact power grasp, fully actuated vs underactuated"
  set xtics auto
  set key left top font ",9"
  set xlabel "friction coefficient μ"
  set title "PGR vs μ (f_{max} = " . fmax0 . " N)"
  set ylabel "PGR [" . pgr_unit . "]"
  plot dir . "/fig7.csv" every ::1 using 3:(strcol(1) eq setup && strcol(2) eq "friction" ? $5 : 1/0) with linespoints lw 2 title "fully actuated", \
       ""                every ::1 using 3:(strcol(1) eq setup && strcol(2) eq "friction" ? $7 : 1/0) with linespoints lw 2 title "first " . nz7 . " synergies"
  set title "Q vs μ (f_{max} = " . fmax0 . " N)"
  set ylabel "Q [N]"
  plot dir . "/fig7.csv" every ::1 using 3:(strcol(1) eq setup && strcol(2) eq "friction" ? $9 : 1/0) with linespoints lw 2 title "Q_F", \
       ""                every ::1 using 3:(strcol(1) eq setup && strcol(2) eq "friction" ? $11 : 1/0) with linespoints lw 2 title "Q_U (1 actuator / finger)"
  set xlabel "force bound f_{max} [N]"
  set title "PGR vs f_{max} (μ = " . mu0 . ")"
  set ylabel "PGR [" . pgr_unit . "]"
  plot dir . "/fig7.csv" every ::1 using 4:(strcol(1) eq setup && strcol(2) eq "max_force" ? $5 : 1/0) with linespoints lw 2 title "fully actuated", \
       ""                every ::1 using 4:(strcol(1) eq setup && strcol(2) eq "max_force" ? $7 : 1/0) with linespoints lw 2 title "first " . nz7 . " synergies"
  set title "Q vs f_{max} (μ = " . mu0 . ")"
  set ylabel "Q [N]"
  plot dir . "/fig7.csv" every ::1 using 4:(strcol(1) eq setup && strcol(2) eq "max_force" ? $9 : 1/0) with linespoints lw 2 title "Q_F", \
       ""                every ::1 using 4:(strcol(1) eq setup && strcol(2) eq "max_force" ? $11 : 1/0) with linespoints lw 2 title "Q_U (1 actuator / finger)"
  unset multiplot
  unset output
  set key left top font ",11"
  set xtics 1
}
