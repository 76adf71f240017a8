# Unit tests of common/glove: the serial frame format and an emulated device on a
# pseudo-terminal, the recording reader.
pbi_test(glove_test SOURCES serial_test.cpp recording_test.cpp DEPS pbi::glove)
