# Google Benchmark targets: planner speed against the paper-literal baseline. Not run by CI;
# scripts/bench.sh builds them in Release and writes the results table.
find_package(benchmark REQUIRED)
add_executable(planner_bench planner_bench.cpp literal_planner.cpp)
target_link_libraries(planner_bench PRIVATE swarmbuild::world swarmbuild::planner swarmbuild::maps
                                            benchmark::benchmark)
target_include_directories(planner_bench PRIVATE ${PROJECT_SOURCE_DIR})
swarmbuild_warnings(planner_bench)
