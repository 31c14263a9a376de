articulate_add_stage(segmentation DEPS articulate::core Eigen3::Eigen opencv_core)
# The pairwise loop is compiled for several instruction sets (greedy_pairwise_ranges.cpp); with
# AVX-512 the compiler could fuse its multiply-adds, and the ranges would then depend on the CPU.
# Without errno from sqrt its early-exit check vectorises (sqrt is correctly rounded either way).
set_source_files_properties(greedy_pairwise_ranges.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>;$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>")
