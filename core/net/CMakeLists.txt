# sources of core/net: the optimizer-server protocol, server, worker and observer (Qt Network)
target_sources(roombots_core PRIVATE
  protocol.h protocol.cpp
  connection.h connection.cpp
  optimizer_server.h optimizer_server.cpp
  worker.h worker.cpp
  observer_client.h observer_client.cpp
)
