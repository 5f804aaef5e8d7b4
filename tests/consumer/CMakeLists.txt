# A minimal application that uses an installed pagc the way any other project would:
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<pagc install prefix>
# Built and run by tests/test_install_consumer.cpp.
cmake_minimum_required(VERSION 3.22)
project(pagc_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The compile line, for tests/test_install_consumer.cpp to check which include paths it has.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(pagc 0.1 REQUIRED)

add_executable(pagc_consumer main.cpp)
target_link_libraries(pagc_consumer PRIVATE pagc::pagc)
