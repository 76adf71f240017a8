# common/primitive: the one check of a call against a robot's advertised spec.
pbi_test(primitive_test SOURCES validate_test.cpp DEPS pbi::primitive LABELS unit)
