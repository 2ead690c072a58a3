if (!exists("outfile")) outfile = 'fig10_B_compare.png'
set encoding utf8
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key below
set xrange [-0.6:*]
set xlabel 'fill level (%, Eq. 1)'
set title 'Maximum-vibration point B: theory and simulation (Fig. 10)'
set ylabel 'coordinate (m)'
set offsets 0,1,0.1,0.1
plot 'table4_dem.csv' using 'fill_pct':'B_y_theory_m' with linespoints lw 2 pt 6 title 'B_y theory', '' using 'fill_pct':'B_y_median_m' with linespoints lw 2 pt 7 title 'B_y simulation (median)', '' using (column('fill_pct')+0.25):'B_y_median_m':'B_y_se_m' with yerrorbars lw 2 pt 1 lc rgb 'black' title 'B_y standard error', '' using 'fill_pct':'B_z_theory_m' with linespoints lw 2 pt 4 title 'B_z theory', '' using 'fill_pct':'B_z_median_m' with linespoints lw 2 pt 5 title 'B_z simulation (median)', '' using (column('fill_pct')+0.25):'B_z_median_m':'B_z_se_m' with yerrorbars lw 2 pt 1 lc rgb 'black' title 'B_z standard error'
