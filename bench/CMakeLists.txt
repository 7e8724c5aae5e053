find_package(benchmark REQUIRED)
file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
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
