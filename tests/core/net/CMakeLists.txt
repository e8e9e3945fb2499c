# tests of core/net: the protocol, and server, workers and observers on loopback
roombots_add_test(test_protocol SOURCES test_protocol.cpp LIBS roombots_core LABELS core)
roombots_add_test(test_optimizer_server SOURCES test_optimizer_server.cpp LIBS roombots_core LABELS core)
