find_package(GTest REQUIRED)

# Shared test support: a gtest main that turns on the validation layer and fails any test that
# raised a validation message, plus helpers (random data, NaN fill, relative L2).
file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(pagc_test_support STATIC ${SUPPORT_SOURCES})
target_link_libraries(pagc_test_support PUBLIC pagc GTest::gtest)
target_include_directories(pagc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# One executable per tests/test_*.cpp (one test file per op or component), one CTest entry each.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(SRC ${TEST_SOURCES})
  get_filename_component(NAME ${SRC} NAME_WE)
  add_executable(${NAME} ${SRC})
  target_link_libraries(${NAME} PRIVATE pagc_test_support)
  add_test(NAME ${NAME} COMMAND ${NAME} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${NAME} PROPERTIES
    ENVIRONMENT "LP_NUM_THREADS=2;PAGC_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;PAGC_SOURCE_DIR=${CMAKE_SOURCE_DIR};PAGC_BINARY_DIR=${CMAKE_BINARY_DIR}"
    TIMEOUT 1800)
endforeach()
