# POSIX transports: TCP client and line server, UDP, serial ports. Bounded
# waits everywhere, no threads: the services own those.
add_library(wellclear_net src/posix.cpp src/tcp.cpp src/udp.cpp src/serial.cpp)
add_library(wellclear::net ALIAS wellclear_net)
target_include_directories(wellclear_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_net PUBLIC wellclear::core)
