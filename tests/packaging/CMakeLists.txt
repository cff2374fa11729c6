# A downstream project using the installed directik C++ package.
cmake_minimum_required(VERSION 3.18)
project(directik_consumer LANGUAGES CXX)
find_package(directik 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE directik::directik)
