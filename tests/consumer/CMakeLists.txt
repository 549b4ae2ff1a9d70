# A separate project that uses an installed mavmpc through find_package.
cmake_minimum_required(VERSION 3.25)
project(mavmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mavmpc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mavmpc::mavmpc)
# The package says where its data is.
if(NOT EXISTS "${mavmpc_CONFIG_DIR}/vehicles/neo.yaml")
  message(FATAL_ERROR "mavmpc_CONFIG_DIR (${mavmpc_CONFIG_DIR}) does not hold vehicles/neo.yaml")
endif()
