# A tiny project that uses an installed safeset, as a user's would (docs/cpp.md "API tour").
cmake_minimum_required(VERSION 3.25)
project(safeset_consumer LANGUAGES CXX)
find_package(safeset 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE safeset::safeset)
