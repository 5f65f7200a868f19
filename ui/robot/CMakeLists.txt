# hppm_robot_ui — the robot dock (SerialPanel) for the studio; the link itself lives in hppm::robot.
add_library(hppm_robot_ui STATIC SerialPanel.cpp SerialPanel.h)
add_library(hppm::robot_ui ALIAS hppm_robot_ui)
target_include_directories(hppm_robot_ui PUBLIC ${PROJECT_SOURCE_DIR}/ui/robot)
target_link_libraries(hppm_robot_ui PUBLIC hppm::robot Qt6::Widgets PRIVATE Qt6::Concurrent hppm_warnings)
