add_executable(betty betty.cc plan_command.cc)
target_link_libraries(betty PRIVATE betty_planner betty_validator betty_attachments CLI11::CLI11)
target_include_directories(betty PRIVATE ${PROJECT_SOURCE_DIR})
