set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig8c_launch_alpha_pdf.png"
set datafile separator ','
set key outside right top
set grid
set title 'Launch angle alpha PDF at the criterion (boxes) and at last contact (lines)'
set xlabel 'alpha (deg)'
set ylabel 'PDF'
set style fill transparent solid 0.35
plot "fig8c_launch_alpha_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $3 : NaN) with boxes lt 1 title 'sand criterion', "fig8c_launch_alpha_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $4 : NaN) with lines lw 2 lt 1 title 'sand last contact', "fig8c_launch_alpha_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $3 : NaN) with boxes lt 2 title 'snow criterion', "fig8c_launch_alpha_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $4 : NaN) with lines lw 2 lt 2 title 'snow last contact'
