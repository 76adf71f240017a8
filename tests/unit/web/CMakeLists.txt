# pbi::web: outbox, hub and the Beast server against Beast's own WebSocket client.
pbi_test(web_test SOURCES outbox_test.cpp hub_test.cpp server_test.cpp DEPS pbi::web LABELS unit)
