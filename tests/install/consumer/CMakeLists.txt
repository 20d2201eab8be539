# A project outside the gtamp tree that uses the installed package (tests/install/run.sh).
cmake_minimum_required(VERSION 3.25)
project(gtamp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gtamp 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gtamp::planner)

add_executable(nav_consumer nav_main.cpp)
target_link_libraries(nav_consumer PRIVATE gtamp::navigation)
