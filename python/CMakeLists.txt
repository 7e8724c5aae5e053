# The `safeset` Python package: python/safeset/*.py plus the pybind11 extension `_safeset`
# (python/src/*.cpp). Built into ${CMAKE_CURRENT_BINARY_DIR}/safeset, so the build tree is
# importable with PYTHONPATH=<build>/python; `cmake --install` copies the same package into
# SAFESET_PYTHON_INSTALL_DIR (install component `python`).
if(SAFESET_SANITIZE)
  # An ASan-instrumented extension cannot be loaded by an uninstrumented interpreter.
  message(STATUS "safeset: Python module not built under SAFESET_SANITIZE")
  return()
endif()

set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG REQUIRED)

# Relative to the install prefix. Debian's python3 searches <prefix>/lib/python3.X/dist-packages
# for the prefixes /usr/local and /usr (not the multiarch CMAKE_INSTALL_LIBDIR).
set(SAFESET_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Directory (relative to the install prefix, or absolute) that receives the safeset package")

set(_package_dir ${CMAKE_CURRENT_BINARY_DIR}/safeset)
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (the layer libraries are not LTO objects; it only slows the link).
pybind11_add_module(safeset_python MODULE NO_EXTRAS ${_src})
set_target_properties(safeset_python PROPERTIES OUTPUT_NAME _safeset LIBRARY_OUTPUT_DIRECTORY ${_package_dir})
target_link_libraries(safeset_python PRIVATE safeset nlohmann_json::nlohmann_json)
target_compile_options(safeset_python PRIVATE ${SAFESET_WARNINGS})

# The pure-Python part (with subpackages such as safeset.batch), copied next to the extension
# (re-copied whenever a file changes).
file(GLOB_RECURSE _py RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/safeset CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/safeset/*.py)
install(TARGETS safeset_python LIBRARY DESTINATION ${SAFESET_PYTHON_INSTALL_DIR}/safeset COMPONENT python)
foreach(f ${_py})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/safeset/${f} ${_package_dir}/${f} COPYONLY)
  get_filename_component(_subdir ${f} DIRECTORY)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/safeset/${f} DESTINATION ${SAFESET_PYTHON_INSTALL_DIR}/safeset/${_subdir}
          COMPONENT python)
endforeach()

if(IS_ABSOLUTE "${SAFESET_PYTHON_INSTALL_DIR}")
  set(_install_dir "${SAFESET_PYTHON_INSTALL_DIR}")
else()
  set(_install_dir "${CMAKE_INSTALL_PREFIX}/${SAFESET_PYTHON_INSTALL_DIR}")
endif()

# `safeset batch` runs `<python> -m safeset.batch` from the build tree's package or the installed
# one, each found relative to the binary (apps/batch_command.cpp).
file(RELATIVE_PATH _install_root_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${_install_dir})
file(RELATIVE_PATH _build_root_from_bin ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(safeset_cli PRIVATE SAFESET_BATCH_PYTHON="${Python3_EXECUTABLE}"
  SAFESET_BATCH_BUILD_ROOT="${_build_root_from_bin}" SAFESET_BATCH_INSTALL_ROOT="${_install_root_from_bin}")

if(SAFESET_BUILD_TESTS)
  set(_pytest_environment
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};OPENBLAS_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1;SAFESET_CLI=$<TARGET_FILE:safeset_cli>")
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
      --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES LABELS python ENVIRONMENT "${_pytest_environment}")
  # safeset.batch and `safeset batch` on LocalClusters of worker processes (about a minute).
  add_test(NAME python.batch
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.batch PROPERTIES LABELS python ENVIRONMENT "${_pytest_environment}" TIMEOUT 900)
  # `cmake --install --component python` into a temporary DESTDIR, then import from there.
  add_test(NAME python.install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_BINARY_DIR} ${Python3_EXECUTABLE}
      ${_install_dir})
  set_tests_properties(python.install PROPERTIES LABELS python ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endif()
