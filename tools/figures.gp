# Paper figures 6-8 from tire-sim sweeps: called by tools/figures.sh with
# data (folder of CSVs) and soils (space-separated ids).
set datafile separator ','
set terminal pngcairo size 1100,460 font 'DejaVu Sans,10' noenhanced
set grid
set key top left
label(s) = s

set output 'docs/figures/load_sweep.png'
set multiplot layout 1,2 title 'Load sweep at slip 0.2 (paper Fig. 6), rigid-ring model, baseline link, 1 m/s'
set xlabel 'axle load W (N)'
set ylabel 'rolling resistance torque R*R_c (N*m)'
plot for [s in soils] data.'/load_'.s.'.csv' using 3:($8*0.35785) every ::1 with linespoints title label(s)
set ylabel 'drawbar pull F_gx (N)'
plot for [s in soils] data.'/load_'.s.'.csv' using 3:6 every ::1 with linespoints title label(s)
unset multiplot

set output 'docs/figures/sinkage.png'
set terminal pngcairo size 600,460 font 'DejaVu Sans,10' noenhanced
set title 'Sinkage vs load at slip 0.2 (paper Fig. 7)'
set xlabel 'axle load W (N)'
set ylabel 'sinkage h (mm)'
plot for [s in soils] data.'/load_'.s.'.csv' using 3:($5*1000) every ::1 with linespoints title label(s)
unset title

set output 'docs/figures/slip_sweep.png'
set terminal pngcairo size 1100,460 font 'DejaVu Sans,10' noenhanced
set multiplot layout 1,2 title 'Slip sweep at 4000 N (paper Fig. 8)'
set xlabel 'slip s'
set ylabel 'rolling resistance torque R*R_c (N*m)'
set key top center
plot for [s in soils] data.'/slip_'.s.'.csv' using 4:($8*0.35785) every ::1 with linespoints title label(s)
set ylabel 'drawbar pull F_gx (N)'
set key bottom right
plot for [s in soils] data.'/slip_'.s.'.csv' using 4:6 every ::1 with linespoints title label(s)
unset multiplot
