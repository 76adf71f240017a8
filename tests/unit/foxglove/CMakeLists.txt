# pbi::foxglove: the protocol's messages against the specification's byte layouts and
# examples, the bridge against a recording connection and bus side, the derived scene
# against values worked out by hand.
pbi_test(foxglove_unit_test SOURCES protocol_test.cpp bridge_test.cpp scene_test.cpp DEPS pbi::foxglove LABELS unit)
