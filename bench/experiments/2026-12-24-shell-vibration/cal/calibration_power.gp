if (!exists("outfile")) outfile = 'calibration_power.png'
set encoding utf8
set terminal pngcairo size 1000,650 font 'Sans,11'
set output outfile
set termoption noenhanced
set datafile separator ','
set grid
set key box opaque outside right
set title 'Calibration: drive power against fill level (dem)'
set xlabel 'fill level (%)'
set ylabel 'power of the full mill (kW)'
set offsets 1, 1, 0, 0
plot 'calibration.csv' skip 1 using 1:13:14 with yerrorbars pt 7 lc rgb '#9467bd' title 'power', 559.024 + -3.34855*x with lines dt 2 lc rgb '#9467bd' notitle
