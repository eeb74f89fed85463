# hal/can: CAN transports below the CanIface interface (can_iface.hpp).
# wbc_can: kernel frame bytes <-> CanFrame (can_wire), the socket backends'
# common part (frame_socket), SocketCAN (socketcan) and the userspace transport
# (userspace_can). Linux headers + std only; cross-compiles bare.
add_library(wbc_can STATIC can_wire.cpp frame_socket.cpp socketcan.cpp userspace_can.cpp)
target_include_directories(wbc_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
wbc_embedded(wbc_can)

# hal/can: CAN transport interface, joint-driver codecs and the CAN Hal (can-fw part).
# wbc_hal_can_fw: MIT codec, joint map + bus-load check, CAN Hal. No heap, no exceptions.
add_library(wbc_hal_can_fw STATIC mit_codec.cpp joint_map.cpp can_hal.cpp)
target_link_libraries(wbc_hal_can_fw PUBLIC wbc_hal)
wbc_embedded(wbc_hal_can_fw)
