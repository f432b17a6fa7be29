# Calibration benchmarks (docs/benchmarks.md, section Calibration and Slurm). The full
# calibration is calibrate_bench.sh; this one measures the perturbation kernels' ESS on a toy.
add_executable(preylab_bench_kernel_ess kernel_ess_bench.cpp)
target_link_libraries(preylab_bench_kernel_ess PRIVATE preylab_calibration preylab_sim)
preylab_warnings(preylab_bench_kernel_ess)
