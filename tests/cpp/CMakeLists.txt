find_package(doctest REQUIRED)
file(GLOB DIRECTIK_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(directik_tests main.cpp ${DIRECTIK_CPP_TESTS})
target_link_libraries(directik_tests PRIVATE directik::directik doctest::doctest)
target_include_directories(directik_tests PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)  # the parts' own tests
target_compile_definitions(directik_tests PRIVATE DIRECTIK_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_test(NAME directik_tests COMMAND directik_tests)

# Every header, public (cpp/include) and private (cpp/src/<module>), compiles on its own, twice
# in one file (it includes what it uses and has an include guard): one translation unit per
# header, built with the tests.
function(directik_header_check_source header out)
  string(MAKE_C_IDENTIFIER "${header}" id)
  set(src "${CMAKE_CURRENT_BINARY_DIR}/header_checks/${id}.cpp")
  file(WRITE "${src}" "#include <${header}>\n#include <${header}>\n")
  set(${out} "${src}" PARENT_SCOPE)
endfunction()

file(GLOB DIRECTIK_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/cpp/include
     ${PROJECT_SOURCE_DIR}/cpp/include/directik/*.hpp)
file(GLOB DIRECTIK_PRIVATE_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/cpp/src
     ${PROJECT_SOURCE_DIR}/cpp/src/*/*.hpp)
set(DIRECTIK_HEADER_CHECKS)
foreach(header ${DIRECTIK_PUBLIC_HEADERS} ${DIRECTIK_PRIVATE_HEADERS})
  directik_header_check_source("${header}" src)
  list(APPEND DIRECTIK_HEADER_CHECKS "${src}")
endforeach()
add_library(directik_header_checks OBJECT ${DIRECTIK_HEADER_CHECKS})
target_link_libraries(directik_header_checks PRIVATE directik::directik)
target_include_directories(directik_header_checks PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
add_dependencies(directik_tests directik_header_checks)

# Negative control: the same check fails on a header that does not include what it uses, and
# (so that it fails for that reason) passes on the same header with its include.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
foreach(fixture self_contained not_self_contained)
  directik_header_check_source("${fixture}.hpp" fixture_src)
  try_compile(DIRECTIK_HEADER_CHECK_${fixture} ${CMAKE_CURRENT_BINARY_DIR}/header_check_${fixture}
              SOURCES ${fixture_src}
              CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
              OUTPUT_VARIABLE fixture_output)
endforeach()
if(NOT DIRECTIK_HEADER_CHECK_self_contained OR DIRECTIK_HEADER_CHECK_not_self_contained)
  message(FATAL_ERROR "header check: expected tests/cpp/fixtures/self_contained.hpp to compile on its own and "
                      "not_self_contained.hpp to fail; got ${DIRECTIK_HEADER_CHECK_self_contained} and "
                      "${DIRECTIK_HEADER_CHECK_not_self_contained}")
endif()
message(STATUS "header check: a header missing an include fails on its own, the same header with it compiles")
