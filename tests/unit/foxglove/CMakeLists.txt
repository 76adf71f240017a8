# pbi::foxglove: the protocol's messages against the specification's byte layouts and
# examples, and the bridge against a recording connection and bus side.
pbi_test(foxglove_unit_test SOURCES protocol_test.cpp bridge_test.cpp DEPS pbi::foxglove LABELS unit)
