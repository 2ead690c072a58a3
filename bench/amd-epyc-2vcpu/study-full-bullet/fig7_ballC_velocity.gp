if (!exists("outfile")) outfile = 'fig7_ballC_velocity.png'
set encoding utf8
set terminal pngcairo size 1200,950 font 'Sans,11'
set output outfile
set datafile separator ','
set multiplot layout 2,2 title 'Ball C: velocity (Fig. 7)'
set grid
set xlabel 't (s, from the start of rotation)'
set ylabel 'velocity (m/s)'
set xrange [0:4]
set key below horizontal
set title 'fill 0 %'
plot 'runs/fill0/ball_C.csv' using 't_s':'vy_m_s' with lines lw 2 title 'v_y', '' using 't_s':'vz_m_s' with lines lw 2 title 'v_z'
set title 'fill 5 %'
plot 'runs/fill5/ball_C.csv' using 't_s':'vy_m_s' with lines lw 2 title 'v_y', '' using 't_s':'vz_m_s' with lines lw 2 title 'v_z'
set title 'fill 10 %'
plot 'runs/fill10/ball_C.csv' using 't_s':'vy_m_s' with lines lw 2 title 'v_y', '' using 't_s':'vz_m_s' with lines lw 2 title 'v_z'
set title 'fill 15 %'
plot 'runs/fill15/ball_C.csv' using 't_s':'vy_m_s' with lines lw 2 title 'v_y', '' using 't_s':'vz_m_s' with lines lw 2 title 'v_z'
unset multiplot
