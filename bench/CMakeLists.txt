# Benchmarks (make bench): every bench_* binary is run by scripts/bench.sh.
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE granudrag_dem Threads::Threads)
# Error against run time for each numerical knob (docs/accuracy.md).
add_executable(bench_accuracy bench_accuracy.cpp accuracy_timestep.cpp accuracy_runlength.cpp
  accuracy_coarsegrain.cpp accuracy_airy.cpp accuracy_yield.cpp)
target_link_libraries(bench_accuracy PRIVATE granudrag_pipeline granudrag_render)
# granudrag against LAMMPS on the paper scene (docs/performance.md).
add_executable(bench_lammps bench_lammps.cpp)
target_link_libraries(bench_lammps PRIVATE granudrag_dem granudrag_model Threads::Threads)
# Cost per particle-step and memory per particle against N (docs/performance.md).
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE granudrag_dem granudrag_model)
# The gather's loop exits against the branch predictor's capacity (docs/performance.md).
add_executable(bench_gather bench_gather.cpp)
# V(t) of the long drag runs of configs/steady-study.yaml (docs/steady-state.md);
# built with the benchmarks, not run by make bench (it reads a filled cache).
add_executable(study_steady study_steady.cpp)
target_link_libraries(study_steady PRIVATE granudrag_pipeline granudrag_render)
