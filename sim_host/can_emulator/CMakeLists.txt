# sim_host/can_emulator: wbc-can-emulator, MIT-mode joint drivers + CAN IMU backed by the
# MuJoCo World, over the userspace CAN transport (host only).
add_executable(wbc-can-emulator main.cpp can_emulator.cpp)
target_link_libraries(wbc-can-emulator PRIVATE wbc_sim wbc_app_hardware wbc_hal_can_fw wbc_can wbc_app_params wbc_rt)
target_compile_definitions(wbc-can-emulator PRIVATE WBC_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
wbc_warnings(wbc-can-emulator)
