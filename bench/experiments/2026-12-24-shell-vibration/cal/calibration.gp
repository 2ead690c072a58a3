if (!exists("outfile")) outfile = 'calibration.png'
set encoding utf8
set terminal pngcairo size 1000,650 font 'Sans,11'
set output outfile
set termoption noenhanced
set datafile separator ','
set grid
set key box opaque outside right
set title 'Calibration: angle of maximum vibration against fill level (dem)'
set xlabel 'fill level (%)'
set ylabel 'θ from C in the rotation direction (°)'
set offsets 1, 1, 0, 0
plot 'calibration.csv' skip 1 using 1:2 with linespoints lw 2 lc rgb 'black' title 'theory (paper, Sect. 2)', '' skip 1 using 1:3:4 with yerrorbars pt 7 lc rgb '#d62728' title 'theta_B', 340.488 + 0.442588*x with lines dt 2 lc rgb '#d62728' notitle, '' skip 1 using 1:5:6 with yerrorbars pt 7 lc rgb '#ff7f0e' title 'charge_peak', 337.656 + 0.161038*x with lines dt 2 lc rgb '#ff7f0e' notitle, '' skip 1 using 1:7:8 with yerrorbars pt 7 lc rgb '#1f77b4' title 'shell_peak', 330.655 + -1.42649*x with lines dt 2 lc rgb '#1f77b4' notitle, '' skip 1 using 1:9:10 with yerrorbars pt 7 lc rgb '#2ca02c' title 'sensor_peak', 335.568 + 0.754147*x with lines dt 2 lc rgb '#2ca02c' notitle, '' skip 1 using 1:11:12 with yerrorbars pt 7 lc rgb '#8c564b' title 'vibration_peak', 335.977 + 0.131551*x with lines dt 2 lc rgb '#8c564b' notitle
