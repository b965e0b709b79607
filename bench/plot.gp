# Frame times, Gz against llvmpipe, one thread and all threads (bench/run.sh sets data, out).
set terminal pngcairo size 900,480 font "sans,10" noenhanced
set output out
set title "1920x1080 frames: median ms (lower is better)"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9
set ylabel "ms"
set grid ytics
set key top left
set xtics rotate by -20
plot data using 2:xtic(1) title "Gz, 1 thread", \
     '' using 3 title "llvmpipe, 1 thread", \
     '' using 4 title "Gz, all threads", \
     '' using 5 title "llvmpipe, all threads"
