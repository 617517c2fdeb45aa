# Rates with sleeping grains over the production preset's, bed for bed (5 beds of data/table2,
# snow 200 um, 0 G), with the combined Poisson sigma; x: the rate point's multiple of its bed's
# threshold, offset per bed. Data: sleep-full-size-snow.csv (scripts/compare-stores.py --csv).
set terminal pngcairo size 800,500
set output 'sleep-full-size-snow.png'
set datafile separator ','
set key top right
set xlabel 'u* / u*_t of the bed'
set ylabel 'rate with sleeping / without'
set yrange [0:3]
set grid
plot 1 with lines lc rgb 'gray' title '', \
     'sleep-full-size-snow.csv' skip 1 using 5:10:11 with yerrorbars pt 7 title 'snow 200 um, 0 G'
