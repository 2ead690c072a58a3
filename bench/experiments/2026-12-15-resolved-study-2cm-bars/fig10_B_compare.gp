if (!exists("outfile")) outfile = 'fig10_B_compare.png'
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key box opaque
set title 'Maximum-vibration point B: theory and simulation (Fig. 10)'
set xlabel 'fill level (%)'
set ylabel 'coordinate (m)'
set offsets 1,1,0.1,0.1
plot 'table4_dem.csv' using 1:13 with linespoints lw 2 pt 6 title 'B_y theory', '' using 1:6 with linespoints lw 2 pt 7 title 'B_y simulation', '' using 1:14 with linespoints lw 2 pt 4 title 'B_z theory', '' using 1:7 with linespoints lw 2 pt 5 title 'B_z simulation'
