set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig4_tcrit_vs_ustar.png"
set datafile separator ','
set key outside right top
set grid
set title 'Response time t_{crit} (first take-off) vs u* (Fig. 4)'
set xlabel 'u* (m/s)'
set ylabel 't_{crit} (s)'
set logscale y
plot "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'sand' && abs($3 - 0) < 1e-9 ? $6 : NaN) with points lt 1 pt 7 title 'sand 0 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'sand' && abs($3 - 2) < 1e-9 ? $6 : NaN) with points lt 2 pt 7 title 'sand 2 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'sand' && abs($3 - 10) < 1e-9 ? $6 : NaN) with points lt 3 pt 7 title 'sand 10 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'sand' && abs($3 - 50) < 1e-9 ? $6 : NaN) with points lt 4 pt 7 title 'sand 50 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'snow' && abs($3 - 0) < 1e-9 ? $6 : NaN) with points lt 5 pt 7 title 'snow 0 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'snow' && abs($3 - 2) < 1e-9 ? $6 : NaN) with points lt 6 pt 7 title 'snow 2 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'snow' && abs($3 - 10) < 1e-9 ? $6 : NaN) with points lt 7 pt 7 title 'snow 10 G', "fig4_tcrit_vs_ustar.csv" skip 1 using 5:(strcol(1) eq 'snow' && abs($3 - 50) < 1e-9 ? $6 : NaN) with points lt 8 pt 7 title 'snow 50 G'
