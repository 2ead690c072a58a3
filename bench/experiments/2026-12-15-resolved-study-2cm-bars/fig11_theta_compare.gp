if (!exists("outfile")) outfile = 'fig11_theta_compare.png'
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key box opaque
set title 'theta of B: theory and simulation (Fig. 11)'
set xlabel 'fill level (%)'
set ylabel 'theta_B (deg)'
set offsets 1,1,1,1
plot 'table4_dem.csv' using 1:10 with linespoints lw 2 pt 6 title 'theory (exact cos alpha)', '' using 1:8:($8-$9/2):($8+$9/2) with yerrorlines lw 2 pt 7 title 'simulation (median, IQR)'
