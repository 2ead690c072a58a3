if (!exists("outfile")) outfile = 'fig11_theta_compare.png'
set encoding utf8
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key below
set xrange [-0.6:*]
set xlabel 'fill level (%, Eq. 1)'
set title 'θ_B of the maximum-vibration point B: theory and simulation (Fig. 11)'
set ylabel 'θ_B (°, from C in the rotation direction)'
set offsets 0,1,1,1
plot 'table4_dem.csv' using 'fill_pct':'theta_B_theory_deg' with linespoints lw 2 pt 6 title 'theory (exact cos α)', '' using 'fill_pct':'theta_B_median_deg':(column('theta_B_median_deg')-column('theta_B_iqr_deg')/2):(column('theta_B_median_deg')+column('theta_B_iqr_deg')/2) with yerrorlines lw 2 pt 7 title 'simulation (median, IQR)', '' using (column('fill_pct')+0.25):'theta_B_median_deg':'theta_B_se_deg' with yerrorbars lw 2 pt 1 lc rgb 'black' title 'standard error of the median'
