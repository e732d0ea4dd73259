# Draws the scaling family's curves from results.dat and trace_<states>.dat (bench/structured/run.sh).
# Each figure twice: PNG and SVG. Run from bench/structured/.
members = "1920 5120 10240 30720 102400"
trace(n) = sprintf("trace_%s.dat", n)
have(f) = system(sprintf("test -s %s && echo 1 || echo 0", f)) + 0

do for [fmt in "png svg"] {
  if (fmt eq "png") { set terminal pngcairo size 1000,420 font ",10" } else { set terminal svg size 1000,420 font "sans,10" dynamic }

  # ---- Scaling: CPU time to a 5% and a 1% gap, and peak memory, against the state count ---------
  set output "structured_scaling." . fmt
  set multiplot layout 1,2 title "search\\_and\\_safety family, SARSOP (one thread): time to a gap and memory against |IS|"
  set logscale xy
  set xlabel "interactive states"
  set ylabel "CPU seconds"
  set key top left
  set grid
  set xrange [1000:200000]
  # results.dat: -1 where a gap was not reached or the memory cap did not stop the run.
  plot "results.dat" using 1:($4 > 0 ? $4 : 1/0) with linespoints pt 7 title "to a 5% gap", \
       "" using 1:($5 > 0 ? $5 : 1/0) with linespoints pt 5 title "to a 1% gap", \
       "" using 1:($4 > 0 ? 1/0 : $9) with points pt 6 ps 2 title "5% not reached: run's end", \
       "" using 1:($5 > 0 ? 1/0 : $9) with points pt 4 ps 1.3 title "1% not reached: run's end", \
       "" using 1:($11 > 0 ? $11 : 1/0) with points pt 3 ps 2 lc rgb "red" title "stopped at the memory cap"
  set ylabel "MiB"
  set key bottom right
  plot "results.dat" using 1:3 with linespoints pt 7 title "peak resident memory", \
       3700 with lines dt 2 lw 1.5 lc rgb "red" title "memory cap of the 102,400 run (3,700 MiB; 30,720 ran without)", \
       "" using 1:($2 * 12 / 1048576) with linespoints pt 2 dt 2 title "T's nonzeros x 12 bytes"
  unset multiplot

  # ---- Bound quality over time: lower and upper bound at b0, and the relative gap ----------------
  set output "structured_bounds." . fmt
  set multiplot layout 1,2 title "search\\_and\\_safety family, SARSOP (one thread): bounds at b0 over CPU time"
  set logscale x
  unset logscale y
  set autoscale
  set xlabel "CPU seconds"
  set ylabel "value at b0 (solid: lower, dashed: upper)"
  set key bottom right
  plot for [i = 1:words(members)] (have(trace(word(members, i))) ? trace(word(members, i)) : "/dev/null") \
         using 1:2 with steps lw 1.5 lc i title word(members, i) . " states", \
       for [i = 1:words(members)] (have(trace(word(members, i))) ? trace(word(members, i)) : "/dev/null") \
         using 1:3 with steps dt 2 lw 1.5 lc i notitle
  set logscale xy
  set ylabel "(upper - lower) / |upper|"
  set key top right
  plot for [i = 1:words(members)] (have(trace(word(members, i))) ? trace(word(members, i)) : "/dev/null") \
         using 1:(($3 - $2) / abs($3)) with steps lw 1.5 lc i title word(members, i) . " states", \
       0.05 with lines dt 3 lc rgb "gray" title "5%", 0.01 with lines dt 3 lc rgb "black" title "1%"
  unset multiplot
  unset logscale
}
