# Rates with sleeping grains over the production preset's, bed for bed (5 beds of data/table2,
# sand 200 um), with the combined Poisson sigma; x: the rate point's multiple of its bed's threshold,
# offset per cohesion level. Data: sleep-full-size-sand.csv (scripts/compare-stores.py --csv).
set terminal pngcairo size 800,500
set output 'sleep-full-size-sand.png'
set datafile separator ','
set key top right
set xlabel 'u* / u*_t of the bed (offset per cohesion level)'
set ylabel 'rate with sleeping / without'
set yrange [0:3]
set grid
plot 1 with lines lc rgb 'gray' title '', \
     'sleep-full-size-sand.csv' skip 1 using ($4 == 0 ? $5 - 0.03 : NaN):10:11 with yerrorbars pt 7 title '0 G', \
     '' skip 1 using ($4 == 10 ? $5 : NaN):10:11 with yerrorbars pt 5 title '10 G', \
     '' skip 1 using ($4 == 50 ? $5 + 0.03 : NaN):10:11 with yerrorbars pt 9 title '50 G'
