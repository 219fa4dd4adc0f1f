# gnuplot convergence.gp (in this folder) redraws convergence.png from convergence.dat
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1800,600 font "DejaVu Sans,16"
} else {
  set terminal png size 1800,600
}
set output "convergence.png"
array T[3] = ["bonds 15 %", "clogs 26.5 %", "clogs-defects 26.5 %"]
set multiplot layout 1,3 title "Resolution convergence (δ = 3.03 h, both materials recalibrated at each h; mean ± std over cement seeds)"
set xlabel "lattice spacing h [mm]"
set xrange [0:*]
set yrange [0:*]
set grid
set key bottom right
set ylabel "UCS [MPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:2:3 with yerrorlines lw 2 pt 7 title T[i+1]
set ylabel "E, platen strain [GPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:4:5 with yerrorlines lw 2 pt 7 title T[i+1]
set ylabel "E, extensometer strain [GPa]"
plot for [i=0:|T|-1] "convergence.dat" index i using 1:6:7 with yerrorlines lw 2 pt 7 title T[i+1]
unset multiplot
