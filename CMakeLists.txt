cmake_minimum_required(VERSION 3.18)
project(directik VERSION 0.1.0 LANGUAGES CXX)

option(DIRECTIK_BUILD_PYTHON "Build the pybind11 extension module directik._core" OFF)
option(DIRECTIK_BUILD_TESTS "Build the C++ unit tests (doctest, run by ctest)" OFF)
option(DIRECTIK_INSTALL "Install headers, library and CMake package for C++ users" ON)
option(DIRECTIK_NO_MALLOC_CHECKS "Compile the tests with EIGEN_RUNTIME_NO_MALLOC so hot paths prove they allocate nothing" OFF)

include(GNUInstallDirs)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
endif()

# Robot loaders: TinyXML-2 parses URDF (linked, so exported as a dependency of the installed
# package), nlohmann/json parses model files (header-only, private to the build).
find_package(tinyxml2 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# cpp/src/<module>/: each module's sources beside its private headers (robot, loaders, dynamics,
# search, batch; scripts/check_layers.py checks that a module includes only those below it).
file(GLOB DIRECTIK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/src/*/*.cpp)
add_library(directik ${DIRECTIK_SOURCES})
add_library(directik::directik ALIAS directik)
target_compile_features(directik PUBLIC cxx_std_17)
target_include_directories(directik PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(directik PUBLIC Eigen3::Eigen PRIVATE tinyxml2::tinyxml2)
target_include_directories(directik PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(directik PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(directik PRIVATE -Wall -Wextra -Wpedantic)
endif()
if(DIRECTIK_NO_MALLOC_CHECKS)
  target_compile_definitions(directik PUBLIC EIGEN_RUNTIME_NO_MALLOC DIRECTIK_NO_MALLOC_CHECKS)
  # Eigen's malloc check is an eigen_assert, which -DNDEBUG removes: force-include a live,
  # throwing eigen_assert into every translation unit (library and tests) of this build.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "DIRECTIK_NO_MALLOC_CHECKS needs GCC or Clang (-include)")
  endif()
  target_compile_options(directik PUBLIC "SHELL:-include ${PROJECT_SOURCE_DIR}/tests/cpp/eigen_assert_throws.hpp")
endif()

if(DIRECTIK_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 3.0 CONFIG REQUIRED)  # py::native_enum
  file(GLOB DIRECTIK_BINDINGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/bindings/*.cpp)
  pybind11_add_module(_core ${DIRECTIK_BINDINGS})
  target_link_libraries(_core PRIVATE directik::directik)
  target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)  # bind_pickle reads link forms
  if(SKBUILD)
    install(TARGETS _core LIBRARY DESTINATION directik COMPONENT python)
  else()
    # Developer tree: build/<dir>/site/directik holds links to python/directik/* and
    # the freshly built _core, so `PYTHONPATH=build/<dir>/site pytest` needs no install.
    set(DIRECTIK_SITE ${CMAKE_BINARY_DIR}/site/directik)
    file(MAKE_DIRECTORY ${DIRECTIK_SITE})
    file(GLOB DIRECTIK_PY_ENTRIES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/python/directik
      ${PROJECT_SOURCE_DIR}/python/directik/*)
    foreach(entry IN LISTS DIRECTIK_PY_ENTRIES)
      if(NOT entry MATCHES "^_core.*\\.so$" AND NOT entry STREQUAL "__pycache__")
        file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python/directik/${entry} ${DIRECTIK_SITE}/${entry} SYMBOLIC)
      endif()
    endforeach()
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DIRECTIK_SITE})
  endif()
endif()

if(DIRECTIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(DIRECTIK_INSTALL AND NOT SKBUILD)
  include(CMakePackageConfigHelpers)
  install(TARGETS directik EXPORT directikTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY cpp/include/directik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT directikTargets NAMESPACE directik:: FILE directikTargets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/directik)
  configure_package_config_file(cmake/directikConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/directikConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/directik)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/directikConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/directikConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/directikConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/directik)
endif()
