if (!exists("outfile")) outfile = 'fig8_theta_sim.png'
set terminal pngcairo size 900,600 font 'Sans,11'
set output outfile
set datafile separator ','
set grid
set key box opaque
set title 'Simulation: angular position of the maximum-vibration point (median, IQR bars)'
set xlabel 'fill level (%)'
set ylabel 'theta_B (deg, from C in the rotation direction)'
set offsets 1,1,1,1
plot 'table4_dem.csv' using 1:8:($8-$9/2):($8+$9/2) with yerrorlines lw 2 pt 7 title 'simulation'
