# One GoogleTest executable per layer (tests/<layer>/*.cpp mirror src/<layer>/), so a layer's
# tests link only that layer and what lies below it.
find_package(GTest REQUIRED)
include(GoogleTest)

function(safeset_layer_tests layer)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${layer} ${_src})
  target_link_libraries(test_${layer} PRIVATE safeset_${layer} ${ARGN} GTest::gtest_main)
  target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${layer} PRIVATE SAFESET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_${layer} PRIVATE ${SAFESET_WARNINGS})
  gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endfunction()

safeset_layer_tests(core)
safeset_layer_tests(opt sdp PkgConfig::CLP PkgConfig::IPOPT)  # Clp, Ipopt: the QP oracles of test_dense_qp
safeset_layer_tests(sets)
safeset_layer_tests(reach)
safeset_layer_tests(synthesis)
safeset_layer_tests(control)
safeset_layer_tests(mpc PkgConfig::CLP PkgConfig::IPOPT)  # the QP oracles of test_mpc_controller
safeset_layer_tests(filter)
safeset_layer_tests(traffic)
safeset_layer_tests(formats nlohmann_json::nlohmann_json PkgConfig::YAMLCPP)
safeset_layer_tests(jobs nlohmann_json::nlohmann_json PkgConfig::YAMLCPP)
# The figures are tested on results the jobs compute (the plot library itself needs only formats).
safeset_layer_tests(plot safeset_jobs nlohmann_json::nlohmann_json PkgConfig::YAMLCPP)

# End-to-end tests of the CLI binary (tests/apps/*.sh), run through CTest.
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.sh)
foreach(t ${_cli_tests})
  get_filename_component(_name ${t} NAME_WE)
  add_test(NAME cli.${_name} COMMAND bash ${t} $<TARGET_FILE:safeset_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${_name} PROPERTIES LABELS cli ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endforeach()
# The 3-D example of Sec. 5.5.2 designs for about 20 s on a loaded machine.
set_tests_properties(cli.filter_unstable_3d PROPERTIES LABELS "cli;slow")
# The 6-D quadrotor of Sec. 5.5.3 with a reduced design (~30 s CPU, ~65 s on a loaded machine).
set_tests_properties(cli.filter_quadrotor PROPERTIES LABELS "cli;slow")

# The installed package works for a consumer project (find_package + safeset::safeset).
# Not under the sanitizers: the consumer would need the same instrumentation flags.
if(NOT SAFESET_SANITIZE)
  add_test(NAME package.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.consumer PROPERTIES LABELS package ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endif()

# No header or source includes a higher layer; the check also proves it fails on a planted include.
add_test(NAME architecture.layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/layering_check_test.sh
  ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.layering PROPERTIES LABELS architecture)
