find_package(CLI11 REQUIRED)
file(GLOB MAVMPC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mavmpc/*.cpp)
add_executable(mavmpc_cli ${MAVMPC_APP_SOURCES})
set_target_properties(mavmpc_cli PROPERTIES OUTPUT_NAME mavmpc RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(mavmpc_cli PRIVATE mavmpc::mavmpc CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(mavmpc_cli PRIVATE ${MAVMPC_WARNINGS})
install(TARGETS mavmpc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The source tree: the last place the program looks for its shipped configs (apps/mavmpc/data_files).
target_compile_definitions(mavmpc_cli PRIVATE MAVMPC_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
