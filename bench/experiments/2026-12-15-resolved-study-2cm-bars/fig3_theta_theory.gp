if (!exists("outfile")) outfile = 'fig3_theta_theory.png'
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set title 'Theory: angular position of the maximum-vibration point B (cos alpha exact)'
set xlabel 'fill level (%, Eq. 1)'
set ylabel 'theta of B (deg, from C in the rotation direction)'
set grid
set key top right
plot 'theory_curve.csv' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'theory (bed surface below the axis)', \
     'table1_theory.csv' using 1:11 with points pt 7 ps 1.5 lc rgb '#d62728' title 'table fill levels'
