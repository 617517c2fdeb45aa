set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig8d_launch_beta_pdf.png"
set datafile separator ','
set key outside right top
set grid
set title 'Lateral angle beta PDF at the criterion (boxes) and at last contact (lines)'
set xlabel 'beta (deg)'
set ylabel 'PDF'
set style fill transparent solid 0.35
plot "fig8d_launch_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $3 : NaN) with boxes lt 1 title 'sand criterion', "fig8d_launch_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $4 : NaN) with lines lw 2 lt 1 title 'sand last contact', "fig8d_launch_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $3 : NaN) with boxes lt 2 title 'snow criterion', "fig8d_launch_beta_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $4 : NaN) with lines lw 2 lt 2 title 'snow last contact'
