# firmware/app/operator: operator input of the deployment binary (host + aarch64).
# wbc_operator: UDP command packet codec + socket, Linux joystick reader (no heap
# in poll()). wbc-command: host CLI that sends command packets.
add_library(wbc_operator STATIC command_packet.cpp udp_command.cpp joystick.cpp)
target_include_directories(wbc_operator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wbc_operator PUBLIC wbc_model_api)
wbc_embedded(wbc_operator)

add_executable(wbc-command wbc_command.cpp)
target_link_libraries(wbc-command PRIVATE wbc_operator)
wbc_warnings(wbc-command)
