# A program that uses libfsdiff the way users do: find_package(fsdiff).
cmake_minimum_required(VERSION 3.22)
project(fsdiff_minimal_example LANGUAGES CXX)
find_package(fsdiff 0.1 REQUIRED)
add_executable(minimal main.cpp)
target_link_libraries(minimal PRIVATE fsdiff::fsdiff)
