if (!exists("outfile")) outfile = 'robustness.png'
set encoding utf8
set terminal pngcairo size 2000,520 font 'Sans,11'
set output outfile
set termoption noenhanced
set datafile separator ','
set grid
set key box opaque outside bottom center horizontal
set multiplot layout 1,4 title 'Robustness: fill level estimated with the baseline calibration, minus the true fill'
set xlabel 'true fill level (%)'
set ylabel 'estimate - true (% fill)'
set offsets 1, 1, 1, 1
set title 'theta_B'
plot 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_30t' && strcol(3) eq 'theta_B') ? $11 : 1/0) with points pt 5 ps 1.5 title 'ball_load_30t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_45t' && strcol(3) eq 'theta_B') ? $11 : 1/0) with points pt 7 ps 1.5 title 'ball_load_45t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'coal_wet' && strcol(3) eq 'theta_B') ? $11 : 1/0) with points pt 9 ps 1.5 title 'coal_wet', 0 with lines lc rgb 'black' notitle
set title 'shell_peak'
plot 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_30t' && strcol(3) eq 'shell_peak') ? $11 : 1/0) with points pt 5 ps 1.5 title 'ball_load_30t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_45t' && strcol(3) eq 'shell_peak') ? $11 : 1/0) with points pt 7 ps 1.5 title 'ball_load_45t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'coal_wet' && strcol(3) eq 'shell_peak') ? $11 : 1/0) with points pt 9 ps 1.5 title 'coal_wet', 0 with lines lc rgb 'black' notitle
set title 'vibration_peak'
plot 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_30t' && strcol(3) eq 'vibration_peak') ? $11 : 1/0) with points pt 5 ps 1.5 title 'ball_load_30t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_45t' && strcol(3) eq 'vibration_peak') ? $11 : 1/0) with points pt 7 ps 1.5 title 'ball_load_45t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'coal_wet' && strcol(3) eq 'vibration_peak') ? $11 : 1/0) with points pt 9 ps 1.5 title 'coal_wet', 0 with lines lc rgb 'black' notitle
set title 'power'
plot 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_30t' && strcol(3) eq 'power') ? $11 : 1/0) with points pt 5 ps 1.5 title 'ball_load_30t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'ball_load_45t' && strcol(3) eq 'power') ? $11 : 1/0) with points pt 7 ps 1.5 title 'ball_load_45t', 'robustness.csv' skip 1 using 2:((strcol(1) eq 'coal_wet' && strcol(3) eq 'power') ? $11 : 1/0) with points pt 9 ps 1.5 title 'coal_wet', 0 with lines lc rgb 'black' notitle
unset multiplot
