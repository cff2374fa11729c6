# Native (C++) timing programs for the benchmarks. kdl_bench: KDL's (orocos_kdl) forward
# kinematics and its NR_JL / LMA position IK solvers on the chains and targets written by
# benchmarks/peers/native.py, which builds these programs on demand; never part of the
# installed directik package.
#
#   cmake -S benchmarks/native -B build/native_bench -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/native_bench
#
# Two more programs time the other C++ FK loops on the same chains and inputs:
# pin_fk_bench (Pinocchio's forwardKinematics, when its headers are found, e.g. in the PyPI
# pin wheel: -DPEER_BENCH_PIN_PREFIX=<cmeel.prefix>) and directik_fk_bench (directik's
# Robot::fk, built from this source tree with the same flags).
cmake_minimum_required(VERSION 3.18)
project(directik_peer_bench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# peer_bench_status.txt tells benchmarks/peers/native.py why a program was left out.
set(status_file ${CMAKE_BINARY_DIR}/peer_bench_status.txt)
file(WRITE ${status_file} "")

find_package(orocos_kdl CONFIG QUIET)
find_package(Eigen3 3.3 CONFIG QUIET)

if(orocos_kdl_FOUND)
  add_executable(kdl_bench kdl_bench.cpp bench_input.hpp)
  target_include_directories(kdl_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kdl_bench PRIVATE ${orocos_kdl_LIBRARIES})
  if(TARGET Eigen3::Eigen)
    target_link_libraries(kdl_bench PRIVATE Eigen3::Eigen)
  endif()
  file(APPEND ${status_file} "kdl_bench: ok\n")
else()
  set(reason "KDL not found (orocos_kdl CMake package; Debian liborocos-kdl-dev)")
  message(STATUS "kdl_bench: ${reason}, skipped")
  file(APPEND ${status_file} "kdl_bench: ${reason}\n")
endif()

option(PEER_BENCH_PINOCCHIO "Build pin_fk_bench when Pinocchio's headers are found" ON)
set(PEER_BENCH_PIN_PREFIX "" CACHE PATH "Pinocchio prefix (e.g. the PyPI pin wheel's cmeel.prefix)")
if(PEER_BENCH_PINOCCHIO)
  # The pin wheel's pinocchioConfig.cmake requires urdfdom_headers, which the wheel does
  # not ship, so find the headers directly instead.
  find_path(PEER_BENCH_PIN_INCLUDE pinocchio/multibody.hpp HINTS ${PEER_BENCH_PIN_PREFIX}/include)
  find_path(PEER_BENCH_BOOST_INCLUDE boost/version.hpp HINTS ${PEER_BENCH_PIN_PREFIX}/include)
  if(PEER_BENCH_PIN_INCLUDE AND PEER_BENCH_BOOST_INCLUDE AND TARGET Eigen3::Eigen)
    # Header-only use (no PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION): forwardKinematics is
    # compiled here with the same flags as kdl_bench. The Boost.MPL limits are the ones
    # Pinocchio's exported target sets.
    add_executable(pin_fk_bench pin_fk_bench.cpp bench_input.hpp)
    target_include_directories(pin_fk_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_include_directories(pin_fk_bench SYSTEM PRIVATE ${PEER_BENCH_PIN_INCLUDE} ${PEER_BENCH_BOOST_INCLUDE})
    target_compile_definitions(pin_fk_bench PRIVATE BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30
                               BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12)
    target_link_libraries(pin_fk_bench PRIVATE Eigen3::Eigen)
    message(STATUS "pin_fk_bench: Pinocchio headers in ${PEER_BENCH_PIN_INCLUDE}")
    file(APPEND ${status_file} "pin_fk_bench: ok\n")
  else()
    set(reason "Pinocchio C++ headers (pin wheel, PEER_BENCH_PIN_PREFIX) or Eigen3 not found")
    message(STATUS "pin_fk_bench: ${reason}, skipped")
    file(APPEND ${status_file} "pin_fk_bench: ${reason}\n")
  endif()
else()
  file(APPEND ${status_file} "pin_fk_bench: PEER_BENCH_PINOCCHIO=OFF\n")
endif()

# directik itself, from this source tree (its C++ library only), for directik_fk_bench.
set(DIRECTIK_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "directik source tree")
if(EXISTS "${DIRECTIK_SOURCE_DIR}/CMakeLists.txt" AND EXISTS "${DIRECTIK_SOURCE_DIR}/cpp/include/directik/kinematics.hpp")
  set(DIRECTIK_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
  set(DIRECTIK_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(DIRECTIK_INSTALL OFF CACHE BOOL "" FORCE)
  add_subdirectory(${DIRECTIK_SOURCE_DIR} directik EXCLUDE_FROM_ALL)
  add_executable(directik_fk_bench EXCLUDE_FROM_ALL directik_fk_bench.cpp bench_input.hpp)
  target_include_directories(directik_fk_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(directik_fk_bench PRIVATE directik::directik)
  file(APPEND ${status_file} "directik_fk_bench: ok\n")
else()
  file(APPEND ${status_file} "directik_fk_bench: directik source tree not found at ${DIRECTIK_SOURCE_DIR}\n")
endif()
