set terminal pngcairo size 900,620 enhanced font 'sans,11'
set output "fig_scheme_vs_dem.png"
set datafile separator ','
set key outside right top
set grid
set multiplot layout 1,2 title 'Scheme vs DEM (error bars: bed-to-bed scatter, Poisson sigma)'
set logscale xy
set xlabel 'u*_t DEM (m/s)'
set ylabel 'u*_t scheme (m/s)'
set key inside top left
plot x with lines lc rgb 'gray' title '1:1', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'seed forms' && strcol(2) eq 'threshold' && strcol(3) eq 'sand' ? $8 : NaN):10:9 with xerrorbars pt 7 title 'seed forms, sand', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'seed forms' && strcol(2) eq 'threshold' && strcol(3) eq 'snow' ? $8 : NaN):10:9 with xerrorbars pt 9 title 'seed forms, snow', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'written scheme' && strcol(2) eq 'threshold' && strcol(3) eq 'sand' ? $8 : NaN):10:9 with xerrorbars pt 11 title 'written scheme, sand', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'written scheme' && strcol(2) eq 'threshold' && strcol(3) eq 'snow' ? $8 : NaN):10:9 with xerrorbars pt 13 title 'written scheme, snow'
set logscale xy
set xlabel 'N_e DEM (m^{-2} s^{-1})'
set ylabel 'N_e scheme (m^{-2} s^{-1})'
set key inside top left
plot x with lines lc rgb 'gray' title '1:1', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'seed forms' && strcol(2) eq 'rate' && strcol(3) eq 'sand' ? $8 : NaN):10:9 with xerrorbars pt 7 title 'seed forms, sand', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'seed forms' && strcol(2) eq 'rate' && strcol(3) eq 'snow' ? $8 : NaN):10:9 with xerrorbars pt 9 title 'seed forms, snow', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'written scheme' && strcol(2) eq 'rate' && strcol(3) eq 'sand' ? $8 : NaN):10:9 with xerrorbars pt 11 title 'written scheme, sand', "fig_scheme_vs_dem.csv" skip 1 using (strcol(1) eq 'written scheme' && strcol(2) eq 'rate' && strcol(3) eq 'snow' ? $8 : NaN):10:9 with xerrorbars pt 13 title 'written scheme, snow'
unset multiplot
