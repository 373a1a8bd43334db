# Run time against error (bench/README.md): gnuplot -e "csv='accuracy.csv'; out='accuracy.png'" bench/plot_accuracy.gp
if (!exists("csv")) csv = 'accuracy.csv'
if (!exists("out")) out = 'accuracy.png'
set terminal pngcairo size 1200,500 noenhanced font ',10'
set output out
set datafile separator ','
set key top left
set multiplot layout 1,2
set title 'Binary collision against the analytic spring-dashpot'
set xlabel 'dt (tau)'
set ylabel 'relative error'
set logscale xy
set format x '%.0e'
plot csv using ($3 == 0.4 && strcol(1) eq 'A' ? $2 : 1/0):(abs($4)) with points pt 7 ps 1.5 title '|e error|', \
     '' using ($3 == 0.4 && strcol(1) eq 'A' ? $2 : 1/0):(abs($5)) with points pt 5 ps 1.5 title '|t_c error|'
set title 'Steady plate velocity of packings A, B, C (against dt = 2.5e-5, skin 0.4), cost per tau'
set xlabel 'CPU seconds per simulated tau (8 x 8 x 6 box)'
set ylabel '|v_s / v_s(ref) - 1|'
unset logscale y
set logscale x
set format x '%g'
set yrange [0:*]
plot for [sk in "0.2 0.4 0.6"] csv using ($3 == sk+0 ? $11 : 1/0):(abs($8)) with points pt 7 ps 1.2 title 'skin '.sk, \
     '' using ($3 == 0.4 && strcol(1) eq 'A' ? $11 : 1/0):(abs($8)):(sprintf('%.2g', $2)) with labels offset 0,1 notitle
unset multiplot
