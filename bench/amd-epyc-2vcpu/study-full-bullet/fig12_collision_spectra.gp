if (!exists("outfile")) outfile = 'fig12_collision_spectra.png'
set encoding utf8
set terminal pngcairo size 1500,1200 font 'Sans,11'
set output outfile
set termoption noenhanced
set datafile separator ','
set grid
set logscale xy
set format x '1e%L'
set format y '1e%L'
set key top right
set multiplot layout 3,3 title 'Collision spectra (Fig. 12): impacts per s of the slice per bin (10 per decade) against 1/2 m* v_n^2'
set xlabel 'normal impact energy (J)'
set ylabel 'impacts per s per bin'
set title 'ball_ball'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_ball' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_ball' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_ball' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_ball' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'ball_coal'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'coal_coal'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_coal' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'ball_wall'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'coal_wall'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_wall' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'ball_end'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'ball_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
set title 'coal_end'
plot 'runs/fill0/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 0 %', 'runs/fill5/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 5 %', 'runs/fill10/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 10 %', 'runs/fill15/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq 'coal_end' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill 15 %'
unset multiplot
