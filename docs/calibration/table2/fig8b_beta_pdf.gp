set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig8b_beta_pdf.png"
set datafile separator ','
set key outside right top
set grid
set title 'Lateral angle beta = atan(v/u) PDF (Fig. 8b)'
set xlabel 'beta (deg)'
set ylabel 'PDF (1/deg)'
set style fill transparent solid 0.35
plot "fig8b_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $3 : NaN) with boxes lt 1 title 'sand runs', "fig8b_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $4 : NaN) with lines lw 2 lt 1 title 'sand fit', "fig8b_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $3 : NaN) with boxes lt 2 title 'snow runs', "fig8b_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $4 : NaN) with lines lw 2 lt 2 title 'snow fit'
