# The 200-case benchmark study of liftvib_bench study (bench/bench_study.c):
# the 1:1 laboratory rig over car mass and rated speed, the resonance map and a
# 2048 Hz travel of the 5-DOF model (LPM N = 1) per case.
# By hand, e.g. with 2 MPI ranks:
#   mpirun -n 2 build/liftvib study bench/study-lab-200.yaml --out /tmp/bench-study
name: benchmark - lab rig, 200 cases
vary:
  car.mass: {from: 40, to: 100, steps: 20}
  travel.speed: {from: 0.3, to: 0.5, steps: 10}
compute: [resonance, simulate]
simulate: {model: lpm, lpm_masses: 1, rate: 2048}
