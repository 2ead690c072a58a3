if (!exists("outfile")) outfile = 'fig3_theta_theory.png'
set encoding utf8
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set title 'Theory: angular position θ_B of the maximum-vibration point B (cos α exact)'
set xlabel 'fill level (%, Eq. 1)'
set ylabel 'θ_B (°, from C in the rotation direction)'
set grid
set key below
set xrange [0:*]
plot 'theory_curve.csv' using 'fill_pct':'theta_B_deg' with lines lw 2 lc rgb '#1f77b4' title 'theory (bed surface below the axis)', \
     'table1_theory.csv' using 'fill_pct':'theta_B_deg' with points pt 7 ps 1.5 lc rgb '#d62728' title 'table fill levels'
