if (!exists("outfile")) outfile = 'fig9_D_compare.png'
set encoding utf8
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key below
set xrange [-0.6:*]
set xlabel 'fill level (%, Eq. 1)'
set title 'Collision point D: theory and simulation (Fig. 9)'
set ylabel 'coordinate (m)'
set offsets 0,1,0.1,0.1
plot 'table4_dem.csv' using 'fill_pct':'D_y_theory_m' with linespoints lw 2 pt 6 title 'D_y theory', '' using 'fill_pct':'D_y_median_m':(column('D_y_median_m')-column('D_y_iqr_m')/2):(column('D_y_median_m')+column('D_y_iqr_m')/2) with yerrorlines lw 2 pt 7 title 'D_y simulation (median, IQR)', '' using (column('fill_pct')+0.25):'D_y_median_m':'D_y_se_m' with yerrorbars lw 2 pt 1 lc rgb 'black' title 'D_y standard error', '' using 'fill_pct':'D_z_theory_m' with linespoints lw 2 pt 4 title 'D_z theory', '' using 'fill_pct':'D_z_median_m':(column('D_z_median_m')-column('D_z_iqr_m')/2):(column('D_z_median_m')+column('D_z_iqr_m')/2) with yerrorlines lw 2 pt 5 title 'D_z simulation (median, IQR)', '' using (column('fill_pct')+0.25):'D_z_median_m':'D_z_se_m' with yerrorbars lw 2 pt 1 lc rgb 'black' title 'D_z standard error'
