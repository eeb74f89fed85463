# hal/can: CAN transports below the CanIface interface (can_iface.hpp).
# wbc_can: kernel frame bytes <-> CanFrame (can_wire), the socket backends'
# common part (frame_socket), SocketCAN (socketcan) and the userspace transport
# (userspace_can). Linux headers + std only; cross-compiles bare.
add_library(wbc_can STATIC can_wire.cpp frame_socket.cpp socketcan.cpp userspace_can.cpp)
target_include_directories(wbc_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
wbc_embedded(wbc_can)
