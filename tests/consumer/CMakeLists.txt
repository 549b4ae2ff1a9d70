# A separate project that uses an installed mavmpc through find_package.
cmake_minimum_required(VERSION 3.25)
project(mavmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mavmpc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mavmpc::mavmpc)
