find_package(benchmark REQUIRED)
file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _bench EXCLUDE REGEX "/(fuzz|make)_[^/]*\\.cpp$")
list(FILTER _bench EXCLUDE REGEX "/bench_traffic(_geometry|_crowded)?\\.cpp$")  # need only the traffic layer (below)
foreach(b ${_bench})
  get_filename_component(_name ${b} NAME_WE)
  add_executable(${_name} ${b})
  target_link_libraries(${_name} PRIVATE safeset benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The table-reproduction report (not a Google Benchmark: one run per configuration).
add_executable(table_report tables/table_report.cpp)
target_link_libraries(table_report PRIVATE safeset)
target_compile_definitions(table_report PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(table_report PRIVATE ${SAFESET_WARNINGS})

# Time-budgeted fuzz driver of the CommonRoad reader (not a Google Benchmark); it shares the
# mutator of the bounded fuzz test in tests/traffic.
add_executable(fuzz_commonroad fuzz_commonroad.cpp)
target_link_libraries(fuzz_commonroad PRIVATE safeset_traffic)
target_include_directories(fuzz_commonroad PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fuzz_commonroad PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_commonroad PRIVATE ${SAFESET_WARNINGS})

# Occupancy models and convex geometry (Chapter 6): links only the traffic layer.
add_executable(bench_traffic_geometry bench_traffic_geometry.cpp)
target_link_libraries(bench_traffic_geometry PRIVATE safeset_traffic benchmark::benchmark)
target_compile_definitions(bench_traffic_geometry PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_traffic_geometry PRIVATE ${SAFESET_WARNINGS})

# Alg. 6.1 / 6.2 on the bundled scenarios (Section 6.5, unsafe verdicts) and on crowded synthetic
# highways (10..1000 participants): the traffic layer only.
foreach(_name bench_traffic bench_traffic_crowded)
  add_executable(${_name} ${_name}.cpp)
  target_link_libraries(${_name} PRIVATE safeset_traffic benchmark::benchmark)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # shared test scenarios
  target_compile_definitions(${_name} PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${_name} PRIVATE ${SAFESET_WARNINGS})
endforeach()

# Writes a crowded highway scenario to a file (not a benchmark).
add_executable(make_crowded_scenario make_crowded_scenario.cpp)
target_link_libraries(make_crowded_scenario PRIVATE safeset_traffic)
target_compile_options(make_crowded_scenario PRIVATE ${SAFESET_WARNINGS})
