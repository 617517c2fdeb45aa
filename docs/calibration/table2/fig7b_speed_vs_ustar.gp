set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig7b_speed_vs_ustar.png"
set datafile separator ','
set key outside right top
set grid
set title 'Mean take-off speed vs u* (Fig. 7b); lines: fit; dashed: sqrt(2 g d)'
set xlabel 'u* (m/s)'
set ylabel 'mean |V| (m/s)'
plot "fig7b_speed_vs_ustar.csv" skip 1 using 4:(strcol(1) eq 'sand' ? $5 : NaN) with points pt 7 lt 1 title 'sand groups', "fig7b_fitted_lines.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $3 : NaN) with lines lw 2 lt 1 title 'sand fitted mean', "fig7b_speed_vs_ustar.csv" skip 1 using 4:(strcol(1) eq 'sand' ? $9 : NaN) with linespoints dt 2 lt 1 title 'sqrt(2gd)', "fig7b_speed_vs_ustar.csv" skip 1 using 4:(strcol(1) eq 'snow' ? $5 : NaN) with points pt 7 lt 2 title 'snow groups', "fig7b_fitted_lines.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $3 : NaN) with lines lw 2 lt 2 title 'snow fitted mean', "fig7b_speed_vs_ustar.csv" skip 1 using 4:(strcol(1) eq 'snow' ? $9 : NaN) with linespoints dt 2 lt 2 title 'sqrt(2gd)'
