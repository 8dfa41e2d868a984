# The consumer of an installed reachplan (configure with CMAKE_PREFIX_PATH=<install prefix>):
# the C test suite, the C and C++ examples, run by ctest. tests/run.sh drives it.
cmake_minimum_required(VERSION 3.16)
project(reachplan_consumer LANGUAGES C CXX)

find_package(reachplan 0.1 REQUIRED CONFIG)
find_package(Threads REQUIRED)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-Wall -Wextra -Wpedantic -Werror)
endif()

set(REACHPLAN_REFERENCE "${CMAKE_CURRENT_SOURCE_DIR}/../../../tests/reference/frontends.txt"
    CACHE FILEPATH "The golden values (tests/reference/frontends.txt)")
set(EXAMPLES "${CMAKE_CURRENT_SOURCE_DIR}/../examples")

add_executable(golden golden.c)
target_link_libraries(golden PRIVATE reachplan::reachplan m)
add_executable(errors errors.c)
target_link_libraries(errors PRIVATE reachplan::reachplan m)
add_executable(threads threads.c)
target_link_libraries(threads PRIVATE reachplan::reachplan Threads::Threads)
add_executable(plan "${EXAMPLES}/plan.c")
target_link_libraries(plan PRIVATE reachplan::reachplan)
add_executable(plan_static "${EXAMPLES}/plan.c")
target_link_libraries(plan_static PRIVATE reachplan::reachplan_static)
add_executable(plan_cpp "${EXAMPLES}/plan.cpp")
target_link_libraries(plan_cpp PRIVATE reachplan::reachplan)

enable_testing()
add_test(NAME golden COMMAND golden "${REACHPLAN_REFERENCE}")
add_test(NAME errors COMMAND errors)
add_test(NAME threads COMMAND threads)
add_test(NAME example_c COMMAND plan)
add_test(NAME example_c_static COMMAND plan_static)
add_test(NAME example_cpp COMMAND plan_cpp)
