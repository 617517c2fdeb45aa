set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig7a_speed_pdf.png"
set datafile separator ','
set key outside right top
set grid
set title 'Take-off speed PDF, speed / fitted median at its u* (Fig. 7a)'
set xlabel '|V| / median(u*)'
set ylabel 'PDF'
set style fill transparent solid 0.35
plot "fig7a_speed_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $3 : NaN) with boxes lt 1 title 'sand runs', "fig7a_speed_pdf.csv" skip 1 using 2:(strcol(1) eq 'sand' ? $4 : NaN) with lines lw 2 lt 1 title 'sand lognormal fit', "fig7a_speed_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $3 : NaN) with boxes lt 2 title 'snow runs', "fig7a_speed_pdf.csv" skip 1 using 2:(strcol(1) eq 'snow' ? $4 : NaN) with lines lw 2 lt 2 title 'snow lognormal fit'
