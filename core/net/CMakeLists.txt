# roombots_net: the optimizer-server protocol, server, worker and observer (Qt Network), the
# sealed transport (OpenSSL's ChaCha20-Poly1305)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
add_library(roombots_net STATIC
  protocol.h protocol.cpp
  frame_cipher.h frame_cipher.cpp
  connection.h connection.cpp
  optimizer_server.h optimizer_server.cpp
  worker.h worker.cpp
  observer_client.h observer_client.cpp
)
roombots_layer(roombots_net core/net)
target_link_libraries(roombots_net PUBLIC roombots_optim Qt5::Network PRIVATE OpenSSL::Crypto)
