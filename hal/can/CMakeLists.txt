# hal/can: CAN transport interface, joint-driver codecs and the CAN Hal (can-fw part).
# wbc_hal_can_fw: MIT codec, joint map + bus-load check, CAN Hal. No heap, no exceptions.
add_library(wbc_hal_can_fw STATIC mit_codec.cpp joint_map.cpp can_hal.cpp)
target_link_libraries(wbc_hal_can_fw PUBLIC wbc_hal)
wbc_embedded(wbc_hal_can_fw)
