if (!exists("outfile")) outfile = 'liners.png'
set encoding utf8
set terminal pngcairo size 1100,800 font 'Sans,11'

set output outfile
set multiplot layout 2,1
set grid ytics
set key outside right top
set xtics rotate by -35 font ',9' noenhanced
set xrange [-0.5:18.5]
set ylabel 'detachment angle, deg'
plot 'liners.dat' using 1:3:4:xtic(2) with yerrorbars pt 7 title 'median detachment (SE)', '' using 1:7 with linespoints dt 2 title 'theory (Davis)'
u(x) = (x < 90 ? x + 360 : x)
set yrange [290.083212:452.408756]
set ytics ('300' 300, '320' 320, '340' 340, '0' 360, '20' 380, '40' 400, '60' 420, '80' 440)
set ylabel 'theta of B, deg'
plot 'liners.dat' using 1:5:6:xtic(2) with yerrorbars pt 7 title 'median theta_B (SE)', '' using 1:8 with linespoints dt 2 title 'theory'
unset multiplot
