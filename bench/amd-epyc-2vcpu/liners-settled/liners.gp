if (!exists("outfile")) outfile = 'liners.png'
set encoding utf8
set terminal pngcairo size 1100,800 font 'Sans,11'

set output outfile
set multiplot layout 2,1
set grid ytics
set key outside right top
set xtics rotate by -35 font ',9' noenhanced
set xrange [-0.5:15.5]
set ylabel 'detachment angle, deg'
plot 'liners.dat' using 1:3:4:xtic(2) with yerrorbars pt 7 title 'median detachment (SE)', '' using 1:7 with linespoints dt 2 title 'theory (Davis)'
set ylabel 'theta of B, deg'
plot 'liners.dat' using 1:5:6:xtic(2) with yerrorbars pt 7 title 'median theta_B (SE)', '' using 1:8 with linespoints dt 2 title 'theory'
unset multiplot
