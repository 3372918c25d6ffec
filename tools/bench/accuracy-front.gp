# SPDX-License-Identifier: MIT
# The accuracy-cost front (tools/bench/bench-accuracy.sh): out (the PNG) and
# data (the folder of front-baseline.dat and front-lssvm.dat: cost, the
# geometric-mean RMS of pull, F_z and torque, and the label tick/refresh/theta).
set terminal pngcairo size 1200,500 font 'DejaVu Sans,10' noenhanced
set output out
set logscale xy
set xrange [500:20000]
set grid
set key bottom left box opaque
set xlabel 'M4F instructions per wheel-ms (core alone, log)'
set arrow 1 from 4200, graph 0 to 4200, graph 1 nohead dashtype 2 linecolor rgb '#d62728'
set arrow 2 from 2000, graph 0 to 2000, graph 1 nohead dashtype 2 linecolor rgb '#1f77b4'
set label 1 'LSSVM budget 4200' at 4200, graph 0.97 left offset 0.5,0 textcolor rgb '#d62728'
set label 2 'baseline budget 2000' at 2000, graph 0.92 left offset 0.5,0 textcolor rgb '#1f77b4'
set multiplot layout 1,2 title 'Accuracy at the bus against the true tyre vs cost, rigid contact (labels: tick ms / refresh ms / theta in 16ths)'
set ylabel 'vertical force F_z: geometric-mean RMS error (N, log)'
plot data.'/front-baseline.dat' using 1:3 with points pointtype 7 linecolor rgb '#1f77b4' title 'baseline', \
     data.'/front-baseline.dat' using 1:3:5 with labels left offset 0.8,0 font ',8' textcolor rgb '#1f77b4' notitle, \
     data.'/front-lssvm.dat' using 1:3 with points pointtype 5 linecolor rgb '#d62728' title 'lssvm', \
     data.'/front-lssvm.dat' using 1:3:5 with labels left offset 0.8,0 font ',8' textcolor rgb '#d62728' notitle
set ylabel 'drawbar pull: geometric-mean RMS error (N, log)'
plot data.'/front-baseline.dat' using 1:2 with points pointtype 7 linecolor rgb '#1f77b4' title 'baseline', \
     data.'/front-baseline.dat' using 1:2:5 with labels left offset 0.8,0 font ',8' textcolor rgb '#1f77b4' notitle, \
     data.'/front-lssvm.dat' using 1:2 with points pointtype 5 linecolor rgb '#d62728' title 'lssvm', \
     data.'/front-lssvm.dat' using 1:2:5 with labels left offset 0.8,0 font ',8' textcolor rgb '#d62728' notitle
unset multiplot
