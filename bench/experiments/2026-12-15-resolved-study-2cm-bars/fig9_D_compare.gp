if (!exists("outfile")) outfile = 'fig9_D_compare.png'
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key box opaque
set title 'Collision point D: theory and simulation (Fig. 9)'
set xlabel 'fill level (%)'
set ylabel 'coordinate (m)'
set offsets 1,1,0.1,0.1
plot 'table4_dem.csv' using 1:11 with linespoints lw 2 pt 6 title 'D_y theory', '' using 1:2:($2-$4/2):($2+$4/2) with yerrorlines lw 2 pt 7 title 'D_y simulation', '' using 1:12 with linespoints lw 2 pt 4 title 'D_z theory', '' using 1:3:($3-$5/2):($3+$5/2) with yerrorlines lw 2 pt 5 title 'D_z simulation'
